#include "rbslam/mono_slam/observation_model.h"

#include <cmath>

namespace rbslam::mono_slam {
namespace {
constexpr float kLogTwoPi = 1.8378770664093453f;
}  // namespace

bool NormalisedFromBearing(const Vec3f& q, Vec2f* z) {
  if (!q.allFinite()) return false;
  const float n = q.norm();
  if (!(n > 0.0f) || !(q.z() >= kMinNormalisedZ * n)) return false;
  *z = Vec2f(q.x() / q.z(), q.y() / q.z());
  return true;
}

bool PredictObservation(const Se3f& world_T_camera, const Vec3f& world_p, Vec2f* z_hat,
                        Mat23f* J_point, Eigen::Matrix<float, 2, 6>* J_pose) {
  const So3f camera_R_world = world_T_camera.rotation().Inverse();
  const Vec3f d = world_p - world_T_camera.translation();
  const Vec3f p = camera_R_world * d;
  if (!p.allFinite() || !(p.z() >= kMinNormalisedZ * p.norm()) || !(p.z() > 0.0f)) return false;
  const float inv_z = 1.0f / p.z();
  *z_hat = Vec2f(p.x() * inv_z, p.y() * inv_z);
  if (J_point == nullptr && J_pose == nullptr) return true;
  Mat23f J_pi;  // ∂π/∂p
  J_pi << inv_z, 0.0f, -p.x() * inv_z * inv_z, 0.0f, inv_z, -p.y() * inv_z * inv_z;
  const Mat3f R_cw = camera_R_world.matrix();
  if (J_point != nullptr) *J_point = J_pi * R_cw;
  if (J_pose != nullptr) {
    // Camera perturbed on the right: world_T_camera Exp(δ), δ = [δρ; δω]. The point in the
    // perturbed camera is Exp(δ)⁻¹ p ≈ p - δρ - δω × p = p - δρ + [p]x δω.
    J_pose->leftCols<3>() = -J_pi;
    J_pose->rightCols<3>() = J_pi * So3f::Hat(p);
  }
  return true;
}

Mat2f InnovationCovariance(const Mat23f& J_point, const Mat3f& landmark_covariance, float sigma) {
  Mat2f S = J_point * landmark_covariance * J_point.transpose();
  S(0, 0) += sigma * sigma;
  S(1, 1) += sigma * sigma;
  S(0, 1) = S(1, 0) = 0.5f * (S(0, 1) + S(1, 0));
  return S;
}

bool EvaluateObservation(const Vec2f& innovation, const Mat2f& S, const ObservationNoise& noise,
                         ObservationTerm* term) {
  const float det = S(0, 0) * S(1, 1) - S(0, 1) * S(1, 0);
  if (!(S(0, 0) > 0.0f) || !(det > 0.0f) || !std::isfinite(det) || !innovation.allFinite()) {
    return false;
  }
  const float a = S(1, 1) / det;
  const float b = -S(0, 1) / det;
  const float c = S(0, 0) / det;
  const float x = innovation.x();
  const float y = innovation.y();
  const float d2 = a * x * x + 2.0f * b * x * y + c * y * y;
  // log N(ν; 0, S) - log u.
  const float log_n = -0.5f * d2 - 0.5f * std::log(det) - kLogTwoPi - noise.log_outlier_density;
  const float eps = noise.outlier_probability;
  float lr;
  if (eps <= 0.0f) {
    lr = log_n;
  } else if (log_n > 30.0f) {
    lr = std::log1p(-eps) + log_n;  // ε negligible against (1-ε) N/u
  } else if (log_n < -60.0f) {
    lr = std::log(eps);  // N/u negligible against ε (and exp's slow underflow path avoided)
  } else {
    lr = std::log(eps + (1.0f - eps) * std::exp(log_n));
  }
  term->log_ratio = lr;
  term->mahalanobis2 = d2;
  return true;
}

}  // namespace rbslam::mono_slam
