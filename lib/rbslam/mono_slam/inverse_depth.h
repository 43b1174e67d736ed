// Inverse-depth landmarks with an EKF update (Montiel, Civera & Davison, "Unified Inverse Depth
// Parametrization for Monocular SLAM", RSS 2006), the selectable alternative to the paper's
// triangulation rule. In a Rao-Blackwellised filter the anchor camera pose is known for each
// particle (the trajectory is what the particles sample), so the landmark state reduces to
// three numbers in its anchor camera: m = (a, b, ρ),
//   p_anchor = (a, b, 1) / ρ      (a, b: normalised coordinates of the ray; ρ: inverse depth),
// the anchored form of Montiel's (θ, φ, ρ) for rays inside the image (z > 0). In a camera C
// with camera_T_anchor = (R, t):  h = R (a, b, 1)ᵀ + ρ t,  ẑ = π(h)  — defined even at ρ = 0
// (a point at infinity), which is why the parametrisation suits features seen with no
// parallax yet. Update: EKF with ν = z - ẑ, S = J Σ Jᵀ + σ² I, K = Σ Jᵀ S⁻¹, Joseph form.
#pragma once

#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/geometry/types.h"
#include "rbslam/mono_slam/observation_model.h"

namespace rbslam::mono_slam {

/// Prior of a new inverse-depth landmark. Size: 12 bytes.
struct InverseDepthPrior {
  float rho = 0.1f;        ///< initial inverse depth [1/units]
  float rho_sigma = 0.1f;  ///< its σ: ρ ± 2σ spans [0 (infinity), 3ρ] by default [1/units]
  float sigma = 0.5f / 300.0f;  ///< σ of a normalised coordinate [-]
};

/// m = (a, b, ρ) and Σ of a landmark first seen along `anchor_bearing`. False for a bearing
/// outside the front hemisphere (kMinNormalisedZ).
bool InitInverseDepth(const Vec3f& anchor_bearing, const InverseDepthPrior& prior, Vec3f* m,
                      Mat3f* covariance);

/// ẑ and J = ∂ẑ/∂m (2x3) of m seen from `world_T_camera`. False when h is not in front.
bool PredictInverseDepth(const Se3f& world_T_anchor, const Vec3f& m, const Se3f& world_T_camera,
                         Vec2f* z_hat, Mat23f* J);

/// EKF update of (m, Σ) with the measurement z (normalised); the inverse depth is kept at or
/// above `min_rho` (a point behind the anchor is not a point). Degenerate when S or the
/// result is not finite/positive definite (m, Σ untouched).
Status UpdateInverseDepth(const Se3f& world_T_anchor, const Se3f& world_T_camera, const Vec2f& z,
                          float sigma, float min_rho, Vec3f* m, Mat3f* covariance);

/// The Euclidean point and its covariance (first order). False when ρ ≤ 0.
bool InverseDepthToWorld(const Se3f& world_T_anchor, const Vec3f& m, const Mat3f& covariance,
                         Vec3f* world_p, Mat3f* world_covariance);

}  // namespace rbslam::mono_slam
