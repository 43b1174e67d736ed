#include "rbslam/mono_slam/triangulation.h"

#include <cmath>

#include "rbslam/geometry/cholesky.h"
#include "rbslam/mono_slam/observation_model.h"

namespace rbslam::mono_slam {
namespace {

bool Residual(const Se3f& world_T_c, const Vec2f& z, const Vec3f& p, Vec2f* r, Mat23f* J) {
  Vec2f z_hat;
  if (!PredictObservation(world_T_c, p, &z_hat, J)) return false;
  *r = z - z_hat;
  return true;
}

}  // namespace

Status TriangulateTwoView(const Se3f& world_T_a, const Vec3f& q_a, const Se3f& world_T_b,
                          const Vec3f& q_b, const TriangulationParams& params, Triangulation* out) {
  if (out == nullptr || !q_a.allFinite() || !q_b.allFinite()) return Status::InvalidArgument();
  if (!(params.sigma > 0.0f) || params.iterations < 0 || params.iterations > 20) {
    return Status::InvalidArgument();
  }
  Vec2f z_a;
  Vec2f z_b;
  if (!NormalisedFromBearing(q_a, &z_a) || !NormalisedFromBearing(q_b, &z_b)) {
    return Status::InvalidArgument();
  }
  // World rays c + d·u.
  const Vec3f c_a = world_T_a.translation();
  const Vec3f c_b = world_T_b.translation();
  const Vec3f u_a = (world_T_a.rotation() * q_a).normalized();
  const Vec3f u_b = (world_T_b.rotation() * q_b).normalized();
  const float cos_rays = u_a.dot(u_b);
  if (!(cos_rays < std::cos(params.min_parallax_rad))) return Status::Degenerate();
  // Mid-point: minimise |c_a + d_a u_a - c_b - d_b u_b|².
  const Vec3f w = c_a - c_b;
  const float b = cos_rays;
  const float d = u_a.dot(w);
  const float e = u_b.dot(w);
  const float den = 1.0f - b * b;
  if (!(den > 1e-9f)) return Status::Degenerate();
  const float d_a = (b * e - d) / den;
  const float d_b = (e - b * d) / den;
  if (!(d_a > 0.0f) || !(d_b > 0.0f)) return Status::NotFound();
  Vec3f p = 0.5f * (c_a + d_a * u_a + c_b + d_b * u_b);
  // Gauss-Newton on both reprojections.
  Mat3f H = Mat3f::Zero();
  Vec2f r_a = Vec2f::Zero();
  Vec2f r_b = Vec2f::Zero();
  Mat23f J_a = Mat23f::Zero();
  Mat23f J_b = Mat23f::Zero();
  for (int it = 0; it <= params.iterations; ++it) {
    if (!Residual(world_T_a, z_a, p, &r_a, &J_a) || !Residual(world_T_b, z_b, p, &r_b, &J_b)) {
      return Status::NotFound();
    }
    H = J_a.transpose() * J_a + J_b.transpose() * J_b;
    if (it == params.iterations) break;
    const Vec3f g = J_a.transpose() * r_a + J_b.transpose() * r_b;
    Cholesky<float, 3> chol;
    if (!chol.Compute(H)) return Status::Degenerate();
    p += chol.Solve(g);
    if (!p.allFinite()) return Status::Degenerate();
  }
  Cholesky<float, 3> chol;
  if (!chol.Compute(H)) return Status::Degenerate();
  const Mat3f cov = chol.Inverse();
  out->world_p = p;
  out->covariance = (params.sigma * params.sigma) * cov;
  out->cos_parallax = (p - c_a).normalized().dot((p - c_b).normalized());
  out->rms_error = std::sqrt(0.25f * (r_a.squaredNorm() + r_b.squaredNorm()));
  return Status::Ok();
}

bool SmallerCovariance(const Mat3f& candidate, const Mat3f& current) {
  return candidate.trace() < current.trace();
}

}  // namespace rbslam::mono_slam
