// MonoSlamCore: the landmark update of one particle at a key frame (Tomono, ICRA 2007,
// Sec. V-D) and the table/pool bookkeeping (copy-on-write, eviction, exhaustion).
#include <cmath>

#include "rbslam/mono_slam/inverse_depth.h"
#include "rbslam/mono_slam/mono_slam.h"
#include "rbslam/mono_slam/triangulation.h"

namespace rbslam::mono_slam {
namespace {

constexpr std::uint8_t kUnseen = 0;
constexpr std::uint8_t kSeen = 1;
constexpr std::uint8_t kDrop = 2;

}  // namespace

bool MonoSlamCore::MakeEntryWritable(int i, int entry) {
  LandmarkRef& ref = table(i)[static_cast<std::size_t>(entry)];
  std::uint16_t id = ref.id;
  if (!storage_.pool->MakeWritable(&id).ok()) {
    ++telemetry_.pool_exhausted;
    return false;
  }
  ref.id = id;
  return true;
}

std::uint16_t MonoSlamCore::ReleaseEntry(int i, int entry) {
  const std::uint16_t id = table(i)[static_cast<std::size_t>(entry)].id;
  storage_.pool->Release(id);
  return id;
}

void MonoSlamCore::EvictOldest(int i) {
  // The entry seen longest ago by this particle (candidates first: they have no position).
  MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  Span<LandmarkRef> t = table(i);
  int victim = -1;
  std::uint64_t victim_key = ~std::uint64_t{0};
  for (int e = 0; e < p.landmark_count; ++e) {
    if (storage_.seen[static_cast<std::size_t>(e)] == kSeen) continue;
    const bool candidate = storage_.pool->get(t[static_cast<std::size_t>(e)].id).state ==
                           LandmarkState::kCandidate;
    const std::uint64_t key = (candidate ? 0u : std::uint64_t{1} << 32) |
                              t[static_cast<std::size_t>(e)].last_seen;
    if (key < victim_key) {
      victim_key = key;
      victim = e;
    }
  }
  if (victim < 0) return;
  ReleaseEntry(i, victim);
  RemoveLandmarkAt(t, &p.landmark_count, victim);
  for (int e = victim; e < p.landmark_count; ++e) {
    storage_.seen[static_cast<std::size_t>(e)] = storage_.seen[static_cast<std::size_t>(e + 1)];
  }
  ++telemetry_.table_evictions;
}

bool MonoSlamCore::InsertNewLandmark(int i, const Landmark& lm) {
  MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  Span<LandmarkRef> t = table(i);
  if (p.landmark_count >= storage_.max_landmarks) EvictOldest(i);
  if (p.landmark_count >= storage_.max_landmarks) return false;
  const Result<std::uint16_t> id = storage_.pool->Allocate();
  if (!id.ok()) {
    ++telemetry_.pool_exhausted;
    return false;
  }
  storage_.pool->mutable_get(*id) = lm;
  LandmarkRef ref;
  ref.track_id = lm.track_id;
  ref.last_seen = keyframe_index_;
  ref.id = *id;
  // Keep `seen` aligned with the table (the new entry counts as seen).
  const int at = FindInsertPosition(t, p.landmark_count, lm.track_id);
  if (!InsertLandmark(t, &p.landmark_count, ref)) {
    storage_.pool->Release(*id);
    return false;
  }
  for (int e = p.landmark_count - 1; e > at; --e) {
    storage_.seen[static_cast<std::size_t>(e)] = storage_.seen[static_cast<std::size_t>(e - 1)];
  }
  storage_.seen[static_cast<std::size_t>(at)] = kSeen;
  return true;
}

int MonoSlamCore::FindInsertPosition(Span<const LandmarkRef> t, int count, std::uint32_t track) {
  int lo = 0;
  int hi = count;
  while (lo < hi) {
    const int mid = lo + (hi - lo) / 2;
    if (t[static_cast<std::size_t>(mid)].track_id < track) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

void MonoSlamCore::AddNewLandmark(int i, int b) {
  const MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  const BearingObservation& o = storage_.frame[static_cast<std::size_t>(b)];
  Landmark lm;
  lm.world_T_anchor = p.world_T_camera;
  lm.anchor_bearing = o.bearing;
  lm.track_id = o.track_id;
  lm.anchor_keyframe = keyframe_index_;
  lm.last_keyframe = keyframe_index_;
  lm.views = 1;
  lm.state = LandmarkState::kCandidate;
  if (params_.landmark_update == LandmarkUpdate::kInverseDepth) {
    Vec3f m;
    Mat3f cov;
    if (!InitInverseDepth(o.bearing, InverseDepthPriorParams(), &m, &cov)) return;
    lm.inverse_depth = m;
    lm.covariance = SymMat3f::FromFull(cov);
    // Not used for weights or scale until a second view has updated it (state stays a
    // candidate until then: one view says nothing about the depth).
  }
  static_cast<void>(InsertNewLandmark(i, lm));
}

bool MonoSlamCore::UpdateInverseDepthEntry(int i, int e, const Vec2f& z) {
  const MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  const Landmark& lm = storage_.pool->get(table(i)[static_cast<std::size_t>(e)].id);
  Vec3f m = lm.inverse_depth;
  Mat3f cov = lm.covariance.Full();
  if (!UpdateInverseDepth(lm.world_T_anchor, p.world_T_camera, z, noise_.sigma, 1e-6f, &m, &cov).ok()) {
    return false;
  }
  if (!MakeEntryWritable(i, e)) return false;
  Landmark& w = storage_.pool->mutable_get(table(i)[static_cast<std::size_t>(e)].id);
  w.inverse_depth = m;
  w.covariance = SymMat3f::FromFull(cov);
  w.state = LandmarkState::kInverseDepth;  // a candidate becomes usable after its second view
  if (w.views < 0xFFFFu) ++w.views;
  w.last_keyframe = keyframe_index_;
  Vec3f wp;
  Mat3f wc;
  if (InverseDepthToWorld(w.world_T_anchor, m, cov, &wp, &wc)) w.world_p = wp;
  return true;
}

InverseDepthPrior MonoSlamCore::InverseDepthPriorParams() const {
  InverseDepthPrior prior;
  prior.rho = params_.inverse_depth_rho;
  prior.rho_sigma = params_.inverse_depth_rho_sigma;
  prior.sigma = noise_.sigma;
  return prior;
}

void MonoSlamCore::UpdateLandmarks(int i) {
  MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  TriangulationParams tp;
  tp.min_parallax_rad = params_.min_parallax_rad;
  tp.sigma = noise_.sigma;
  for (int e = 0; e < p.landmark_count; ++e) storage_.seen[static_cast<std::size_t>(e)] = kUnseen;
  // Pass 1: the tracks the particle has (no insertion or removal, so indices stay valid);
  // tracks it does not have are remembered in `scratch` (frame indices as floats are exact
  // below 2^24).
  std::int32_t fresh = 0;
  std::int32_t e = 0;
  for (std::int32_t b = 0; b < frame_count_; ++b) {
    const std::uint32_t track = storage_.frame[static_cast<std::size_t>(b)].track_id;
    Span<LandmarkRef> t = table(i);
    while (e < p.landmark_count && t[static_cast<std::size_t>(e)].track_id < track) ++e;
    if (e == p.landmark_count || t[static_cast<std::size_t>(e)].track_id != track) {
      storage_.scratch[static_cast<std::size_t>(fresh++)] = static_cast<float>(b);
      continue;
    }
    storage_.seen[static_cast<std::size_t>(e)] = kSeen;
    UpdateOne(i, e, b, tp);
  }
  // Pass 2: drop what pass 1 marked and candidates whose track is lost (no second view).
  Span<LandmarkRef> t = table(i);
  int w = 0;
  for (int r = 0; r < p.landmark_count; ++r) {
    const std::uint8_t mark = storage_.seen[static_cast<std::size_t>(r)];
    const bool lost_candidate =
        mark == kUnseen &&
        storage_.pool->get(t[static_cast<std::size_t>(r)].id).state == LandmarkState::kCandidate;
    if (mark == kDrop || lost_candidate) {
      storage_.pool->Release(t[static_cast<std::size_t>(r)].id);
      continue;
    }
    t[static_cast<std::size_t>(w)] = t[static_cast<std::size_t>(r)];
    storage_.seen[static_cast<std::size_t>(w)] = mark;
    ++w;
  }
  p.landmark_count = w;
  // Pass 3: candidates for new tracks.
  for (std::int32_t k = 0; k < fresh; ++k) {
    AddNewLandmark(i, static_cast<int>(storage_.scratch[static_cast<std::size_t>(k)]));
  }
}

void MonoSlamCore::UpdateOne(int i, int e, int b, const TriangulationParams& tp) {
  const MonoParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  LandmarkRef& ref = table(i)[static_cast<std::size_t>(e)];
  const Landmark& lm = storage_.pool->get(ref.id);
  const Vec3f& q = storage_.frame[static_cast<std::size_t>(b)].bearing;
  const Vec2f& z = storage_.frame_z[static_cast<std::size_t>(b)];
  if (lm.state == LandmarkState::kCandidate) {
    if (params_.landmark_update == LandmarkUpdate::kInverseDepth) {
      if (UpdateInverseDepthEntry(i, e, z)) table(i)[static_cast<std::size_t>(e)].last_seen = keyframe_index_;
      return;
    }
    Triangulation tri;
    if (!TriangulateTwoView(lm.world_T_anchor, lm.anchor_bearing, p.world_T_camera, q, tp, &tri).ok() ||
        tri.rms_error > 3.0f * noise_.sigma) {
      return;  // not enough parallax yet (or inconsistent): stays a candidate
    }
    if (!MakeEntryWritable(i, e)) return;
    Landmark& w = storage_.pool->mutable_get(table(i)[static_cast<std::size_t>(e)].id);
    w.world_p = tri.world_p;
    w.covariance = SymMat3f::FromFull(tri.covariance);
    w.state = LandmarkState::kTriangulated;
    w.views = 2;
    w.last_keyframe = keyframe_index_;
    table(i)[static_cast<std::size_t>(e)].last_seen = keyframe_index_;
    return;
  }
  // A registered landmark: gate against the particle's prediction.
  Vec2f z_hat;
  Mat23f J;
  const bool in_front =
      lm.state == LandmarkState::kTriangulated
          ? PredictObservation(p.world_T_camera, lm.world_p, &z_hat, &J)
          : PredictInverseDepth(lm.world_T_anchor, lm.inverse_depth, p.world_T_camera, &z_hat, &J);
  ObservationTerm term;
  const bool inlier =
      in_front && EvaluateObservation(z - z_hat, InnovationCovariance(J, lm.covariance.Full(), noise_.sigma),
                                      noise_, &term) &&
      term.mahalanobis2 <= params_.gate_mahalanobis2;
  if (!inlier) {
    if (++ref.outlier_streak >= params_.max_outlier_streak) storage_.seen[static_cast<std::size_t>(e)] = kDrop;
    return;
  }
  ref.outlier_streak = 0;
  ref.last_seen = keyframe_index_;
  if (lm.state == LandmarkState::kInverseDepth) {
    static_cast<void>(UpdateInverseDepthEntry(i, e, z));
    return;
  }
  // The paper's rule: re-triangulate from (anchor, current) and keep the smaller covariance.
  Triangulation tri;
  if (!TriangulateTwoView(lm.world_T_anchor, lm.anchor_bearing, p.world_T_camera, q, tp, &tri).ok() ||
      tri.rms_error > 3.0f * noise_.sigma || !SmallerCovariance(tri.covariance, lm.covariance.Full())) {
    return;
  }
  if (!MakeEntryWritable(i, e)) return;
  Landmark& w = storage_.pool->mutable_get(table(i)[static_cast<std::size_t>(e)].id);
  w.world_p = tri.world_p;
  w.covariance = SymMat3f::FromFull(tri.covariance);
  if (w.views < 0xFFFFu) ++w.views;
  w.last_keyframe = keyframe_index_;
}

}  // namespace rbslam::mono_slam
