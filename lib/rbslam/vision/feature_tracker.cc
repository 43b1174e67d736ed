#include "rbslam/vision/feature_tracker.h"

#include <cmath>

namespace rbslam::vision {

Status FeatureTrackerParams::Validate() const {
  RBSLAM_TRY(klt.Validate());
  ShiTomasiParams d = detector;
  d.max_corners = 1;
  d.exclusion_radius = 0.0f;
  RBSLAM_TRY(d.Validate());
  if (target_features < 1) return Status::InvalidArgument();
  if (min_features < 0 || min_features > target_features) return Status::InvalidArgument();
  if (!(replenish_radius >= 0.0f && replenish_radius <= static_cast<float>(kMaxImageSide))) {
    return Status::InvalidArgument();
  }
  if (!(edge_margin >= 0.0f && edge_margin <= 1000.0f)) return Status::InvalidArgument();
  return Status::Ok();
}

Status IFeatureTracker::Configure(const PinholeCamera<float>& camera,
                                  const FeatureTrackerParams& params) {
  RBSLAM_TRY(params.Validate());
  if (static_cast<std::size_t>(params.target_features) > capacity_) {
    return Status::InvalidArgument();
  }
  camera_ = camera;
  params_ = params;
  if (params_.klt.max_level > current_->max_levels() - 1) {
    params_.klt.max_level = current_->max_levels() - 1;
  }
  configured_ = true;
  Reset();
  return Status::Ok();
}

void IFeatureTracker::Reset() {
  current_->Clear();
  spare_->Clear();
  size_ = 0;
  num_tracked_ = 0;
  stats_ = FrameStats();
}

Status IFeatureTracker::Process(ConstGreyView frame) {
  if (!configured_) return Status::FailedPrecondition();
  if (frame.empty() || frame.data() == nullptr) return Status::InvalidArgument();
  if (frame.width() > current_->capacity_width() || frame.height() > current_->capacity_height()) {
    return Status::OutOfRange();
  }
  if (frame.width() < 8 || frame.height() < 8) return Status::InvalidArgument();
  const bool has_previous = !current_->empty();
  if (has_previous && (frame.width() != current_->level(0).width() ||
                       frame.height() != current_->level(0).height())) {
    return Status::InvalidArgument();
  }
  // The spare pyramid is not state: building it cannot change what the caller sees.
  RBSLAM_TRY(spare_->Build(frame, params_.klt.max_level + 1));

  FrameStats stats;
  stats.frames = stats_.frames + 1;
  const std::size_t n = has_previous ? size_ : 0;
  if (n > 0) {
    for (std::size_t i = 0; i < n; ++i) points_a_[i] = features_[i].pixel;
    const Status s = klt_->Track(*current_, *spare_, Span<const Vec2f>(points_a_, n),
                                 Span<Vec2f>(points_b_, n), Span<TrackStatus>(status_, n),
                                 Span<float>(error_, n), params_.klt);
    RBSLAM_ASSERT(s.ok());  // every argument was validated above
  }
  // Compact in place (k <= i): the survivors keep their order.
  const float margin = params_.edge_margin;
  const float max_x = static_cast<float>(frame.width() - 1) - margin;
  const float max_y = static_cast<float>(frame.height() - 1) - margin;
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (status_[i] == TrackStatus::kTracked) {
      const Vec2f& q = points_b_[i];
      if (!(q.x() >= margin && q.y() >= margin && q.x() <= max_x && q.y() <= max_y)) {
        status_[i] = TrackStatus::kLostOutOfImage;
      }
    }
    switch (status_[i]) {
      case TrackStatus::kTracked: break;
      case TrackStatus::kLostOutOfImage: ++stats.lost_out_of_image; continue;
      case TrackStatus::kLostSmallEigenvalue: ++stats.lost_small_eigenvalue; continue;
      case TrackStatus::kLostForwardBackward: ++stats.lost_forward_backward; continue;
      default: ++stats.lost_other; continue;
    }
    Vec3f bearing;
    if (!camera_.Unproject(points_b_[i], &bearing)) {
      ++stats.lost_unproject;
      continue;
    }
    previous_bearings_[k] = bearings_[i];
    bearings_[k] = bearing;
    features_[k].id = features_[i].id;
    features_[k].age = features_[i].age + 1;
    features_[k].pixel = points_b_[i];
    ++k;
  }
  num_tracked_ = k;
  stats.tracked = static_cast<std::uint32_t>(k);

  const std::size_t target = static_cast<std::size_t>(params_.target_features);
  const std::size_t trigger =
      params_.min_features == 0 ? target : static_cast<std::size_t>(params_.min_features);
  if (k < trigger) {
    for (std::size_t i = 0; i < k; ++i) points_a_[i] = features_[i].pixel;
    ShiTomasiParams det = params_.detector;
    det.max_corners = static_cast<std::int32_t>(target - k);
    det.exclusion_radius = params_.replenish_radius;
    // Corners lie at least block / 2 + 1 + border px inside; make that >= edge_margin.
    const std::int32_t need =
        static_cast<std::int32_t>(std::ceil(margin)) - (det.block_size / 2 + 1);
    if (det.border < need) det.border = need;
    const Status s = detector_->Detect(spare_->level(0), det, *corners_,
                                       Span<const Vec2f>(points_a_, k));
    RBSLAM_ASSERT(s.ok());  // params validated, frame within capacity
    for (const Corner& c : *corners_) {
      if (k >= target) break;
      const Vec2f px(c.x, c.y);
      Vec3f bearing;
      if (!camera_.Unproject(px, &bearing)) {
        ++stats.lost_unproject;
        continue;
      }
      features_[k].id = next_id_++;
      features_[k].age = 0;
      features_[k].pixel = px;
      bearings_[k] = bearing;
      ++k;
      ++stats.detected;
    }
  }
  size_ = k;
  stats_ = stats;
  IPyramid* t = current_;
  current_ = spare_;
  spare_ = t;
  return Status::Ok();
}

}  // namespace rbslam::vision
