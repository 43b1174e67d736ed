// MonoSlamCore: the sequential step (Tomono, ICRA 2007, Sec. V-E (b)): N·H candidates from
// the Gaussian-mixture motion model, FastSLAM 1.0 weights (Eq. 7), resampling back to N.
#include <cmath>
#include <utility>

#include "rbslam/base/resampling.h"
#include "rbslam/geometry/cholesky.h"
#include "rbslam/mono_slam/inverse_depth.h"
#include "rbslam/mono_slam/map_refined_proposal.h"
#include "rbslam/mono_slam/mono_slam.h"
#include "rbslam/mono_slam/motion_proposal.h"

namespace rbslam::mono_slam {

Status MonoSlamCore::Step(double timestamp_s, Span<const mono::MotionHypothesis> external) {
  const std::uint64_t t0 = Now();
  if (external.empty()) {
    RBSLAM_TRY(RunSearch(false));
  } else {
    RBSLAM_TRY(UseExternalHypotheses(external, false));
  }
  hypothesis_count_ = static_cast<std::int32_t>(storage_.hypotheses->size());
  const std::uint64_t t1 = Now();
  ProposeCandidates(hypothesis_count_);
  const std::uint64_t t2 = Now();
  telemetry_.failure_stage = FailureStage::kMapInconsistent;
  RBSLAM_TRY(CheckMapConsistency());
  telemetry_.failure_stage = FailureStage::kResampling;
  RBSLAM_TRY(ResampleCandidates());
  telemetry_.failure_stage = FailureStage::kNone;
  ++keyframe_index_;
  for (int i = 0; i < particle_count_; ++i) {
    RecordTrajectory(&storage_.particles[static_cast<std::size_t>(i)], timestamp_s);
  }
  const std::uint64_t t3 = Now();
  for (int i = 0; i < particle_count_; ++i) UpdateLandmarks(i);
  const std::uint64_t t4 = Now();
  telemetry_.time_search_ns = t1 - t0;
  telemetry_.time_propose_ns = t2 - t1;
  telemetry_.time_resample_ns = t3 - t2;
  telemetry_.time_landmarks_ns = t4 - t3;
  telemetry_.hypotheses = hypothesis_count_;
  telemetry_.candidates = candidate_count_;
  return Status::Ok();
}

Status MonoSlamCore::CheckMapConsistency() const {
  // The best candidate must explain a fair share of the landmarks it sees; else every
  // hypothesis was false (or the map is gone) and committing would corrupt the map: the key
  // frame fails (NotFound, state unchanged) and the next frame tries again from the same key
  // frame with a longer baseline.
  const MonoCandidate* best = nullptr;
  for (int k = 0; k < candidate_count_; ++k) {
    const MonoCandidate& c = storage_.candidates[static_cast<std::size_t>(k)];
    if (best == nullptr || c.log_weight > best->log_weight) best = &c;
  }
  if (best == nullptr) return Status::NotFound();
  if (best->seen < params_.min_scale_landmarks) return Status::Ok();  // too few to judge
  const float fraction = static_cast<float>(best->inliers) / static_cast<float>(best->seen);
  return fraction >= params_.min_landmark_inlier_fraction ? Status::Ok() : Status::NotFound();
}

bool MonoSlamCore::UsableForScale(const Landmark& lm, const Se3f& world_T_camera) const {
  if (lm.state == LandmarkState::kTriangulated) {
    const float d = (lm.world_p - world_T_camera.translation()).norm();
    const float tr = lm.covariance.Trace();
    return d > 0.0f && tr >= 0.0f &&
           tr < params_.max_relative_depth_sigma * params_.max_relative_depth_sigma * d * d;
  }
  if (lm.state == LandmarkState::kInverseDepth) {
    const float rho = lm.inverse_depth.z();
    const float var = lm.covariance.v[5];
    return rho > 0.0f && var >= 0.0f &&
           var < params_.max_relative_depth_sigma * params_.max_relative_depth_sigma * rho * rho;
  }
  return false;
}

int MonoSlamCore::GatherMapObservations(int j) {
  const MonoParticle& p = storage_.particles[static_cast<std::size_t>(j)];
  const Span<const LandmarkRef> t = table(j);
  int n = 0;
  std::int32_t e = 0;
  for (std::int32_t b = 0; b < frame_count_ && e < p.landmark_count; ++b) {
    const std::uint32_t track = storage_.frame[static_cast<std::size_t>(b)].track_id;
    while (e < p.landmark_count && t[static_cast<std::size_t>(e)].track_id < track) ++e;
    if (e == p.landmark_count || t[static_cast<std::size_t>(e)].track_id != track) continue;
    const Landmark& lm = storage_.pool->get(t[static_cast<std::size_t>(e)].id);
    if (!UsableForScale(lm, p.world_T_camera)) continue;
    MapObservation& o = storage_.map_obs[static_cast<std::size_t>(n)];
    if (lm.state == LandmarkState::kInverseDepth) {
      Mat3f c;
      if (!InverseDepthWorld(lm, &o.world_p, &c)) continue;
      o.covariance = SymMat3f::FromFull(c);
    } else {
      o.world_p = lm.world_p;
      o.covariance = lm.covariance;
    }
    o.z = storage_.frame_z[static_cast<std::size_t>(b)];
    storage_.map_obs_frame[static_cast<std::size_t>(n)] = b;
    ++n;
  }
  map_obs_count_ = n;
  return n;
}

void MonoSlamCore::ProposeCandidates(int hypotheses) {
  candidate_count_ = 0;
  for (int j = 0; j < particle_count_; ++j) {
    const MonoParticle& p = storage_.particles[static_cast<std::size_t>(j)];
    const int n_obs = GatherMapObservations(j);
    const Span<const MapObservation> obs(storage_.map_obs.data(), static_cast<std::size_t>(n_obs));
    // Optionally one more component: the particle's constant-velocity prediction with a wide
    // covariance (motion_prior_rotation_rad / _direction_rad), so that the map keeps the
    // track when every hypothesis of the search is false (high outlier rates, low parallax).
    const int components = hypotheses + (params_.velocity_component ? 1 : 0);
    for (int h = 0; h < components; ++h) {
      const mono::MotionHypothesis& hyp =
          h < hypotheses ? (*storage_.hypotheses)[static_cast<std::size_t>(h)]
                         : ConstantVelocityHypothesis(p);
      MonoCandidate& c = storage_.candidates[static_cast<std::size_t>(candidate_count_++)];
      c.parent = static_cast<std::int16_t>(j);
      c.hypothesis = static_cast<std::int16_t>(h);
      if (params_.proposal == Proposal::kMapRefined && ProposeRefined(j, hyp, obs, &c)) continue;

      So3f R;
      Vec3f t;
      static_cast<void>(SampleRelativeMotion(hyp, params_.proposal_inflation, rng_, &R, &t));
      float s = 0.0f;
      float sigma_s = 0.0f;
      if (t.squaredNorm() > 0.25f) {
        EstimateStepLength(p, R, t, obs, &s, &sigma_s);
        const float drawn = s + sigma_s * rng_.Normal();
        if (drawn > 0.0f && std::isfinite(drawn)) s = drawn;
      } else {
        t.setZero();  // pure rotation: the camera turns in place
      }
      c.previous_T_camera = Se3f(R, s * t);
      c.world_T_camera = p.world_T_camera * c.previous_T_camera;
      c.log_weight = p.log_weight + WeighCandidate(j, c.world_T_camera, &c);
    }
  }
}

void MonoSlamCore::EstimateStepLength(const MonoParticle& p, const So3f& R, const Vec3f& t,
                                      Span<const MapObservation> obs, float* s, float* sigma_s) {
  ScaleParams sp;
  sp.sigma = noise_.sigma;
  sp.gate_mahalanobis2 = params_.gate_mahalanobis2;
  sp.min_landmarks = params_.min_scale_landmarks;
  ScaleEstimate est;
  if (EstimateScale(p.world_T_camera, R, t, obs, sp, storage_.scratch, &est).ok()) {
    *s = est.scale;
    *sigma_s = std::sqrt(est.variance);
    return;
  }
  // Constant velocity: the previous step length (1 after initialisation).
  const float previous_step = p.previous_T_camera.translation().norm();
  *s = previous_step > 0.0f ? previous_step : 1.0f;
  *sigma_s = params_.fallback_scale_sigma * *s;
  ++telemetry_.scale_fallbacks;
}

const mono::MotionHypothesis& MonoSlamCore::ConstantVelocityHypothesis(const MonoParticle& p) {
  mono::MotionHypothesis& h = velocity_hypothesis_;
  h = mono::MotionHypothesis{};
  h.camera1_R_camera2 = p.previous_T_camera.rotation();
  const float len = p.previous_T_camera.translation().norm();
  h.camera1_t_camera2 = len > 0.0f ? Vec3f(p.previous_T_camera.translation() / len) : Vec3f::Zero();
  const float sr = params_.motion_prior_rotation_rad;
  const float st = params_.motion_prior_direction_rad;
  for (int k = 0; k < 3; ++k) h.covariance(k, k) = sr * sr;
  for (int k = 3; k < 5; ++k) h.covariance(k, k) = st * st;
  h.flags = len > 0.0f ? mono::kHypothesisRefined : mono::kHypothesisDegenerate;
  return h;
}

bool MonoSlamCore::ProposeRefined(int j, const mono::MotionHypothesis& hyp,
                                  Span<const MapObservation> obs, MonoCandidate* c) {
  const MonoParticle& p = storage_.particles[static_cast<std::size_t>(j)];
  const So3f& R = hyp.camera1_R_camera2;
  Vec3f t = hyp.camera1_t_camera2;
  float s = 0.0f;
  float sigma_s = 0.0f;
  const bool degenerate = !(t.squaredNorm() > 0.25f);
  if (degenerate) {
    t.setZero();
  } else {
    EstimateStepLength(p, R, t, obs, &s, &sigma_s);
  }
  const float k2 = params_.proposal_inflation * params_.proposal_inflation;
  Mat6f prior = k2 * RelativePoseCovariance(hyp, s, sigma_s * sigma_s);
  // A floor on the translation block: a pure rotation (or a 0-length step) fixes none of it.
  const float step = p.previous_T_camera.translation().norm();
  const float floor_sigma = params_.fallback_scale_sigma * (step > 0.0f ? step : 1.0f) *
                            (degenerate ? 1.0f : 0.05f);
  for (int k = 0; k < 3; ++k) prior(k, k) += floor_sigma * floor_sigma;
  for (int k = 3; k < 6; ++k) prior(k, k) += 1e-10f;
  const Se3f mean = p.world_T_camera * Se3f(R, s * t);
  RefinedProposal rp;
  if (!RefineProposal(mean, prior, obs, noise_, params_.gate_mahalanobis2, 5, &rp).ok()) return false;
  Cholesky<float, 6> chol;
  if (!chol.Compute(rp.covariance)) return false;
  Vec6f n;
  for (int k = 0; k < 6; ++k) n(k) = rng_.Normal();
  c->world_T_camera = rp.mean * Se3f::Exp(chol.L() * n);
  c->previous_T_camera = p.world_T_camera.Inverse() * c->world_T_camera;
  c->log_weight = p.log_weight + rp.log_evidence;
  c->inliers = static_cast<std::int16_t>(rp.inliers);
  c->seen = static_cast<std::int16_t>(obs.size());
  return true;
}

float MonoSlamCore::WeighCandidate(int j, const Se3f& world_T_camera, MonoCandidate* c) const {
  // Eq. 7 over the particle's landmarks seen in this frame (candidates carry no position).
  const MonoParticle& p = storage_.particles[static_cast<std::size_t>(j)];
  const Span<const LandmarkRef> t = table(j);
  const float log_eps = std::log(params_.outlier_probability > 0.0f ? params_.outlier_probability : 1e-6f);
  float log_w = 0.0f;
  std::int32_t e = 0;
  c->inliers = 0;
  c->seen = 0;
  for (std::int32_t b = 0; b < frame_count_ && e < p.landmark_count; ++b) {
    const std::uint32_t track = storage_.frame[static_cast<std::size_t>(b)].track_id;
    while (e < p.landmark_count && t[static_cast<std::size_t>(e)].track_id < track) ++e;
    if (e == p.landmark_count || t[static_cast<std::size_t>(e)].track_id != track) continue;
    const Landmark& lm = storage_.pool->get(t[static_cast<std::size_t>(e)].id);
    if (lm.state == LandmarkState::kCandidate) continue;
    Vec2f z_hat;
    Mat23f J;
    const bool in_front =
        lm.state == LandmarkState::kTriangulated
            ? PredictObservation(world_T_camera, lm.world_p, &z_hat, &J)
            : PredictInverseDepth(lm.world_T_anchor, lm.inverse_depth, world_T_camera, &z_hat, &J);
    ObservationTerm term;
    ++c->seen;
    if (!in_front) {
      log_w += log_eps;  // a landmark behind the camera: only the outlier explains it
      continue;
    }
    const Mat2f S = InnovationCovariance(J, lm.covariance.Full(), noise_.sigma);
    if (EvaluateObservation(storage_.frame_z[static_cast<std::size_t>(b)] - z_hat, S, noise_, &term)) {
      log_w += term.log_ratio;
      if (term.mahalanobis2 <= params_.gate_mahalanobis2) ++c->inliers;
    }
  }
  return log_w;
}

Status MonoSlamCore::ResampleCandidates() {
  const std::size_t c = static_cast<std::size_t>(candidate_count_);
  float max_lw = -INFINITY;
  int best_c = 0;
  for (std::size_t k = 0; k < c; ++k) {
    const float lw = storage_.candidates[k].log_weight;
    if (lw > max_lw) {
      max_lw = lw;
      best_c = static_cast<int>(k);
    }
  }
  if (!std::isfinite(max_lw)) return Status::Internal();
  float sum = 0.0f;
  float sum_sq = 0.0f;
  for (std::size_t k = 0; k < c; ++k) {
    const float w = std::exp(storage_.candidates[k].log_weight - max_lw);
    storage_.candidate_weights[k] = std::isfinite(w) ? w : 0.0f;
    sum += storage_.candidate_weights[k];
  }
  for (std::size_t k = 0; k < c; ++k) {
    const float w = storage_.candidate_weights[k] / sum;
    sum_sq += w * w;
  }
  const std::size_t n = static_cast<std::size_t>(particle_count_);
  const Span<std::uint32_t> idx(storage_.indices.data(), n);
  RBSLAM_TRY(SystematicResample(Span<const float>(storage_.candidate_weights.data(), c), rng_, idx));
  telemetry_.neff = sum_sq > 0.0f ? 1.0f / sum_sq : 0.0f;
  // Build the new particle set; children of one parent share its landmarks (Retain).
  const std::size_t l = static_cast<std::size_t>(storage_.max_landmarks);
  int best_child = -1;
  float best_child_lw = -INFINITY;
  for (std::size_t k = 0; k < n; ++k) {
    const MonoCandidate& cand = storage_.candidates[idx[k]];
    const MonoParticle& parent = storage_.particles[static_cast<std::size_t>(cand.parent)];
    MonoParticle& child = storage_.next_particles[k];
    child.world_T_camera = cand.world_T_camera;
    child.previous_T_camera = cand.previous_T_camera;
    child.log_weight = 0.0f;
    child.hypothesis = cand.hypothesis;
    child.landmark_count = parent.landmark_count;
    child.trajectory = parent.trajectory;
    if (child.trajectory != kNoNode) storage_.trajectories->Retain(child.trajectory);
    const LandmarkRef* from = &storage_.tables[static_cast<std::size_t>(cand.parent) * l];
    LandmarkRef* to = &storage_.next_tables[k * l];
    for (int e = 0; e < parent.landmark_count; ++e) {
      to[e] = from[e];
      storage_.pool->Retain(from[e].id);
    }
    const bool is_best = static_cast<int>(idx[k]) == best_c;
    if (is_best || cand.log_weight > best_child_lw) {
      best_child_lw = is_best ? INFINITY : cand.log_weight;
      best_child = static_cast<int>(k);
    }
  }
  // Release the old set, then swap buffers.
  for (std::size_t j = 0; j < n; ++j) {
    MonoParticle& old = storage_.particles[j];
    const LandmarkRef* t = &storage_.tables[j * l];
    for (int e = 0; e < old.landmark_count; ++e) storage_.pool->Release(t[e].id);
    old.landmark_count = 0;
    if (old.trajectory != kNoNode) storage_.trajectories->Release(old.trajectory);
    old.trajectory = kNoNode;
  }
  std::swap(storage_.particles, storage_.next_particles);
  std::swap(storage_.tables, storage_.next_tables);
  best_ = best_child < 0 ? 0 : best_child;
  return Status::Ok();
}

}  // namespace rbslam::mono_slam
