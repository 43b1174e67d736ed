// Two-view triangulation with covariance (Tomono, ICRA 2007, Sec. V-D): a landmark from its
// anchor view (world_T_a, bearing q_a) and a later view (world_T_b, q_b). Initial point: the
// mid-point of the two rays; then Gauss-Newton on the reprojection error in normalised
// coordinates of both views; covariance Σ_m = (J_mᵀ Σ_z⁻¹ J_m)⁻¹ with J_m the 4x3 Jacobian of
// both projections and Σ_z = σ² I (σ in normalised units).
// Covariance selection (the paper's rule): a registered landmark is re-triangulated at each
// key frame and replaced when the new Σ_m is smaller; "smaller" is the trace (the sum of the
// position variances, dominated by the variance along the ray, which is what more parallax
// reduces) — see SmallerCovariance.
#pragma once

#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/geometry/types.h"

namespace rbslam::mono_slam {

struct Triangulation {
  Vec3f world_p = Vec3f::Zero();   ///< the point [scale units]
  Mat3f covariance = Mat3f::Zero();  ///< Σ_m [units²]
  float cos_parallax = 1.0f;       ///< cosine of the angle between the two rays at the point [-]
  float rms_error = 0.0f;          ///< RMS reprojection error over both views [normalised]
};

/// Parameters. Size: 12 bytes.
struct TriangulationParams {
  float min_parallax_rad = 0.0175f;  ///< rays closer than this (1°) → Degenerate [rad]
  float sigma = 0.5f / 300.0f;       ///< σ of one normalised coordinate [-]
  int iterations = 2;                ///< Gauss-Newton iterations (the mid-point start is close) [-]
};

/// Degenerate: parallax below min_parallax_rad or parallel rays; NotFound: the point is not in
/// front of both cameras; InvalidArgument: non-finite input or a zero bearing.
Status TriangulateTwoView(const Se3f& world_T_a, const Vec3f& q_a, const Se3f& world_T_b,
                          const Vec3f& q_b, const TriangulationParams& params, Triangulation* out);

/// The paper's covariance selection: true when `candidate` is smaller than `current` (trace).
bool SmallerCovariance(const Mat3f& candidate, const Mat3f& current);

}  // namespace rbslam::mono_slam
