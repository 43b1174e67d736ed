#include "rbslam/mono_slam/scale_estimation.h"

#include <cmath>

#include "rbslam/geometry/cholesky.h"
#include "rbslam/mono_slam/median.h"
#include "rbslam/mono_slam/observation_model.h"

namespace rbslam::mono_slam {
namespace {

struct Term {
  float r_dot = 0.0f;  ///< Jᵀ S⁻¹ r
  float info = 0.0f;   ///< Jᵀ S⁻¹ J
  float d2 = 0.0f;     ///< rᵀ S⁻¹ r
};

/// Residual of one landmark at scale s: J = ∂r/∂s = J_π b (r = z - π(a - s b)).
bool EvaluateTerm(const Vec3f& a, const Vec3f& b, const Mat3f& R2t, const MapObservation& o,
                  float s, float sigma, Term* term) {
  const Vec3f p = a - s * b;
  if (!(p.z() >= kMinNormalisedZ * p.norm()) || !(p.z() > 0.0f)) return false;
  const float inv_z = 1.0f / p.z();
  Mat23f J_pi;
  J_pi << inv_z, 0.0f, -p.x() * inv_z * inv_z, 0.0f, inv_z, -p.y() * inv_z * inv_z;
  const Vec2f r = o.z - Vec2f(p.x() * inv_z, p.y() * inv_z);
  const Vec2f J = J_pi * b;
  const Mat23f J_m = J_pi * R2t;
  const Mat2f S = InnovationCovariance(J_m, o.covariance.Full(), sigma);
  Cholesky<float, 2> chol;
  if (!chol.Compute(S)) return false;
  const Vec2f Si_r = chol.Solve(r);
  const Vec2f Si_J = chol.Solve(J);
  term->r_dot = J.dot(Si_r);
  term->info = J.dot(Si_J);
  term->d2 = r.dot(Si_r);
  return std::isfinite(term->d2) && std::isfinite(term->info);
}

}  // namespace

Status EstimateScale(const Se3f& world_T_c1, const So3f& camera1_R_camera2,
                     const Vec3f& camera1_t_camera2, Span<const MapObservation> observations,
                     const ScaleParams& params, Span<float> scratch, ScaleEstimate* out) {
  if (out == nullptr || scratch.size() < observations.size()) return Status::InvalidArgument();
  if (!(camera1_t_camera2.norm() > 0.5f) || !camera1_t_camera2.allFinite()) {
    return Status::InvalidArgument();
  }
  if (params.min_landmarks < 1 || params.iterations < 0 || params.iterations > 20) {
    return Status::InvalidArgument();
  }
  const So3f world_R_c2 = world_T_c1.rotation() * camera1_R_camera2;
  const Mat3f R2t = world_R_c2.Inverse().matrix();
  const Vec3f c1 = world_T_c1.translation();
  const Vec3f b = R2t * (world_T_c1.rotation() * camera1_t_camera2.normalized());
  // Robust start: the median of the per-landmark algebraic solutions.
  std::size_t n = 0;
  for (const MapObservation& o : observations) {
    const Vec3f a = R2t * (o.world_p - c1);
    const Vec3f zt(o.z.x(), o.z.y(), 1.0f);
    const Vec3f u = zt.cross(a);
    const Vec3f v = zt.cross(b);
    const float vv = v.squaredNorm();
    if (!(vv > 1e-12f)) continue;  // the landmark lies on the epipole: no scale information
    const float s_k = u.dot(v) / vv;
    if (std::isfinite(s_k)) scratch[n++] = s_k;
  }
  if (n < static_cast<std::size_t>(params.min_landmarks)) return Status::NotFound();
  float s = MedianInPlace(scratch.data(), static_cast<std::int32_t>(n));
  if (!(s > 0.0f)) return Status::NotFound();
  // Gauss-Newton over the gated landmarks.
  float info = 0.0f;
  std::int32_t inliers = 0;
  for (int it = 0; it <= params.iterations; ++it) {
    float g = 0.0f;
    info = 0.0f;
    inliers = 0;
    for (const MapObservation& o : observations) {
      const Vec3f a = R2t * (o.world_p - c1);
      Term t;
      if (!EvaluateTerm(a, b, R2t, o, s, params.sigma, &t)) continue;
      if (t.d2 > params.gate_mahalanobis2) continue;
      g += t.r_dot;
      info += t.info;
      ++inliers;
    }
    if (inliers < params.min_landmarks || !(info > 0.0f)) return Status::NotFound();
    if (it == params.iterations) break;
    // r = z - π(a - s b), ∂r/∂s = J_π b: minimise Σ (r + J δ)ᵀ S⁻¹ (r + J δ) → δ = -g / info.
    const float step = -g / info;
    if (!std::isfinite(step)) return Status::NotFound();
    s += step;
    if (!(s > 0.0f)) return Status::NotFound();
  }
  out->scale = s;
  out->variance = 1.0f / info;
  out->inliers = inliers;
  return Status::Ok();
}

}  // namespace rbslam::mono_slam
