#include "rbslam/mono_slam/inverse_depth.h"

#include <cmath>

#include "rbslam/geometry/cholesky.h"

namespace rbslam::mono_slam {

bool InitInverseDepth(const Vec3f& anchor_bearing, const InverseDepthPrior& prior, Vec3f* m,
                      Mat3f* covariance) {
  Vec2f z;
  if (!NormalisedFromBearing(anchor_bearing, &z)) return false;
  *m = Vec3f(z.x(), z.y(), prior.rho);
  covariance->setZero();
  (*covariance)(0, 0) = prior.sigma * prior.sigma;
  (*covariance)(1, 1) = prior.sigma * prior.sigma;
  (*covariance)(2, 2) = prior.rho_sigma * prior.rho_sigma;
  return true;
}

bool PredictInverseDepth(const Se3f& world_T_anchor, const Vec3f& m, const Se3f& world_T_camera,
                         Vec2f* z_hat, Mat23f* J) {
  const Se3f camera_T_anchor = world_T_camera.Inverse() * world_T_anchor;
  const Mat3f R = camera_T_anchor.rotation().matrix();
  const Vec3f& t = camera_T_anchor.translation();
  const Vec3f h = R * Vec3f(m.x(), m.y(), 1.0f) + m.z() * t;
  if (!h.allFinite() || !(h.z() >= kMinNormalisedZ * h.norm()) || !(h.z() > 0.0f)) return false;
  const float inv_z = 1.0f / h.z();
  *z_hat = Vec2f(h.x() * inv_z, h.y() * inv_z);
  if (J != nullptr) {
    Mat23f J_pi;
    J_pi << inv_z, 0.0f, -h.x() * inv_z * inv_z, 0.0f, inv_z, -h.y() * inv_z * inv_z;
    Mat3f dh;
    dh.col(0) = R.col(0);
    dh.col(1) = R.col(1);
    dh.col(2) = t;
    *J = J_pi * dh;
  }
  return true;
}

Status UpdateInverseDepth(const Se3f& world_T_anchor, const Se3f& world_T_camera, const Vec2f& z,
                          float sigma, float min_rho, Vec3f* m, Mat3f* covariance) {
  Vec2f z_hat;
  Mat23f J;
  if (!PredictInverseDepth(world_T_anchor, *m, world_T_camera, &z_hat, &J)) {
    return Status::Degenerate();
  }
  const Mat3f& P = *covariance;
  const Mat2f S = InnovationCovariance(J, P, sigma);
  Cholesky<float, 2> chol;
  if (!chol.Compute(S)) return Status::Degenerate();
  const Eigen::Matrix<float, 3, 2> K = P * J.transpose() * chol.Inverse();
  Vec3f m_new = *m + K * (z - z_hat);
  const Mat3f I_KJ = Mat3f::Identity() - K * J;
  Mat3f P_new = I_KJ * P * I_KJ.transpose() + (sigma * sigma) * K * K.transpose();
  P_new = 0.5f * (P_new + P_new.transpose());
  if (!m_new.allFinite() || !P_new.allFinite() || !(P_new(2, 2) > 0.0f)) {
    return Status::Degenerate();
  }
  if (m_new.z() < min_rho) m_new.z() = min_rho;
  *m = m_new;
  *covariance = P_new;
  return Status::Ok();
}

bool InverseDepthToWorld(const Se3f& world_T_anchor, const Vec3f& m, const Mat3f& covariance,
                         Vec3f* world_p, Mat3f* world_covariance) {
  if (!(m.z() > 0.0f)) return false;
  const float inv = 1.0f / m.z();
  const Vec3f p_anchor(m.x() * inv, m.y() * inv, inv);
  Mat3f dp;
  dp << inv, 0.0f, -m.x() * inv * inv, 0.0f, inv, -m.y() * inv * inv, 0.0f, 0.0f, -inv * inv;
  const Mat3f R = world_T_anchor.rotation().matrix();
  const Mat3f J = R * dp;
  *world_p = world_T_anchor * p_anchor;
  *world_covariance = J * covariance * J.transpose();
  return world_p->allFinite() && world_covariance->allFinite();
}

}  // namespace rbslam::mono_slam
