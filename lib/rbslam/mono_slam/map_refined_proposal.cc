#include "rbslam/mono_slam/map_refined_proposal.h"

#include <cmath>

#include "rbslam/geometry/cholesky.h"

namespace rbslam::mono_slam {
namespace {

constexpr float kLogTwoPi = 1.8378770664093453f;

/// Sum of log of the factor's diagonal = ½ log det.
float HalfLogDet(const Cholesky<float, 6>& c) {
  float s = 0.0f;
  for (int k = 0; k < 6; ++k) s += std::log(c.L()(k, k));
  return s;
}

struct Accumulated {
  Mat6f information = Mat6f::Zero();  ///< Σ Jᵀ S⁻¹ J
  Vec6f gradient = Vec6f::Zero();     ///< Σ Jᵀ S⁻¹ r  (J = ∂ẑ/∂δ)
  float cost = 0.0f;                  ///< Σ rᵀ S⁻¹ r over the inliers
  float log_norm = 0.0f;              ///< Σ -½ log det 2πS over the inliers
  std::int32_t inliers = 0;
  std::int32_t outliers = 0;
};

void Accumulate(const Se3f& pose, Span<const MapObservation> observations, float sigma,
                float gate, Accumulated* a) {
  for (const MapObservation& o : observations) {
    Vec2f z_hat;
    Mat23f J_point;
    Eigen::Matrix<float, 2, 6> J_pose;
    if (!PredictObservation(pose, o.world_p, &z_hat, &J_point, &J_pose)) {
      ++a->outliers;
      continue;
    }
    const Mat2f S = InnovationCovariance(J_point, o.covariance.Full(), sigma);
    Cholesky<float, 2> chol;
    if (!chol.Compute(S)) {
      ++a->outliers;
      continue;
    }
    const Vec2f r = o.z - z_hat;
    const Vec2f Si_r = chol.Solve(r);
    const float d2 = r.dot(Si_r);
    if (!(d2 <= gate)) {
      ++a->outliers;
      continue;
    }
    const Mat2f Si = chol.Inverse();
    a->information += J_pose.transpose() * Si * J_pose;
    a->gradient += J_pose.transpose() * Si_r;
    a->cost += d2;
    a->log_norm += -std::log(chol.L()(0, 0) * chol.L()(1, 1)) - kLogTwoPi;
    ++a->inliers;
  }
}

}  // namespace

Status RefineProposal(const Se3f& prior_mean, const Mat6f& prior_covariance,
                      Span<const MapObservation> observations, const ObservationNoise& noise,
                      float gate_mahalanobis2, int iterations, RefinedProposal* out) {
  if (out == nullptr || iterations < 1 || iterations > 20) return Status::InvalidArgument();
  Cholesky<float, 6> prior;
  if (!prior.Compute(prior_covariance)) return Status::Degenerate();
  const Mat6f prior_information = prior.Inverse();
  Vec6f delta = Vec6f::Zero();
  Accumulated a;
  for (int it = 0; it < iterations; ++it) {
    // A wide gate first (the component's mean can be several σ off: a false rotation makes
    // most landmarks look like outliers), then the final one: ×16, ×4, ×1, ...
    const int shrink = iterations - 1 - it;
    const float gate = gate_mahalanobis2 * (shrink >= 2 ? 16.0f : (shrink == 1 ? 4.0f : 1.0f));
    a = Accumulated{};
    Accumulate(prior_mean * Se3f::Exp(delta), observations, noise.sigma, gate, &a);
    // ẑ(x̄ Exp(δ + Δ)) ≈ ẑ + J Δ: minimise (δ+Δ)ᵀ Σ⁻¹ (δ+Δ) + Σ (r - JΔ)ᵀ S⁻¹ (r - JΔ).
    const Mat6f H = prior_information + a.information;
    const Vec6f g = a.gradient - prior_information * delta;
    Cholesky<float, 6> h;
    if (!h.Compute(H)) return Status::Degenerate();
    const Vec6f step = h.Solve(g);
    if (!step.allFinite()) return Status::Degenerate();
    delta += step;
    if (step.squaredNorm() < 1e-12f) break;
  }
  a = Accumulated{};
  const Se3f mean = prior_mean * Se3f::Exp(delta);
  Accumulate(mean, observations, noise.sigma, gate_mahalanobis2, &a);
  Cholesky<float, 6> posterior_information;
  if (!posterior_information.Compute(prior_information + a.information)) return Status::Degenerate();
  const float c = a.cost + delta.dot(prior_information * delta);
  // ½ log(det Σ' / det Σ_x) = -½ log det(Σ'⁻¹) - ½ log det Σ_x.
  const float half_log_ratio = -HalfLogDet(posterior_information) - HalfLogDet(prior);
  const float eps = noise.outlier_probability;
  const float log_in = (eps < 1.0f ? std::log1p(-eps) : -30.0f) - noise.log_outlier_density;
  const float log_out = eps > 0.0f ? std::log(eps) : -30.0f;
  out->mean = mean;
  out->covariance = posterior_information.Inverse();
  out->log_evidence = static_cast<float>(a.inliers) * log_in + a.log_norm +
                      static_cast<float>(a.outliers) * log_out - 0.5f * c + half_log_ratio;
  out->inliers = a.inliers;
  return std::isfinite(out->log_evidence) ? Status::Ok() : Status::Degenerate();
}

}  // namespace rbslam::mono_slam
