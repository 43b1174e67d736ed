// The single-hypothesis RANSAC variant of the filter: Tomono's baseline (normalised 8-point
// RANSAC, ransac_eight_point.h) as the source of the motion model instead of the exhaustive
// pose search. Its top sample becomes one hypothesis (the paper's "best", not re-fitted unless
// `refine`), with the covariance σ²(JᵀJ)⁻¹ of the Sampson problem on its inliers at that pose.
// Use (both in static storage):
//   static RansacHypotheses ransac(config, seed);
//   slam.SetPoseSearch(&ransac);   // before or after Init; nullptr restores the pose search
// Size: ~7.3 KB (the estimator's buffers and the bearing arrays): keep it static.
#pragma once

#include <cstdint>

#include "rbslam/mono/ransac_eight_point.h"
#include "rbslam/mono_slam/mono_slam.h"

namespace rbslam::mono_slam {

class RansacHypotheses final : public PoseSearchRunner {
 public:
  /// `config.inlier_threshold` is in normalised units (pixels / focal length).
  explicit RansacHypotheses(const mono::RansacEightPointConfig& config = {},
                            std::uint64_t seed = 1, bool refine = false)
      : ransac_(seed), config_(config), refine_(refine) {}

  /// Restarts the estimator's generator (the same seed and frames give the same hypotheses).
  void Reseed(std::uint64_t seed) { ransac_.Reseed(seed); }
  /// Replaces the configuration (takes effect at the next Run).
  void Configure(const mono::RansacEightPointConfig& config, bool refine) {
    config_ = config;
    refine_ = refine;
  }

  /// One hypothesis (NotFound when RANSAC finds no pose); `region` is not used; `rotations`
  /// receives the number of samples drawn.
  Status Run(Span<const Vec3f> q1, Span<const Vec3f> q2, const mono::RotationSearchRegion& region,
             const MonoSlamParams& params, IVector<mono::MotionHypothesis>* out,
             std::uint32_t* rotations) override;

 private:
  mono::RansacEightPoint ransac_;
  mono::RansacEightPointConfig config_;
  bool refine_;
  float soa_[6][64] = {};  ///< the matches as x, y, z arrays (image 1, then image 2) [-]
};
static_assert(sizeof(RansacHypotheses) <= 8192, "RansacHypotheses budget: 8 KB");

}  // namespace rbslam::mono_slam
