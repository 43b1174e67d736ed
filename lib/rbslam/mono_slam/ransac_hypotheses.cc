#include "rbslam/mono_slam/ransac_hypotheses.h"

#include "rbslam/mono/bearing_set.h"
#include "rbslam/mono/hypothesis_refinement.h"

namespace rbslam::mono_slam {

Status RansacHypotheses::Run(Span<const Vec3f> q1, Span<const Vec3f> q2,
                             const mono::RotationSearchRegion& /*region*/,
                             const MonoSlamParams& params, IVector<mono::MotionHypothesis>* out,
                             std::uint32_t* rotations) {
  out->clear();
  *rotations = 0;
  const std::size_t n = q1.size();
  if (n != q2.size() || n > 64) return Status::InvalidArgument();
  bool mask[64] = {};
  const Result<mono::RansacEightPointResult> r =
      ransac_.Estimate(q1, q2, config_, {}, Span<bool>(mask, n));
  *rotations = config_.num_samples;
  if (!r.ok()) return r.status();
  mono::MotionHypothesis h;
  h.camera1_R_camera2 = r->best.camera1_R_camera2;
  h.camera1_t_camera2 = r->best.camera1_t_camera2.normalized();
  std::uint64_t bits = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (mask[i]) bits |= mono::Bit(static_cast<std::int32_t>(i));
    const Vec3f a = q1[i].normalized();
    const Vec3f b = q2[i].normalized();
    for (int k = 0; k < 3; ++k) {
      soa_[k][i] = a(k);
      soa_[3 + k][i] = b(k);
    }
  }
  h.inlier_mask = bits;
  h.inlier_count = static_cast<std::uint8_t>(mono::PopCount(bits));
  h.score = static_cast<std::uint16_t>(h.inlier_count);
  mono::BearingSet bs;
  for (int k = 0; k < 3; ++k) {
    bs.q1[k] = soa_[k];
    bs.q2[k] = soa_[3 + k];
  }
  bs.count = static_cast<std::int32_t>(n);
  // σ²(JᵀJ)⁻¹ at RANSAC's pose (0 iterations) or after Levenberg-Marquardt (refine).
  mono::RefinedMotion rm;
  if (mono::RefineMotion(bs, bits, h.camera1_R_camera2, h.camera1_t_camera2, refine_ ? 10 : 0,
                         params.search.bearing_sigma_rad, &rm)
          .ok()) {
    h.covariance = rm.covariance;
    h.rms_error = rm.rms_error;
    if (refine_) {
      h.camera1_R_camera2 = rm.camera1_R_camera2;
      h.camera1_t_camera2 = rm.camera1_t_camera2;
      h.flags = mono::kHypothesisRefined;
    }
  } else {
    // Singular normal matrix (too few or degenerate inliers): 1° per rotation axis, 5° per
    // direction axis.
    h.covariance.setZero();
    for (int k = 0; k < 3; ++k) h.covariance(k, k) = 0.0175f * 0.0175f;
    for (int k = 3; k < 5; ++k) h.covariance(k, k) = 0.0873f * 0.0873f;
  }
  return out->push_back(h);
}

}  // namespace rbslam::mono_slam
