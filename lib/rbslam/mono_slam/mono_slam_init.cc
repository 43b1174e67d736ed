// MonoSlamCore: the pose search call and the initialisation (Tomono, ICRA 2007, Sec. V-E (a)).
#include <cmath>

#include "rbslam/mono/epipolar_error.h"
#include "rbslam/mono_slam/inverse_depth.h"
#include "rbslam/mono_slam/mono_slam.h"
#include "rbslam/mono_slam/motion_proposal.h"
#include "rbslam/mono_slam/triangulation.h"

namespace rbslam::mono_slam {

Status MonoSlamCore::RunSearch(bool initialising) {
  mono::RotationSearchRegion region = mono::RotationSearchRegion::Identity(
      params_.search_half_range_deg, params_.search_step_deg);
  if (gyro_valid_) {
    region.center = gyro_since_keyframe_;  // keyframe_R_current from the integrated gyro
  } else if (!initialising) {
    // Constant velocity: the best particle's last relative rotation.
    region.center = storage_.particles[static_cast<std::size_t>(best_)].previous_T_camera.rotation();
  }
  const Span<const Vec3f> q1(storage_.q1.data(), static_cast<std::size_t>(match_count_));
  const Span<const Vec3f> q2(storage_.q2.data(), static_cast<std::size_t>(match_count_));
  IVector<mono::MotionHypothesis>& out = *storage_.hypotheses;
  std::uint32_t rotations = 0;
  const Status s = search_->Run(q1, q2, region, params_, &out, &rotations);
  telemetry_.rotations_scored = rotations;
  if (!s.ok()) {
    out.clear();
    telemetry_.failure_stage = FailureStage::kSearch;
    return s;
  }
  KeepUsableHypotheses(initialising);
  if (!out.empty()) return Status::Ok();
  telemetry_.failure_stage = FailureStage::kNoUsableHypothesis;
  return Status::Degenerate();
}

Status MonoSlamCore::UseExternalHypotheses(Span<const mono::MotionHypothesis> external,
                                          bool initialising) {
  IVector<mono::MotionHypothesis>& out = *storage_.hypotheses;
  out.clear();
  for (std::size_t k = 0; k < external.size() && !out.full(); ++k) {
    RBSLAM_TRY(out.push_back(external[k]));
  }
  KeepUsableHypotheses(initialising);
  if (!out.empty()) return Status::Ok();
  telemetry_.failure_stage = FailureStage::kNoUsableHypothesis;
  return Status::Degenerate();
}

int MonoSlamCore::ParallaxInliers(const mono::MotionHypothesis& h) const {
  const float cos_min = std::cos(params_.min_parallax_rad);
  int n = 0;
  for (std::int32_t m = 0; m < match_count_ && m < 64; ++m) {
    if ((h.inlier_mask & mono::Bit(m)) == 0u) continue;
    const Vec3f a = storage_.q1[static_cast<std::size_t>(m)].normalized();
    const Vec3f b = (h.camera1_R_camera2 * storage_.q2[static_cast<std::size_t>(m)]).normalized();
    if (a.dot(b) <= cos_min) ++n;
  }
  return n;
}

void MonoSlamCore::KeepUsableHypotheses(bool initialising) {
  // Keep what the motion model uses: at most max_hypotheses (1 for kBestOnly), and at
  // initialisation only hypotheses with a well-defined translation (a pure rotation fixes no
  // scale: degenerate ones and those failing cheirality are dropped) that explain enough of
  // the matches, enough of them with the parallax triangulation needs (the angle between q1
  // and R q2, whatever t is: a camera turning in place has none).
  IVector<mono::MotionHypothesis>& out = *storage_.hypotheses;
  std::size_t keep = 0;
  const std::size_t limit = params_.motion_model == MotionModel::kBestOnly
                                ? 1u
                                : static_cast<std::size_t>(params_.max_hypotheses);
  // A rotation alone explaining as many matches (a hypothesis without parallax, e.g. a
  // camera turning in place: a false one at the search region's edge can show spurious
  // parallax) means the translation is not observable yet.
  int rotation_only = -1;
  if (initialising) {
    for (std::size_t k = 0; k < out.size(); ++k) {
      if (out[k].Has(mono::kHypothesisDegenerate) || ParallaxInliers(out[k]) < params_.init_min_landmarks) {
        rotation_only = out[k].inlier_count > rotation_only ? out[k].inlier_count : rotation_only;
      }
    }
  }
  for (std::size_t k = 0; k < out.size() && keep < limit; ++k) {
    if (initialising && (out[k].Has(mono::kHypothesisDegenerate) ||
                         static_cast<int>(out[k].inlier_count) <= rotation_only ||
                         out[k].Has(mono::kHypothesisCheiralityFailed) ||
                         static_cast<float>(out[k].inlier_count) <
                             params_.init_min_inlier_fraction * static_cast<float>(match_count_) ||
                         ParallaxInliers(out[k]) < params_.init_min_landmarks)) {
      continue;
    }
    out[keep++] = out[k];
  }
  while (out.size() > keep) out.pop_back();
}

void MonoSlamCore::ShareParticles(int h, int n, std::int32_t* share) const {
  // Proportional to the vote score by the largest-remainder method; then every hypothesis
  // (best first) gets at least one particle, taken from the largest share, while n allows.
  const IVector<mono::MotionHypothesis>& hyps = *storage_.hypotheses;
  float total = 0.0f;
  for (int k = 0; k < h; ++k) total += static_cast<float>(hyps[static_cast<std::size_t>(k)].score);
  float remainder[64] = {};
  int given = 0;
  for (int k = 0; k < h; ++k) {
    const float w = total > 0.0f ? static_cast<float>(hyps[static_cast<std::size_t>(k)].score) / total
                                 : 1.0f / static_cast<float>(h);
    const float exact = static_cast<float>(n) * w;
    share[k] = static_cast<std::int32_t>(std::floor(exact));
    remainder[k] = exact - static_cast<float>(share[k]);
    given += share[k];
  }
  for (; given < n; ++given) {  // at most h passes
    int best = 0;
    for (int k = 1; k < h; ++k) {
      if (remainder[k] > remainder[best]) best = k;
    }
    ++share[best];
    remainder[best] = -1.0f;
  }
  for (int k = 0; k < h && k < n; ++k) {
    if (share[k] > 0) continue;
    int largest = 0;
    for (int m = 1; m < h; ++m) {
      if (share[m] > share[largest]) largest = m;
    }
    if (share[largest] <= 1) break;
    --share[largest];
    share[k] = 1;
  }
}

Status MonoSlamCore::Initialise(double timestamp_s, Span<const mono::MotionHypothesis> external) {
  if (external.empty()) {
    RBSLAM_TRY(RunSearch(true));
  } else {
    RBSLAM_TRY(UseExternalHypotheses(external, true));
  }
  const IVector<mono::MotionHypothesis>& hyps = *storage_.hypotheses;
  const int h = static_cast<int>(hyps.size());
  const int n = params_.particles;
  std::int32_t share[64] = {};
  ShareParticles(h, n, share);
  // The reference key frame: one trajectory node shared by every particle.
  KeyframePoint ref;
  ref.world_T_camera = segment_origin_;
  ref.timestamp_s = keyframe_timestamp_;
  ref.keyframe = keyframe_index_;
  ref.frame = keyframe_frame_;
  segment_ = telemetry_.segments;  // 0-based index of the segment this initialisation starts
  ref.segment = segment_;
  // The new segment continues the trajectory of the previous one's best particle.
  const Result<TrajectoryNodeId> root = storage_.trajectories->Append(segment_parent_, ref);
  if (!root.ok()) ++telemetry_.trajectory_gaps;
  if (segment_parent_ != kNoNode) storage_.trajectories->Release(segment_parent_);
  segment_parent_ = kNoNode;
  particle_count_ = n;
  best_ = 0;
  ++keyframe_index_;
  int i = 0;
  for (int k = 0; k < h; ++k) {
    const mono::MotionHypothesis& hyp = hyps[static_cast<std::size_t>(k)];
    for (int c = 0; c < share[k]; ++c, ++i) {
      MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
      p = MonoParticle{};
      So3f R = hyp.camera1_R_camera2;
      Vec3f t = hyp.camera1_t_camera2;
      if (c > 0) static_cast<void>(SampleRelativeMotion(hyp, params_.proposal_inflation, rng_, &R, &t));
      p.previous_T_camera = Se3f(R, t.normalized());  // |t| = 1 fixes the scale
      p.world_T_camera = segment_origin_ * p.previous_T_camera;
      p.hypothesis = k;
      p.trajectory = root.ok() ? *root : kNoNode;
      if (root.ok()) storage_.trajectories->Retain(*root);
      RecordTrajectory(&p, timestamp_s);
      InitialiseLandmarks(i);
    }
  }
  if (root.ok()) storage_.trajectories->Release(*root);
  has_map_ = true;
  phase_ = Phase::kTracking;
  ++telemetry_.segments;
  hypothesis_count_ = h;
  candidate_count_ = n;
  telemetry_.hypotheses = h;
  telemetry_.candidates = n;
  telemetry_.neff = static_cast<float>(n);
  return Status::Ok();
}

void MonoSlamCore::InitialiseLandmarks(int i) {
  MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  const Se3f& world_T_ref = segment_origin_;
  const Mat3f R = p.previous_T_camera.rotation().matrix();
  const Vec3f& t = p.previous_T_camera.translation();
  TriangulationParams tp;
  tp.min_parallax_rad = params_.min_parallax_rad;
  tp.sigma = noise_.sigma;
  // Outliers w.r.t. this particle's motion: Sampson error beyond the search's threshold.
  const float epipolar_gate = 2.0f * params_.search.outlier_threshold_rad;
  std::int32_t a = 0;
  for (std::int32_t b = 0; b < frame_count_; ++b) {
    const BearingObservation& cur = storage_.frame[static_cast<std::size_t>(b)];
    while (a < keyframe_count_ && storage_.keyframe[static_cast<std::size_t>(a)].track_id < cur.track_id) ++a;
    const bool common = a < keyframe_count_ &&
                        storage_.keyframe[static_cast<std::size_t>(a)].track_id == cur.track_id;
    bool made = false;
    if (common) {
      const Vec3f& q1 = storage_.keyframe[static_cast<std::size_t>(a)].bearing;
      if (std::fabs(mono::SampsonError(R, t, q1, cur.bearing)) <= epipolar_gate) {
        made = CreateTwoViewLandmark(i, world_T_ref, q1, b, tp);
      }
    }
    if (!made) AddNewLandmark(i, b);
  }
}

bool MonoSlamCore::CreateTwoViewLandmark(int i, const Se3f& world_T_anchor, const Vec3f& q_anchor,
                                         int b, const TriangulationParams& tp) {
  MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  const BearingObservation& cur = storage_.frame[static_cast<std::size_t>(b)];
  Landmark lm;
  lm.world_T_anchor = world_T_anchor;
  lm.anchor_bearing = q_anchor;
  lm.track_id = cur.track_id;
  lm.anchor_keyframe = keyframe_index_ - 1;
  lm.last_keyframe = keyframe_index_;
  lm.views = 2;
  if (params_.landmark_update == LandmarkUpdate::kTriangulation) {
    Triangulation tri;
    if (!TriangulateTwoView(world_T_anchor, q_anchor, p.world_T_camera, cur.bearing, tp, &tri).ok() ||
        tri.rms_error > 3.0f * noise_.sigma) {
      return false;
    }
    lm.world_p = tri.world_p;
    lm.covariance = SymMat3f::FromFull(tri.covariance);
    lm.state = LandmarkState::kTriangulated;
  } else {
    Vec3f m;
    Mat3f cov;
    if (!InitInverseDepth(q_anchor, InverseDepthPriorParams(), &m, &cov)) return false;
    if (!UpdateInverseDepth(world_T_anchor, p.world_T_camera,
                            storage_.frame_z[static_cast<std::size_t>(b)], noise_.sigma, 1e-6f, &m,
                            &cov).ok()) {
      return false;
    }
    lm.inverse_depth = m;
    lm.covariance = SymMat3f::FromFull(cov);
    lm.state = LandmarkState::kInverseDepth;
    Vec3f w;
    Mat3f wc;
    if (InverseDepthToWorld(world_T_anchor, m, cov, &w, &wc)) lm.world_p = w;
  }
  return InsertNewLandmark(i, lm);
}

bool MonoSlamCore::InverseDepthWorld(const Landmark& lm, Vec3f* world_p, Mat3f* covariance) const {
  return InverseDepthToWorld(lm.world_T_anchor, lm.inverse_depth, lm.covariance.Full(), world_p,
                             covariance);
}

}  // namespace rbslam::mono_slam
