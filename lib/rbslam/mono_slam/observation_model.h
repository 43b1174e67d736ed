// Observation model of the monocular filter (Tomono, ICRA 2007, Sec. V-C): a landmark seen by
// a camera is measured as its undistorted normalised image coordinates z = (x/z, y/z) with
// isotropic noise R = σ² I, σ = pixel σ / focal length. The particle weight is FastSLAM 1.0's
// (Montemerlo et al. 2002; Tomono Eq. 7):
//   w ∝ Π_j N(z_j; ẑ_j, S_j),  S_j = R + J_m Σ_m J_mᵀ,
// with ẑ_j the landmark's projection into the particle's camera and J_m = ∂ẑ/∂m. Outliers
// (mistracked features) are handled by a mixture with a uniform density u over the image:
//   p(z_j) = (1 - ε) N(z_j; ẑ_j, S_j) + ε u,
// and each term is divided by u (the density a track without a landmark gets), so particles
// that hold different numbers of landmarks are compared on the same footing:
//   log w += log(ε + (1 - ε) N / u)   (= 0 for a track the particle has no landmark for).
#pragma once

#include <cstdint>

#include "rbslam/geometry/se3.h"
#include "rbslam/geometry/types.h"

namespace rbslam::mono_slam {

using Mat23f = Mat23T<float>;

/// Smallest z of a bearing or camera-frame point that has normalised coordinates [-].
inline constexpr float kMinNormalisedZ = 1e-3f;

/// z = (q.x / q.z, q.y / q.z); false (z untouched) when q.z < kMinNormalisedZ·|q| or q is not
/// finite.
bool NormalisedFromBearing(const Vec3f& q, Vec2f* z);

/// Projection of the world point `world_p` into the camera `world_T_camera`:
/// ẑ = π(camera_T_world · world_p). Optional Jacobians: wrt the world point (2x3) and wrt a
/// right perturbation of the camera pose [ρ; ω] (2x6, so3/se3 conventions). False (outputs
/// untouched) when the point is not in front of the camera.
bool PredictObservation(const Se3f& world_T_camera, const Vec3f& world_p, Vec2f* z_hat,
                        Mat23f* J_point = nullptr, Eigen::Matrix<float, 2, 6>* J_pose = nullptr);

/// One term of Eq. 7 with the outlier mixture.
struct ObservationTerm {
  float log_ratio = 0.0f;     ///< log(ε + (1 - ε) N(z; ẑ, S) / u) [-]
  float mahalanobis2 = 0.0f;  ///< νᵀ S⁻¹ ν [-]
};

/// Parameters of the term. Size: 12 bytes.
struct ObservationNoise {
  float sigma = 0.5f / 300.0f;  ///< σ of z per axis [normalised units] (pixel σ / f)
  float outlier_probability = 0.2f;  ///< ε in the mixture, [0, 1) [-]
  float log_outlier_density = 0.0f;  ///< log u, u = 1 / image area in normalised units² [-]
};

/// The Eq. 7 term for innovation ν = z - ẑ and S = R + J Σ Jᵀ (symmetric positive definite).
/// False when S is not positive definite (term untouched).
bool EvaluateObservation(const Vec2f& innovation, const Mat2f& S, const ObservationNoise& noise,
                         ObservationTerm* term);

/// S = σ² I + J Σ Jᵀ.
Mat2f InnovationCovariance(const Mat23f& J_point, const Mat3f& landmark_covariance, float sigma);

}  // namespace rbslam::mono_slam
