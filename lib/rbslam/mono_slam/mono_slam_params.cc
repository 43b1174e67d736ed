#include "rbslam/mono_slam/mono_slam_params.h"

#include <cmath>

namespace rbslam::mono_slam {
namespace {

bool InRange(float v, float lo, float hi) { return std::isfinite(v) && v >= lo && v <= hi; }

}  // namespace

Status MonoSlamParams::Validate() const {
  if (particles < 1 || max_hypotheses < 1) return Status::InvalidArgument();
  if (static_cast<std::uint8_t>(motion_model) > 1 ||
      static_cast<std::uint8_t>(landmark_update) > 1 ||
      static_cast<std::uint8_t>(search_mode) > 1 || static_cast<std::uint8_t>(proposal) > 1 ||
      static_cast<std::uint8_t>(keyframes.mode) > 1) {
    return Status::InvalidArgument();
  }
  if (keyframes.init_gap < 1 || keyframes.every < 1 || keyframes.max_gap < 1 ||
      keyframes.init_gap > 100000 || keyframes.every > 100000 || keyframes.max_gap > 100000) {
    return Status::InvalidArgument();
  }
  if (!InRange(keyframes.init_parallax_rad, 0.0f, 1.0f) ||
      !InRange(keyframes.parallax_rad, 0.0f, 1.0f) ||
      !InRange(keyframes.min_tracked_fraction, 0.0f, 1.0f)) {
    return Status::InvalidArgument();
  }
  if (!InRange(pixel_sigma, 1e-3f, 100.0f) || !InRange(outlier_probability, 0.0f, 0.99f) ||
      !InRange(gate_mahalanobis2, 0.1f, 1e4f) || !InRange(min_parallax_rad, 1e-4f, 1.0f) ||
      !InRange(inverse_depth_rho, 1e-6f, 1e3f) || !InRange(inverse_depth_rho_sigma, 1e-6f, 1e3f) ||
      !InRange(max_relative_depth_sigma, 1e-3f, 10.0f) ||
      !InRange(proposal_inflation, 0.0f, 100.0f) ||
      !InRange(init_min_inlier_fraction, 0.0f, 1.0f) ||
      !InRange(min_landmark_inlier_fraction, 0.0f, 1.0f) ||
      !InRange(motion_prior_rotation_rad, 1e-4f, 1.0f) ||
      !InRange(motion_prior_direction_rad, 1e-4f, 3.2f) || !InRange(fallback_scale_sigma, 0.0f, 10.0f) ||
      !InRange(search_half_range_deg, 0.0f, 45.0f) || !InRange(search_step_deg, 0.05f, 45.0f)) {
    return Status::InvalidArgument();
  }
  if (max_outlier_streak < 1 || max_outlier_streak > 255 || min_matches < 8 ||
      min_matches > 4096 || min_scale_landmarks < 1 || min_scale_landmarks > 4096 ||
      reinit_after_failures < 1 || reinit_after_failures > 100000 || init_min_landmarks < 0 ||
      init_min_landmarks > 64) {
    return Status::InvalidArgument();
  }
  const FrameLocalisation& fl = localisation;
  if (fl.min_landmarks < 3 || fl.min_landmarks > 4096 || fl.iterations < 1 ||
      fl.iterations > 20 || !InRange(fl.min_inlier_fraction, 0.0f, 1.0f) ||
      !InRange(fl.prior_rotation_rad, 1e-4f, 1.0f) || !InRange(fl.prior_translation, 1e-3f, 100.0f)) {
    return Status::InvalidArgument();
  }
  return Status::Ok();
}

}  // namespace rbslam::mono_slam
