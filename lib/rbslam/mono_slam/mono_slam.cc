// MonoSlamCore: set-up, input validation, key-frame decisions and outputs. The filter steps
// are in mono_slam_init.cc (initialisation), mono_slam_step.cc (sequential step) and
// mono_slam_landmarks.cc (landmark update).
#include "rbslam/mono_slam/mono_slam.h"

#include <cmath>

#include "rbslam/mono_slam/median.h"

namespace rbslam::mono_slam {
namespace {

bool FiniteRotation(const So3f& r) {
  return r.quaternion().coeffs().allFinite() &&
         std::fabs(r.quaternion().coeffs().norm() - 1.0f) < 1e-3f;
}

}  // namespace

MonoSlamCore::MonoSlamCore(const MonoSlamStorage& storage, PoseSearchRunner* search)
    : storage_(storage), search_(search), builtin_search_(search) {
  RBSLAM_ASSERT(storage.pool != nullptr && storage.trajectories != nullptr && search != nullptr);
  RBSLAM_ASSERT(storage.q1.size() == 64 && storage.q2.size() == 64 && storage.q_frame.size() == 64);
}

Status MonoSlamCore::Init(const MonoSlamParams& params, const PinholeCamera<float>& camera) {
  RBSLAM_TRY(params.Validate());
  const std::size_t n = storage_.particles.size();
  const std::size_t h = storage_.hypotheses->capacity();
  if (static_cast<std::size_t>(params.particles) > n ||
      static_cast<std::size_t>(params.max_hypotheses) > h) {
    return Status::OutOfRange();
  }
  const float f = 0.5f * (camera.fx() + camera.fy());
  if (!(f > 0.0f) || !std::isfinite(f) || camera.width() <= 0 || camera.height() <= 0) {
    return Status::InvalidArgument();
  }
  ReleaseAll();
  params_ = params;
  camera_ = camera;
  noise_.sigma = params.pixel_sigma / f;
  noise_.outlier_probability = params.outlier_probability;
  // u = 1 / (image area in normalised units²).
  const float area = static_cast<float>(camera.width()) * static_cast<float>(camera.height()) /
                     (camera.fx() * camera.fy());
  noise_.log_outlier_density = -std::log(area);
  rng_.Seed(params.seed);
  telemetry_ = MonoSlamTelemetry{};
  segment_origin_ = Se3f();
  frame_pose_ = Se3f();
  frame_velocity_ = Se3f();
  frame_localised_previous_ = false;
  frame_index_ = 0;
  keyframe_index_ = 0;
  phase_ = Phase::kNoReference;
  initialized_ = true;
  return Status::Ok();
}

void MonoSlamCore::ReleaseAll() {
  storage_.pool->Reset();
  storage_.trajectories->Reset();
  segment_parent_ = kNoNode;
  for (MonoParticle& p : storage_.particles) p = MonoParticle{};
  storage_.hypotheses->clear();
  particle_count_ = 0;
  best_ = 0;
  hypothesis_count_ = 0;
  candidate_count_ = 0;
  keyframe_count_ = 0;
  frames_since_keyframe_ = 0;
  has_map_ = false;
  gyro_valid_ = false;
  reinit_requested_ = false;
}

void MonoSlamCore::Reinitialize() {
  if (!initialized_) return;
  reinit_requested_ = true;
}

const MonoParticle& MonoSlamCore::particle(int i) const {
  RBSLAM_ASSERT(has_map_ && i >= 0 && i < particle_count_);
  return storage_.particles[static_cast<std::size_t>(i)];
}

Span<LandmarkRef> MonoSlamCore::TableOf(Span<LandmarkRef> tables, int i) const {
  const std::size_t l = static_cast<std::size_t>(storage_.max_landmarks);
  return tables.subspan(static_cast<std::size_t>(i) * l, l);
}

Span<const LandmarkRef> MonoSlamCore::table(int i) const {
  const std::size_t l = static_cast<std::size_t>(storage_.max_landmarks);
  return Span<const LandmarkRef>(storage_.tables).subspan(static_cast<std::size_t>(i) * l, l);
}

int MonoSlamCore::CopyTrajectory(int i, Span<KeyframePoint> out) const {
  return storage_.trajectories->Copy(particle(i).trajectory, out);
}

int MonoSlamCore::TrajectoryLength(int i) const {
  return storage_.trajectories->Length(particle(i).trajectory);
}

TrajectoryNodeId MonoSlamCore::BestTrajectoryHead() const {
  if (has_map_) return storage_.particles[static_cast<std::size_t>(best_)].trajectory;
  return segment_parent_;  // re-initialising: the previous segment's best head (or none)
}

int MonoSlamCore::CopyBestTrajectory(Span<KeyframePoint> out) const {
  const TrajectoryNodeId head = BestTrajectoryHead();
  return head == kNoNode ? 0 : storage_.trajectories->Copy(head, out);
}

int MonoSlamCore::BestTrajectoryLength() const {
  const TrajectoryNodeId head = BestTrajectoryHead();
  return head == kNoNode ? 0 : storage_.trajectories->Length(head);
}

const char* FailureStageName(FailureStage stage) {
  switch (stage) {
    case FailureStage::kNone: return "none";
    case FailureStage::kTooFewMatches: return "too_few_matches";
    case FailureStage::kSearch: return "search";
    case FailureStage::kNoUsableHypothesis: return "no_usable_hypothesis";
    case FailureStage::kMapInconsistent: return "map_inconsistent";
    case FailureStage::kResampling: return "resampling";
  }
  return "unknown";
}

int MonoSlamCore::CopyLandmarks(int i, Span<LandmarkPoint> out) const {
  const MonoParticle& p = particle(i);
  const Span<const LandmarkRef> t = table(i);
  int n = 0;
  for (int k = 0; k < p.landmark_count && static_cast<std::size_t>(n) < out.size(); ++k) {
    const Landmark& lm = storage_.pool->get(t[static_cast<std::size_t>(k)].id);
    if (lm.state == LandmarkState::kCandidate) continue;
    LandmarkPoint& o = out[static_cast<std::size_t>(n++)];
    o.world_p = lm.world_p;
    o.covariance = lm.covariance;
    o.track_id = lm.track_id;
    o.views = lm.views;
    o.state = lm.state;
    if (lm.state == LandmarkState::kInverseDepth) {
      Vec3f p_w;
      Mat3f c_w;
      if (InverseDepthWorld(lm, &p_w, &c_w)) {
        o.world_p = p_w;
        o.covariance = SymMat3f::FromFull(c_w);
      }
    }
  }
  return n;
}

Span<const mono::MotionHypothesis> MonoSlamCore::last_hypotheses() const {
  return Span<const mono::MotionHypothesis>(storage_.hypotheses->data(),
                                            storage_.hypotheses->size());
}

// ---- input ------------------------------------------------------------------------------

Status MonoSlamCore::LoadFrame(Span<const BearingObservation> observations) {
  if (observations.size() > storage_.frame.size()) return Status::OutOfRange();
  std::size_t n = 0;
  for (const BearingObservation& o : observations) storage_.frame[n++] = o;
  return FinishFrame(static_cast<std::int32_t>(n));
}

Status MonoSlamCore::LoadPixels(Span<const TrackObservation> observations) {
  if (observations.size() > storage_.frame.size()) return Status::OutOfRange();
  // Range check before any conversion: pixels far outside the image are bad input.
  const float lim = 4.0f * static_cast<float>(camera_.width() + camera_.height());
  std::size_t n = 0;
  for (const TrackObservation& o : observations) {
    if (!o.pixel.allFinite() || std::fabs(o.pixel.x()) > lim || std::fabs(o.pixel.y()) > lim) {
      frame_count_ = 0;
      return Status::InvalidArgument();
    }
    Vec3f q;
    if (!camera_.Unproject(o.pixel, &q)) {
      frame_count_ = 0;
      return Status::InvalidArgument();
    }
    storage_.frame[n].track_id = o.track_id;
    storage_.frame[n].bearing = q;
    ++n;
  }
  return FinishFrame(static_cast<std::int32_t>(n));
}

Status MonoSlamCore::FinishFrame(std::int32_t n) {
  // The frame buffer is scratch (the filter's state is the key-frame buffer, the particles and
  // the pools): a rejected frame leaves frame_count_ = 0 and nothing else changed.
  frame_count_ = 0;
  // Insertion sort by track id in place (n ≤ kMaxFeatures), rejecting duplicates.
  for (std::int32_t i = 1; i < n; ++i) {
    const BearingObservation o = storage_.frame[static_cast<std::size_t>(i)];
    std::int32_t k = i;
    while (k > 0 && storage_.frame[static_cast<std::size_t>(k - 1)].track_id > o.track_id) {
      storage_.frame[static_cast<std::size_t>(k)] = storage_.frame[static_cast<std::size_t>(k - 1)];
      --k;
    }
    storage_.frame[static_cast<std::size_t>(k)] = o;
  }
  for (std::int32_t k = 0; k < n; ++k) {
    BearingObservation& o = storage_.frame[static_cast<std::size_t>(k)];
    if (k > 0 && storage_.frame[static_cast<std::size_t>(k - 1)].track_id == o.track_id) {
      return Status::InvalidArgument();  // duplicate track id
    }
    Vec2f z;
    if (!NormalisedFromBearing(o.bearing, &z)) return Status::InvalidArgument();
    o.bearing.normalize();
    storage_.frame_z[static_cast<std::size_t>(k)] = z;
  }
  frame_count_ = n;
  return Status::Ok();
}

Status MonoSlamCore::CheckFrameArguments(double timestamp_s, const So3f* gyro) const {
  if (!initialized_) return Status::FailedPrecondition();
  if (!std::isfinite(timestamp_s)) return Status::InvalidArgument();
  if (gyro != nullptr && !FiniteRotation(*gyro)) return Status::InvalidArgument();
  return Status::Ok();
}

Status MonoSlamCore::AddFrame(Span<const TrackObservation> observations, double timestamp_s,
                              const So3f* gyro_previous_R_current) {
  RBSLAM_TRY(CheckFrameArguments(timestamp_s, gyro_previous_R_current));
  RBSLAM_TRY(LoadPixels(observations));
  return ProcessLoadedFrame(timestamp_s, gyro_previous_R_current, {}, false);
}

Status MonoSlamCore::AddFrameBearings(Span<const BearingObservation> observations,
                                      double timestamp_s, const So3f* gyro_previous_R_current) {
  RBSLAM_TRY(CheckFrameArguments(timestamp_s, gyro_previous_R_current));
  RBSLAM_TRY(LoadFrame(observations));
  return ProcessLoadedFrame(timestamp_s, gyro_previous_R_current, {}, false);
}

Status MonoSlamCore::AddKeyframeWithHypotheses(Span<const BearingObservation> observations,
                                               double timestamp_s,
                                               Span<const mono::MotionHypothesis> hypotheses) {
  RBSLAM_TRY(CheckFrameArguments(timestamp_s, nullptr));
  if (hypotheses.empty() || hypotheses.size() > storage_.hypotheses->capacity()) {
    return hypotheses.empty() ? Status::InvalidArgument() : Status::OutOfRange();
  }
  for (const mono::MotionHypothesis& h : hypotheses) {
    if (!FiniteRotation(h.camera1_R_camera2) || !h.camera1_t_camera2.allFinite() ||
        !h.covariance.allFinite()) {
      return Status::InvalidArgument();
    }
  }
  RBSLAM_TRY(LoadFrame(observations));
  return ProcessLoadedFrame(timestamp_s, nullptr, hypotheses, true);
}

// ---- key frames -------------------------------------------------------------------------

int MonoSlamCore::MatchWithKeyframe() {
  // Both lists are sorted by track id: one merge pass. Matches beyond 64 (the search's
  // capacity) are thinned evenly in a second pass.
  std::int32_t common = 0;
  std::int32_t a = 0;
  std::int32_t b = 0;
  while (a < keyframe_count_ && b < frame_count_) {
    const std::uint32_t ta = storage_.keyframe[static_cast<std::size_t>(a)].track_id;
    const std::uint32_t tb = storage_.frame[static_cast<std::size_t>(b)].track_id;
    if (ta == tb) {
      ++common;
      ++a;
      ++b;
    } else if (ta < tb) {
      ++a;
    } else {
      ++b;
    }
  }
  const std::int32_t cap = 64;
  std::int32_t taken = 0;
  std::int32_t seen = 0;
  a = 0;
  b = 0;
  while (a < keyframe_count_ && b < frame_count_ && taken < cap) {
    const std::uint32_t ta = storage_.keyframe[static_cast<std::size_t>(a)].track_id;
    const std::uint32_t tb = storage_.frame[static_cast<std::size_t>(b)].track_id;
    if (ta == tb) {
      // Keep match number `seen` when it is the next of `cap` evenly spaced ones.
      const bool keep = common <= cap ||
                        static_cast<std::int64_t>(seen) * cap >= static_cast<std::int64_t>(taken) * common;
      if (keep) {
        storage_.q1[static_cast<std::size_t>(taken)] = storage_.keyframe[static_cast<std::size_t>(a)].bearing;
        storage_.q2[static_cast<std::size_t>(taken)] = storage_.frame[static_cast<std::size_t>(b)].bearing;
        storage_.q_frame[static_cast<std::size_t>(taken)] = b;
        ++taken;
      }
      ++seen;
      ++a;
      ++b;
    } else if (ta < tb) {
      ++a;
    } else {
      ++b;
    }
  }
  match_count_ = taken;
  return common;
}

Vec2f MonoSlamCore::Flow(std::int32_t m) const {
  const Vec3f& a = storage_.q1[static_cast<std::size_t>(m)];
  const Vec3f& b = storage_.q2[static_cast<std::size_t>(m)];
  return Vec2f(b.x() / b.z() - a.x() / a.z(), b.y() / b.z() - a.y() / a.z());
}

bool MonoSlamCore::IsKeyframe(bool initialising) const {
  const KeyframePolicy& k = params_.keyframes;
  if (k.mode == KeyframeMode::kFixed) {
    const std::uint32_t gap = static_cast<std::uint32_t>(initialising ? k.init_gap : k.every);
    return frames_since_keyframe_ >= gap;
  }
  if (frames_since_keyframe_ >= static_cast<std::uint32_t>(k.max_gap)) return true;
  // Parallax proxy: the median deviation of the tracks' image motion (normalised coordinates)
  // from the median motion. A rotation about an axis across the view moves every track
  // nearly alike (narrow field of view), so it does not count; translation moves near and far
  // points differently, which is what triangulation needs.
  const std::int32_t n = match_count_;
  if (n == 0) return false;
  float* v = storage_.scratch.data();
  Vec2f median_flow;
  for (int axis = 0; axis < 2; ++axis) {
    for (std::int32_t m = 0; m < n; ++m) v[m] = Flow(m)(axis);
    median_flow(axis) = MedianInPlace(v, n);
  }
  for (std::int32_t m = 0; m < n; ++m) v[m] = (Flow(m) - median_flow).norm();
  const float median = MedianInPlace(v, n);
  const float threshold = initialising ? k.init_parallax_rad : k.parallax_rad;
  if (median >= threshold) return true;
  const float kept = keyframe_count_ > 0 ? static_cast<float>(telemetry_.matches) /
                                               static_cast<float>(keyframe_count_)
                                         : 1.0f;
  return !initialising && kept < k.min_tracked_fraction;
}

void MonoSlamCore::StoreKeyframe(double timestamp_s) {
  keyframe_timestamp_ = timestamp_s;
  for (std::int32_t k = 0; k < frame_count_; ++k) {
    storage_.keyframe[static_cast<std::size_t>(k)] = storage_.frame[static_cast<std::size_t>(k)];
  }
  keyframe_count_ = frame_count_;
  keyframe_frame_ = frame_index_ - 1;
  frames_since_keyframe_ = 0;
  gyro_since_keyframe_ = So3f();
  gyro_valid_ = true;
}

Status MonoSlamCore::ProcessLoadedFrame(double timestamp_s, const So3f* gyro,
                                        Span<const mono::MotionHypothesis> external,
                                        bool force_keyframe) {
  ++telemetry_.frames;
  ++frame_index_;
  ++frames_since_keyframe_;
  telemetry_.keyframe = false;
  telemetry_.frame_localised = false;
  telemetry_.frame_inliers = 0;
  if (gyro != nullptr) {
    gyro_since_keyframe_ = gyro_since_keyframe_ * (*gyro);
  } else {
    gyro_valid_ = false;
  }
  if (reinit_requested_ ||
      (has_map_ && telemetry_.failures >= static_cast<std::uint32_t>(params_.reinit_after_failures))) {
    // New segment: drop the map, keep the best particle's trajectory (the new segment's first
    // node continues it) and its last pose as the new origin.
    if (has_map_) {
      const MonoParticle& b = storage_.particles[static_cast<std::size_t>(best_)];
      segment_origin_ = b.world_T_camera;
      if (segment_parent_ != kNoNode) storage_.trajectories->Release(segment_parent_);
      segment_parent_ = b.trajectory;
      if (segment_parent_ != kNoNode) storage_.trajectories->Retain(segment_parent_);
    }
    for (int i = 0; i < particle_count_; ++i) {
      MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
      Span<LandmarkRef> t = table(i);
      for (int e = 0; e < p.landmark_count; ++e) storage_.pool->Release(t[static_cast<std::size_t>(e)].id);
      p.landmark_count = 0;
      if (p.trajectory != kNoNode) storage_.trajectories->Release(p.trajectory);
      p.trajectory = kNoNode;
    }
    has_map_ = false;
    particle_count_ = 0;
    frame_velocity_ = Se3f();
    frame_localised_previous_ = false;
    phase_ = Phase::kNoReference;
    reinit_requested_ = false;
    telemetry_.failures = 0;
    telemetry_.initialised = false;
  }
  if (phase_ == Phase::kNoReference) {
    if (telemetry_.segments > 0) ++keyframe_index_;  // the reference key frame of a later segment
    StoreKeyframe(timestamp_s);
    phase_ = Phase::kInitialising;
    telemetry_.last_status = Status::Ok();
    telemetry_.failure_stage = FailureStage::kNone;
    // The reference key frame: the world origin, or where the last segment's best particle was.
    frame_pose_ = segment_origin_;
    frame_velocity_ = Se3f();
    frame_localised_previous_ = false;
    telemetry_.frame_localised = true;
    return Status::Ok();
  }
  const bool initialising = phase_ == Phase::kInitialising;
  telemetry_.matches = MatchWithKeyframe();
  if (initialising && !force_keyframe && telemetry_.matches < params_.min_matches) {
    // The reference's tracks are gone before any initialisation (e.g. the camera turned away):
    // this frame becomes the reference.
    StoreKeyframe(timestamp_s);
    telemetry_.failures = 0;
    return Status::Ok();
  }
  if (!force_keyframe && !IsKeyframe(initialising)) {
    LocaliseFrame();
    return Status::Ok();
  }
  telemetry_.keyframe = true;
  telemetry_.failure_stage = FailureStage::kNone;
  Status s;
  if (telemetry_.matches < params_.min_matches) {
    telemetry_.failure_stage = FailureStage::kTooFewMatches;
    s = Status::NotFound();
  } else if (initialising) {
    s = Initialise(timestamp_s, external);
  } else {
    s = Step(timestamp_s, external);
  }
  telemetry_.last_status = s;
  if (s.ok()) {
    telemetry_.failures = 0;
    ++telemetry_.keyframes;
    StoreKeyframe(timestamp_s);
    FinishTelemetry();
    KeyframeLocalised();
  } else {
    LocaliseFrame();  // the filter is unchanged: the frame may still be localised in its map
    ++telemetry_.failures;
    if (initialising && (telemetry_.matches < params_.min_matches ||
                         telemetry_.failures >= static_cast<std::uint32_t>(params_.reinit_after_failures))) {
      // Too few tracks survive since the reference, or the camera has moved on (e.g. turned
      // out of the search region) without an initialisation: the reference moves to this frame.
      StoreKeyframe(timestamp_s);
      telemetry_.failures = 0;
    }
  }
  return s;
}

void MonoSlamCore::FinishTelemetry() {
  const MonoParticle& best = storage_.particles[static_cast<std::size_t>(best_)];
  const Span<const LandmarkRef> t = table(best_);
  int n = 0;
  for (int k = 0; k < best.landmark_count; ++k) {
    if (storage_.pool->get(t[static_cast<std::size_t>(k)].id).state != LandmarkState::kCandidate) ++n;
  }
  telemetry_.landmarks = n;
  telemetry_.pool_in_use = storage_.pool->in_use();
  telemetry_.pool_peak = storage_.pool->peak_in_use();
  telemetry_.scale = best.previous_T_camera.translation().norm();
  telemetry_.initialised = has_map_;
}

void MonoSlamCore::RecordTrajectory(MonoParticle* p, double timestamp_s) {
  KeyframePoint k;
  k.world_T_camera = p->world_T_camera;
  k.timestamp_s = timestamp_s;
  k.keyframe = keyframe_index_;
  k.frame = frame_index_ - 1;
  k.segment = segment_;
  const Result<TrajectoryNodeId> node = storage_.trajectories->Append(p->trajectory, k);
  if (node.ok()) {
    if (p->trajectory != kNoNode) storage_.trajectories->Release(p->trajectory);
    p->trajectory = *node;
  } else {
    ++telemetry_.trajectory_gaps;
  }
}

}  // namespace rbslam::mono_slam
