// The map-refined proposal (beyond the paper; FastSLAM 2.0's idea, Montemerlo et al. 2003):
// each Gaussian component N(x̄, Σ_x) of the motion mixture (motion_proposal.h) is combined with
// the particle's landmarks seen in the new image before sampling. With x = x̄ Exp(δ):
//   c(δ) = δᵀ Σ_x⁻¹ δ + Σ_j r_jᵀ S_j⁻¹ r_j,  r_j = z_j - ẑ_j(x̄ Exp(δ)),  S_j = σ² I + J_m Σ_m J_mᵀ,
// minimised by Gauss-Newton over the landmarks inside the gate (re-selected each iteration);
// the proposal is N(x̄ Exp(δ*), Σ'), Σ' = (Σ_x⁻¹ + Σ_j J_jᵀ S_j⁻¹ J_j)⁻¹, and the importance
// weight is the evidence of the component (Laplace / exact for the linearised model):
//   log w = Σ_in [log((1-ε)/u) - ½ log det 2πS_j] + |out| log ε - ½ c(δ*) + ½ log(det Σ'/det Σ_x)
// — the integral of Eq. 7's likelihood over the component instead of its value at one draw.
// Why: the two-view hypotheses carry errors of ~0.5° at 3° parallax (the rotation/translation
// ambiguity of a narrow field of view); drawing from them and weighing by Eq. 7 only selects
// among a few draws, so the error random-walks from key frame to key frame, while the landmarks
// pin the pose down.
#pragma once

#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/mono_slam/observation_model.h"
#include "rbslam/mono_slam/scale_estimation.h"

namespace rbslam::mono_slam {

struct RefinedProposal {
  Se3f mean;                          ///< x̄ Exp(δ*) [-, units]
  Mat6f covariance = Mat6f::Zero();   ///< Σ' in the right tangent [ρ; ω] of `mean`
  float log_evidence = 0.0f;          ///< log w above [-]
  std::int32_t inliers = 0;           ///< landmarks inside the gate at δ* [-]
};

/// Degenerate when Σ_x is not positive definite or the information matrix is singular.
Status RefineProposal(const Se3f& prior_mean, const Mat6f& prior_covariance,
                      Span<const MapObservation> observations, const ObservationNoise& noise,
                      float gate_mahalanobis2, int iterations, RefinedProposal* out);

}  // namespace rbslam::mono_slam
