// Scale of a two-view translation from the particle's landmarks (Tomono, ICRA 2007, end of
// Sec. V-E): the pose search gives the direction t of camera1_t_camera2 only; its length s is
// the one that minimises the reprojection error of the landmarks the particle already holds,
// seen in the new image:
//   world_T_c2 = world_T_c1 · (R, s t),  p_k(s) = R2ᵀ (X_k - c1) - s R2ᵀ d = a_k - s b_k,
//   s* = argmin_s Σ_k r_kᵀ S_k⁻¹ r_k,  r_k = z_k - π(a_k - s b_k),  S_k = σ² I + J Σ_k Jᵀ,
// with R2 = world_R_c1 R and d = world_R_c1 t. Robust start: the median of the per-landmark
// algebraic solutions s_k = (z̃×a_k)·(z̃×b_k) / |z̃×b_k|² (z̃ = (z, 1)); then Gauss-Newton over
// the landmarks within the gate; σ_s² = (Σ J_kᵀ S_k⁻¹ J_k)⁻¹.
#pragma once

#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/geometry/types.h"
#include "rbslam/mono_slam/landmark.h"

namespace rbslam::mono_slam {

/// One landmark seen in the new image. Size: 48 bytes.
struct MapObservation {
  Vec3f world_p = Vec3f::Zero();  ///< landmark position [units]
  SymMat3f covariance;            ///< its covariance [units²]
  Vec2f z = Vec2f::Zero();        ///< normalised measurement in the current image [-]
};

/// Parameters. Size: 16 bytes.
struct ScaleParams {
  float sigma = 0.5f / 300.0f;  ///< σ of a normalised coordinate [-]
  float gate_mahalanobis2 = 9.21f;  ///< χ²(2) 99 %: residuals beyond are not used [-]
  std::int32_t min_landmarks = 3;   ///< fewer inliers → NotFound [-]
  std::int32_t iterations = 2;      ///< Gauss-Newton iterations (1-D; the median start is close) [-]
};

struct ScaleEstimate {
  float scale = 0.0f;           ///< s [units]
  float variance = 0.0f;        ///< σ_s² [units²]
  std::int32_t inliers = 0;     ///< landmarks within the gate at s [-]
};

/// Estimates s for the relative motion (camera1_R_camera2, unit camera1_t_camera2) from the
/// camera `world_T_c1`. `scratch` holds at least observations.size() floats (the per-landmark
/// solutions for the median). NotFound: fewer than min_landmarks landmarks constrain s or s ≤ 0
/// (the direction's sign is fixed by the search's cheirality test); InvalidArgument: a zero
/// direction or a too-small scratch.
Status EstimateScale(const Se3f& world_T_c1, const So3f& camera1_R_camera2,
                     const Vec3f& camera1_t_camera2, Span<const MapObservation> observations,
                     const ScaleParams& params, Span<float> scratch, ScaleEstimate* out);

}  // namespace rbslam::mono_slam
