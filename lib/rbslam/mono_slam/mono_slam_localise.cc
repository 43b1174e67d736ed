// MonoSlamCore: a pose for every frame (beyond the paper, which estimates key frames only).
// Between key frames the best particle's landmarks in view pin the camera down: Gauss-Newton
// on their reprojection (RefineProposal, map_refined_proposal.h) from the previous frame's pose
// extrapolated at constant velocity, under a weak prior (MonoSlamParams::localisation). Nothing
// of the filter changes: particles, weights, landmarks and the random stream stay as they are.
#include <algorithm>

#include "rbslam/mono_slam/map_refined_proposal.h"
#include "rbslam/mono_slam/mono_slam.h"

namespace rbslam::mono_slam {

void MonoSlamCore::KeyframeLocalised() {
  // A key frame's pose is the best particle's, a draw from its proposal: it disagrees with the
  // particle's own landmarks by the proposal's spread, which shows as a step at every key frame
  // in a trajectory of all frames. The frame pose is therefore that pose refined in the same
  // map (the particle's pose is the start, at zero velocity), and the particle's pose itself
  // when the refinement fails.
  const Se3f& world_T_camera = storage_.particles[static_cast<std::size_t>(best_)].world_T_camera;
  const Se3f previous = frame_pose_;
  const bool had_previous = frame_localised_previous_;
  frame_pose_ = world_T_camera;
  frame_velocity_ = Se3f();
  frame_localised_previous_ = true;
  LocaliseFrame();
  if (!telemetry_.frame_localised) frame_pose_ = world_T_camera;
  // A frame-to-frame velocity only from two localised frames in a row of the same map.
  frame_velocity_ = had_previous ? previous.Inverse() * frame_pose_ : Se3f();
  frame_localised_previous_ = true;
  telemetry_.frame_localised = true;
}

void MonoSlamCore::LocaliseFrame() {
  const bool was_localised = frame_localised_previous_;
  frame_localised_previous_ = false;
  if (!params_.localisation.enabled || !has_map_ || phase_ != Phase::kTracking) return;
  // The prior's mean: the last frame's pose at constant velocity (or the key frame's).
  const Se3f predicted = was_localised
                             ? frame_pose_ * frame_velocity_
                             : storage_.particles[static_cast<std::size_t>(best_)].world_T_camera;
  Se3f pose;
  if (!RefineInMap(predicted, &pose, &telemetry_.frame_inliers)) return;
  frame_velocity_ = was_localised ? frame_pose_.Inverse() * pose : Se3f();
  frame_pose_ = pose;
  frame_localised_previous_ = true;
  telemetry_.frame_localised = true;
}

bool MonoSlamCore::RefineInMap(const Se3f& predicted, Se3f* world_T_camera, std::int32_t* inliers) {
  const FrameLocalisation& lp = params_.localisation;
  *inliers = 0;
  const int n = GatherMapObservations(best_);
  if (n < lp.min_landmarks) return false;
  const MonoParticle& best = storage_.particles[static_cast<std::size_t>(best_)];
  // A weak prior, wide enough for the motion of several frames.
  const float step = std::max(best.previous_T_camera.translation().norm(), 1e-6f);
  const float sigma_t = lp.prior_translation * step;
  const float sigma_r = lp.prior_rotation_rad;
  Mat6f prior = Mat6f::Zero();
  for (int k = 0; k < 3; ++k) {
    prior(k, k) = sigma_t * sigma_t;          // ρ
    prior(k + 3, k + 3) = sigma_r * sigma_r;  // ω
  }
  RefinedProposal r;
  const Status s = RefineProposal(predicted, prior,
                                  Span<const MapObservation>(storage_.map_obs.data(),
                                                             static_cast<std::size_t>(n)),
                                  noise_, params_.gate_mahalanobis2, lp.iterations, &r);
  *inliers = r.inliers;
  if (!s.ok() || r.inliers < lp.min_landmarks ||
      static_cast<float>(r.inliers) < lp.min_inlier_fraction * static_cast<float>(n) ||
      !r.mean.translation().allFinite()) {
    return false;
  }
  *world_T_camera = r.mean;
  return true;
}

Status MonoSlamCore::LocaliseObservations(Span<const TrackObservation> observations,
                                          const Se3f& world_T_guess, Se3f* world_T_camera,
                                          std::int32_t* inliers) {
  if (!initialized_) return Status::FailedPrecondition();
  if (world_T_camera == nullptr || !world_T_guess.translation().allFinite() ||
      !world_T_guess.rotation().quaternion().coeffs().allFinite()) {
    return Status::InvalidArgument();
  }
  if (!has_map_) return Status::FailedPrecondition();
  // The frame buffer is scratch between AddFrame calls (the next one reloads it).
  RBSLAM_TRY(LoadPixels(observations));
  std::int32_t in = 0;
  const bool ok = RefineInMap(world_T_guess, world_T_camera, &in);
  frame_count_ = 0;
  if (inliers != nullptr) *inliers = in;
  return ok ? Status::Ok() : Status::NotFound();
}

}  // namespace rbslam::mono_slam
