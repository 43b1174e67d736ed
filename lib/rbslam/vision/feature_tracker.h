// FeatureTracker: the camera front end. Per frame: build the pyramid, track the live features
// from the previous frame with pyramidal Lucas-Kanade (lucas_kanade.h), drop the lost ones,
// top up to target_features with Shi-Tomasi corners (shi_tomasi.h) kept replenish_radius px
// away from the live tracks, and unproject every feature through the PinholeCamera<float>
// (radial-tangential distortion removed) to a unit bearing for mono::PoseSearch.
//   - Two pyramids, swapped by pointer each frame (never copied).
//   - Track ids: uint32, monotonic from 0 (2^32 new tracks before they wrap), stable while the
//     track lives; features() lists the tracked features first (in their previous order), then
//     the new ones: features()[i] for i < num_tracked() pairs with previous_bearings()[i].
//   - Bad input (empty/null frame, over capacity, a size change without Reset(), not
//     configured) returns a Status and leaves every output and the tracking state unchanged.
//   IFeatureTracker                                      : the algorithm (size-erased).
//   FeatureTracker<kMaxFeatures, kW, kH, kLevels, kMaxCandidates> : the storage.
// Size: 2 Pyramid<kW, kH, kLevels> + LucasKanade (16.3 KB) + ShiTomasiDetector<kW,
//       kMaxCandidates> + 57 bytes per feature + ~200 bytes.
//       FeatureTracker<150, 320, 240, 3> = 285 064 bytes (278 KiB) on x86-64 (static_assert
//       below; printed by the vision tests).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/static_vector.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/pinhole_camera.h"
#include "rbslam/geometry/types.h"
#include "rbslam/vision/image_view.h"
#include "rbslam/vision/lucas_kanade.h"
#include "rbslam/vision/pyramid.h"
#include "rbslam/vision/shi_tomasi.h"

namespace rbslam::vision {

struct TrackedFeature {
  std::uint32_t id = 0;   ///< track id, stable across frames [-]
  std::uint32_t age = 0;  ///< frames tracked since detection (0 = detected in this frame) [-]
  Vec2f pixel = Vec2f::Zero();  ///< position in the current frame [px]
};

struct FeatureTrackerParams {
  LucasKanadeParams klt;              ///< max_level is capped at kLevels - 1
  ShiTomasiParams detector;           ///< max_corners and exclusion_radius are set per frame
  std::int32_t target_features = 100;  ///< top up to this many, [1, kMaxFeatures] [-]
  /// Detect (and top up to target_features) only when fewer than this many features survive
  /// tracking; 0 = target_features (detect whenever below the target). [0, target] [-]
  std::int32_t min_features = 0;
  float replenish_radius = 10.0f;      ///< corners detected this far from live tracks, >= 0 [px]
  /// Tracks closer than this to the image edge are dropped (lost_out_of_image) and new
  /// corners are at least this far inside, [0, 1000] [px]. A window reaching out of the image
  /// sees clamped (replicated) pixels, which biases it by up to ~0.5 px: a margin of half the
  /// KLT window avoids that. 0 keeps every track OpenCV would keep.
  float edge_margin = 0.0f;

  /// InvalidArgument for an invalid klt / detector / out-of-range value.
  [[nodiscard]] Status Validate() const;
};

/// What happened in the last Process() call.
struct FrameStats {
  std::uint32_t frames = 0;            ///< frames processed since Reset() [-]
  std::uint32_t tracked = 0;           ///< features carried over [-]
  std::uint32_t detected = 0;          ///< features detected in this frame [-]
  std::uint32_t lost_out_of_image = 0;      ///< [-]
  std::uint32_t lost_small_eigenvalue = 0;  ///< [-]
  std::uint32_t lost_forward_backward = 0;  ///< [-]
  std::uint32_t lost_other = 0;        ///< not converged, large error, invalid [-]
  std::uint32_t lost_unproject = 0;    ///< the camera could not unproject the pixel [-]
};

class IFeatureTracker {
 public:
  IFeatureTracker(const IFeatureTracker&) = delete;
  IFeatureTracker& operator=(const IFeatureTracker&) = delete;

  /// Sets the camera and parameters and Reset()s. InvalidArgument for bad params or a
  /// target_features over the capacity; unchanged on error.
  Status Configure(const PinholeCamera<float>& camera, const FeatureTrackerParams& params);
  /// Processes one frame (see the file comment). FailedPrecondition before Configure();
  /// InvalidArgument for an empty/null frame, a side < 8 px or a size other than the previous
  /// frame's; OutOfRange over the capacity. Unchanged on error.
  Status Process(ConstGreyView frame);
  /// Drops every track (ids keep increasing) and the previous frame.
  void Reset();

  [[nodiscard]] Span<const TrackedFeature> features() const {
    return Span<const TrackedFeature>(features_, size_);
  }
  /// Unit bearings (camera frame, undistorted) of features(), same order.
  [[nodiscard]] Span<const Vec3f> bearings() const { return Span<const Vec3f>(bearings_, size_); }
  /// Bearings in the previous frame of features()[0, num_tracked()).
  [[nodiscard]] Span<const Vec3f> previous_bearings() const {
    return Span<const Vec3f>(previous_bearings_, num_tracked_);
  }
  /// Features carried over from the previous frame (the first ones in features()) [-].
  [[nodiscard]] std::size_t num_tracked() const { return num_tracked_; }
  [[nodiscard]] const FrameStats& stats() const { return stats_; }
  [[nodiscard]] std::size_t capacity() const { return capacity_; }
  [[nodiscard]] std::uint32_t next_id() const { return next_id_; }
  /// The current frame's pyramid (empty before the first frame).
  [[nodiscard]] const IPyramid& pyramid() const { return *current_; }

 protected:
  struct Storage {
    IPyramid* pyramid_a;
    IPyramid* pyramid_b;
    LucasKanade* klt;
    IShiTomasiDetector* detector;
    IVector<Corner>* corners;
    TrackedFeature* features;
    Vec3f* bearings;
    Vec3f* previous_bearings;
    Vec2f* points_a;
    Vec2f* points_b;
    TrackStatus* status;
    float* error;
    std::size_t capacity;
  };
  explicit IFeatureTracker(const Storage& s)
      : current_(s.pyramid_a), spare_(s.pyramid_b), klt_(s.klt), detector_(s.detector),
        corners_(s.corners), features_(s.features), bearings_(s.bearings),
        previous_bearings_(s.previous_bearings), points_a_(s.points_a), points_b_(s.points_b),
        status_(s.status), error_(s.error), capacity_(s.capacity) {}
  ~IFeatureTracker() = default;

 private:
  IPyramid* current_;             ///< the last frame's pyramid
  IPyramid* spare_;               ///< built from the incoming frame, then swapped
  LucasKanade* klt_;
  IShiTomasiDetector* detector_;
  IVector<Corner>* corners_;      ///< corners detected in one frame (capacity kMaxFeatures)
  TrackedFeature* features_;      ///< capacity_ entries, size_ live
  Vec3f* bearings_;               ///< capacity_ unit bearings
  Vec3f* previous_bearings_;      ///< capacity_ unit bearings (num_tracked_ live)
  Vec2f* points_a_;               ///< scratch: previous pixels, then live pixels [px]
  Vec2f* points_b_;               ///< scratch: tracked pixels [px]
  TrackStatus* status_;           ///< scratch, capacity_
  float* error_;                  ///< scratch, capacity_ [grey]
  std::size_t capacity_;          ///< kMaxFeatures
  std::size_t size_ = 0;          ///< live features [-]
  std::size_t num_tracked_ = 0;   ///< [-]
  std::uint32_t next_id_ = 0;     ///< [-]
  bool configured_ = false;
  PinholeCamera<float> camera_;
  FeatureTrackerParams params_;
  FrameStats stats_;
};

template <std::size_t kMaxFeatures, std::int32_t kW, std::int32_t kH, std::int32_t kLevels,
          std::size_t kMaxCandidates = 2048>
class FeatureTracker final : public IFeatureTracker {
 public:
  static_assert(kMaxFeatures >= 1 && kMaxFeatures <= 4096, "FeatureTracker: 1..4096 features");
  FeatureTracker()
      : IFeatureTracker(Storage{&pyramid_a_, &pyramid_b_, &klt_, &detector_, &corners_,
                                features_, bearings_, previous_bearings_, points_a_, points_b_,
                                status_, error_, kMaxFeatures}) {}

 private:
  Pyramid<kW, kH, kLevels> pyramid_a_;
  Pyramid<kW, kH, kLevels> pyramid_b_;
  LucasKanade klt_;
  ShiTomasiDetector<kW, kMaxCandidates> detector_;
  StaticVector<Corner, kMaxFeatures> corners_;
  TrackedFeature features_[kMaxFeatures];
  Vec3f bearings_[kMaxFeatures];
  Vec3f previous_bearings_[kMaxFeatures];
  Vec2f points_a_[kMaxFeatures];
  Vec2f points_b_[kMaxFeatures];
  TrackStatus status_[kMaxFeatures];
  float error_[kMaxFeatures];
};

static_assert(sizeof(FeatureTracker<150, 320, 240, 3>) <= 282 * 1024,
              "FeatureTracker<150, 320, 240, 3> budget: 282 KB");

}  // namespace rbslam::vision
