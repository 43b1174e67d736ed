// The Gaussian-mixture motion model (Tomono, ICRA 2007, Sec. V-A/V-E): hypothesis i of the
// pose search between key frames t-1 and t gives the relative motion r_i = (R_i, s t_i) with
// the 5x5 covariance of [dθ, dτ] (R = R̂ Exp(dθ), t = normalize(t̂ + B dτ), see
// rbslam/mono/motion_hypothesis.h), computed by the search as σ²(JᵀJ)⁻¹ of the Sampson
// residuals — Σ_z⁻¹ = I/σ², i.e. Σ = (J_xᵀ Σ_z⁻¹ J_x)⁻¹ — and the particle's scale s with its
// variance σ_s² (scale_estimation.h). The new pose is x_i = x_{t-1} ⊕ r_i.
//
// RelativePoseCovariance maps (dθ, dτ, ds) to the right-perturbation tangent [ρ; ω] of the
// relative pose camera1_T_camera2: ω = dθ, ρ = Rᵀ (s B dτ + t̂ ds), so Σ_x = J Σ_in Jᵀ; since the
// particle's previous pose is a sample (no covariance), Σ_x is also the covariance of the new
// pose world_T_c2 in its right tangent.
#pragma once

#include "rbslam/base/random.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/geometry/types.h"
#include "rbslam/mono/motion_hypothesis.h"

namespace rbslam::mono_slam {

/// One draw (dθ, dτ) ~ N(0, inflation² Σ_5) applied to the hypothesis: R = R̂ Exp(dθ),
/// t = normalize(t̂ + B dτ). For a degenerate hypothesis (t = 0) only the rotation block is
/// drawn and t stays zero. False when the covariance is not positive definite (R, t get the
/// hypothesis' mean).
bool SampleRelativeMotion(const mono::MotionHypothesis& hypothesis, float inflation, Pcg32& rng,
                          So3f* camera1_R_camera2, Vec3f* camera1_t_camera2);

/// Σ_x (6x6, [ρ; ω]) of camera1_T_camera2 = (R, s t) from the 5x5 hypothesis covariance and σ_s².
Mat6f RelativePoseCovariance(const mono::MotionHypothesis& hypothesis, float scale,
                             float scale_variance);

}  // namespace rbslam::mono_slam
