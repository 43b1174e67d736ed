#include "rbslam/grid/grid_slam_params.h"

#include <cmath>

namespace rbslam {

const char* ProposalName(Proposal proposal) {
  switch (proposal) {
    case Proposal::kOdometry: return "OP";
    case Proposal::kScanMatching: return "SMP";
    case Proposal::kLookAhead: return "LP";
  }
  return "?";
}

Status GridSlamParams::Validate() const {
  if (proposal != Proposal::kOdometry && proposal != Proposal::kScanMatching &&
      proposal != Proposal::kLookAhead) {
    return Status::InvalidArgument();
  }
  if (resampling != ResamplingScheme::kSystematic && resampling != ResamplingScheme::kStratified &&
      resampling != ResamplingScheme::kResidual) {
    return Status::InvalidArgument();
  }
  if (particles < 0) return Status::InvalidArgument();
  if (!std::isfinite(robot_T_laser.x()) || !std::isfinite(robot_T_laser.y()) ||
      !std::isfinite(robot_T_laser.theta())) {
    return Status::InvalidArgument();
  }
  RBSLAM_TRY(motion.Validate());
  RBSLAM_TRY(map_update.Validate());
  RBSLAM_TRY(observation.Validate());
  RBSLAM_TRY(matcher.Validate());
  const float v[] = {smp_sigma_xy, smp_sigma_theta, resample_threshold, min_translation,
                     min_rotation, max_translation_increment, max_rotation_increment,
                     look_ahead.resample_threshold, weight_scale, smp_start_scale};
  for (float x : v) {
    if (!std::isfinite(x)) return Status::InvalidArgument();
  }
  if (smp_sigma_xy <= 0.0f || smp_sigma_theta <= 0.0f) return Status::InvalidArgument();
  if (smp_start != SmpStart::kPrediction && smp_start != SmpStart::kSample &&
      smp_start != SmpStart::kSampleThenPrediction && smp_start != SmpStart::kBoth) {
    return Status::InvalidArgument();
  }
  if (smp_start_scale <= 0.0f || smp_start_scale > 100.0f) return Status::InvalidArgument();
  if (weight_scale <= 0.0f || weight_scale > 1.0f) return Status::InvalidArgument();
  if (resample_threshold <= 0.0f || resample_threshold > 1.0f) return Status::InvalidArgument();
  if (look_ahead.resample_threshold < 0.0f || look_ahead.resample_threshold > 1.0f) {
    return Status::InvalidArgument();
  }
  if (min_translation < 0.0f || min_rotation < 0.0f) return Status::InvalidArgument();
  if (max_translation_increment <= 0.0f || max_rotation_increment <= 0.0f) {
    return Status::InvalidArgument();
  }
  if (look_ahead.localisation_particles < 1 || look_ahead.steps < 0 ||
      look_ahead.beam_stride < 1) {
    return Status::InvalidArgument();
  }
  if (look_ahead.sampling != LookAheadSampling::kOdometry &&
      look_ahead.sampling != LookAheadSampling::kScanMatched) {
    return Status::InvalidArgument();
  }
  if (!std::isfinite(look_ahead.motion_mixture) || look_ahead.motion_mixture < 0.0f ||
      look_ahead.motion_mixture >= 1.0f) {
    return Status::InvalidArgument();
  }
  if (look_ahead.guide_starts < 1 || look_ahead.guide_starts > kMaxGuideStarts) {
    return Status::InvalidArgument();
  }
  return Status::Ok();
}

}  // namespace rbslam
