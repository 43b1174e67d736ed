#include "rbslam/grid/grid_slam.h"

#include <cmath>

#include "rbslam/base/resampling.h"
#include "rbslam/grid/internal/grid_localisation_model.h"
#include "rbslam/grid/odometry_model.h"
#include "rbslam/grid/proposal_gaussians.h"
#include "rbslam/grid/scan_integration.h"
#include "rbslam/grid/scan_matcher.h"

namespace rbslam {
namespace {

bool IsFinitePose(const Se2f& p) {
  return std::isfinite(p.x()) && std::isfinite(p.y()) && std::isfinite(p.theta());
}

}  // namespace

GridSlamCore::GridSlamCore(const GridSlamStorage& storage) : storage_(storage) {
  RBSLAM_ASSERT(storage.particles.size() == storage.maps.size());
  RBSLAM_ASSERT(storage.tables.size() ==
                storage.particles.size() * static_cast<std::size_t>(storage.table_patches));
  RBSLAM_ASSERT(storage.pending_ranges.size() ==
                storage.pending.size() * static_cast<std::size_t>(storage.max_beams));
  RBSLAM_ASSERT(storage.endpoints.size() == storage.pending_ranges.size());
}

const GridParticle& GridSlamCore::particle(int i) const {
  RBSLAM_ASSERT(i >= 0 && i < particle_count_);
  return storage_.particles[static_cast<std::size_t>(i)];
}

float GridSlamCore::weight(int i) const {
  RBSLAM_ASSERT(i >= 0 && i < particle_count_);
  return storage_.weights[static_cast<std::size_t>(i)];
}

const OccupancyGrid& GridSlamCore::map(int i) const {
  RBSLAM_ASSERT(i >= 0 && i < particle_count_);
  return storage_.maps[static_cast<std::size_t>(i)];
}

int GridSlamCore::CopyTrajectory(int i, Span<TrajectoryPoint> out) const {
  return storage_.trajectories->Copy(particle(i).trajectory, out);
}

int GridSlamCore::TrajectoryLength(int i) const {
  return storage_.trajectories->Length(particle(i).trajectory);
}

Status GridSlamCore::Init(const GridSlamParams& params, const Se2f& world_T_robot_start) {
  RBSLAM_TRY(params.Validate());
  if (!IsFinitePose(world_T_robot_start)) return Status::InvalidArgument();
  const int capacity = static_cast<int>(storage_.particles.size());
  const int n = params.particles == 0 ? capacity : params.particles;
  if (n > capacity) return Status::OutOfRange();
  RBSLAM_TRY(params.map.Validate(kMaxGeometryPatches));  // the extent costs no memory
  if (params.look_ahead.localisation_particles >
          static_cast<int>(storage_.look_ahead.first.size()) ||
      params.look_ahead.steps >= static_cast<int>(storage_.pending.size())) {
    return Status::OutOfRange();
  }
  // Valid: reset everything.
  params_ = params;
  particle_count_ = n;
  storage_.pool->Reset();
  storage_.trajectories->Reset();
  for (std::uint16_t& id : storage_.tables) id = kNoPatch;
  const auto table = static_cast<std::size_t>(storage_.table_patches);
  for (int i = 0; i < capacity; ++i) {
    const auto u = static_cast<std::size_t>(i);
    storage_.maps[u] = OccupancyGrid(storage_.pool, storage_.tables.subspan(u * table, table),
                                     &params_.map);
    GridParticle& p = storage_.particles[u];
    p.world_T_robot = world_T_robot_start;
    p.log_weight = 0.0f;
    p.trajectory = kNoNode;
    storage_.weights[u] = 1.0f / static_cast<float>(n);
  }
  rng_.Seed(params.seed);
  telemetry_ = StepTelemetry{};
  telemetry_.patch_capacity = storage_.pool->capacity();
  odometry_accumulated_ = Se2f();
  updates_ = 0;
  best_ = 0;
  pending_head_ = 0;
  pending_count_ = 0;
  any_processed_ = false;
  initialized_ = true;
  return Status::Ok();
}

Status GridSlamCore::ValidateUpdate(const Se2f& u, const LaserScanView& scan,
                                    ScanCheck* check) const {
  if (check != nullptr) *check = ScanCheck{};
  if (!initialized_) return Status::FailedPrecondition();
  if (!IsFinitePose(u)) {
    if (check != nullptr) check->problem = ScanProblem::kOdometryNotFinite;
    return Status::InvalidArgument();
  }
  if (std::sqrt(u.x() * u.x() + u.y() * u.y()) > params_.max_translation_increment ||
      std::fabs(u.theta()) > params_.max_rotation_increment) {
    if (check != nullptr) check->problem = ScanProblem::kOdometryJump;
    return Status::InvalidArgument();
  }
  // 0 = no return and +inf = max range are acceptable here (LaserScan::Assign sets the policy).
  return CheckScan(scan.ranges, scan.angle_min, scan.angle_increment, scan.range_max,
                   storage_.max_beams, InvalidRangePolicy::kStored, check);
}

int GridSlamCore::PendingSlot(int logical) const {
  return (pending_head_ + logical) % static_cast<int>(storage_.pending.size());
}

LaserScanView GridSlamCore::PendingView(int slot) const {
  const PendingScan& p = storage_.pending[static_cast<std::size_t>(slot)];
  LaserScanView v;
  v.ranges = Span<const float>(storage_.pending_ranges.data() +
                                   static_cast<std::size_t>(slot) *
                                       static_cast<std::size_t>(storage_.max_beams),
                               static_cast<std::size_t>(p.count));
  v.angle_min = p.angle_min;
  v.angle_increment = p.angle_increment;
  v.range_max = p.range_max;
  return v;
}

Span<const BeamEndpoint> GridSlamCore::Endpoints(int slot) const {
  const PendingScan& p = storage_.pending[static_cast<std::size_t>(slot)];
  return Span<const BeamEndpoint>(storage_.endpoints.data() +
                                      static_cast<std::size_t>(slot) *
                                          static_cast<std::size_t>(storage_.max_beams),
                                  static_cast<std::size_t>(p.endpoints));
}

void GridSlamCore::Push(const Se2f& odometry, const LaserScanView& scan,
                        std::uint32_t scan_index) {
  RBSLAM_ASSERT(pending_count_ < static_cast<int>(storage_.pending.size()));
  const int slot = PendingSlot(pending_count_);
  const auto offset =
      static_cast<std::size_t>(slot) * static_cast<std::size_t>(storage_.max_beams);
  PendingScan& p = storage_.pending[static_cast<std::size_t>(slot)];
  p.odometry = odometry;
  p.angle_min = scan.angle_min;
  p.angle_increment = scan.angle_increment;
  p.range_max = scan.range_max;
  p.count = scan.count();
  p.scan_index = scan_index;
  CopyRanges(scan.ranges, scan.range_max, InvalidRangePolicy::kNoReturn,
             storage_.pending_ranges.data() + offset);
  p.endpoints = PrepareEndpoints(
      PendingView(slot), params_.observation, params_.map.resolution,
      storage_.endpoints.subspan(offset, static_cast<std::size_t>(storage_.max_beams)));
  ++pending_count_;
}

Status GridSlamCore::Update(const Se2f& odometry_increment, const LaserScanView& scan,
                            ScanCheck* check) {
  RBSLAM_TRY(ValidateUpdate(odometry_increment, scan, check));
  const std::uint32_t index = updates_++;
  odometry_accumulated_ = odometry_accumulated_ * odometry_increment;
  telemetry_.update_index = index;
  telemetry_.processed = false;
  telemetry_.processed_scan = -1;
  // Motion gating (GMapping linearUpdate / angularUpdate); a zero threshold disables its test.
  const bool gating = params_.min_translation > 0.0f || params_.min_rotation > 0.0f;
  if (gating && any_processed_) {
    const Se2f& a = odometry_accumulated_;
    const float moved = std::sqrt(a.x() * a.x() + a.y() * a.y());
    const bool far = params_.min_translation > 0.0f && moved >= params_.min_translation;
    const bool turned = params_.min_rotation > 0.0f && std::fabs(a.theta()) >= params_.min_rotation;
    if (!far && !turned) {
      telemetry_.pending_scans = pending_count_;
      return Status::Ok();
    }
  }
  any_processed_ = true;
  Push(odometry_accumulated_, scan, index);
  odometry_accumulated_ = Se2f();
  if (params_.proposal != Proposal::kLookAhead) {
    ProcessOldest(0);
  } else if (pending_count_ > params_.look_ahead.steps) {
    ProcessOldest(params_.look_ahead.steps);
  }
  telemetry_.pending_scans = pending_count_;
  return Status::Ok();
}

Status GridSlamCore::Flush() {
  if (!initialized_) return Status::FailedPrecondition();
  for (int guard = 0; pending_count_ > 0 && guard < static_cast<int>(storage_.pending.size());
       ++guard) {
    ProcessOldest(pending_count_ - 1);
  }
  telemetry_.pending_scans = pending_count_;
  return Status::Ok();
}

void GridSlamCore::ProposeOdometry(int i, int slot) {
  GridParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  const PendingScan& scan = storage_.pending[static_cast<std::size_t>(slot)];
  const Se2f x = SampleOdometry(p.world_T_robot, scan.odometry, params_.motion, rng_);
  p.log_weight += params_.weight_scale *
                  EndpointLogLikelihood(storage_.maps[static_cast<std::size_t>(i)],
                                        x * params_.robot_T_laser, Endpoints(slot),
                                        params_.observation);
  p.world_T_robot = x;
}

bool GridSlamCore::ProposeScanMatching(int i, int slot) {
  GridParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  const PendingScan& scan = storage_.pending[static_cast<std::size_t>(slot)];
  const OccupancyGrid& map = storage_.maps[static_cast<std::size_t>(i)];
  const Span<const BeamEndpoint> beams = Endpoints(slot);
  const Se2f predicted = p.world_T_robot * scan.odometry;
  // Odometry prior of the matcher: the motion model's std-devs in the predicted frame.
  PosePrior prior;
  prior.mean = predicted * params_.robot_T_laser;
  MotionSigmas(scan.odometry, params_.motion, &prior.sigma_x, &prior.sigma_y, &prior.sigma_theta);
  const SmpStart mode = params_.smp_start;
  ScanMatchResult match;  // not good until a climb ran
  if (mode != SmpStart::kPrediction) {
    const Se2f start = SampleOdometry(p.world_T_robot, scan.odometry,
                                      params_.motion.Scaled(params_.smp_start_scale), rng_) *
                       params_.robot_T_laser;
    match = MatchScan(map, start, beams, params_.observation, params_.matcher, &prior);
    telemetry_.smp_evaluations += match.evaluations;
  }
  const bool climb_from_prediction =
      mode == SmpStart::kPrediction || mode == SmpStart::kBoth ||
      (mode == SmpStart::kSampleThenPrediction && !match.good);
  if (climb_from_prediction) {
    const ScanMatchResult from_prediction =
        MatchScan(map, prior.mean, beams, params_.observation, params_.matcher, &prior);
    telemetry_.smp_evaluations += from_prediction.evaluations;
    // kBoth keeps the drawn start's match only when it is good and has the higher objective.
    const bool keep_drawn = mode == SmpStart::kBoth && match.good &&
                            !(from_prediction.good && from_prediction.objective >= match.objective);
    if (!keep_drawn) match = from_prediction;
  }
  if (!match.good) return false;
  const Se2f matched = match.world_T_laser * params_.robot_T_laser.Inverse();
  PoseGaussian g;
  const float log_eta =
      StencilGaussian(map, matched, predicted, scan.odometry, beams, 1, params_, &g);
  p.world_T_robot = SamplePoseGaussian(g, rng_);
  // Weight update w_t = w_{t-1} * eta^weight_scale, eta ~ sum_j tau_j * (stencil volume / K).
  p.log_weight += params_.weight_scale * log_eta;
  return true;
}

void GridSlamCore::ProposeLookAhead(int i, int look_ahead_steps, bool newest_counted) {
  GridParticle& p = storage_.particles[static_cast<std::size_t>(i)];
  const OccupancyGrid& map = storage_.maps[static_cast<std::size_t>(i)];
  Se2f odometry[16];
  Span<const BeamEndpoint> beams[16];
  RBSLAM_ASSERT(look_ahead_steps < 16);
  for (int j = 0; j <= look_ahead_steps; ++j) {
    const int slot = PendingSlot(j);
    odometry[j] = storage_.pending[static_cast<std::size_t>(slot)].odometry;
    beams[j] = Endpoints(slot);
  }
  std::int32_t evaluations = 0;
  const internal::GridLocalisationModel model(map, params_, odometry, beams, &evaluations);
  const LookAheadParams& la = params_.look_ahead;
  const LookAheadResult<Se2f> r =
      la.sampling == LookAheadSampling::kScanMatched
          ? SampleLookAheadGuided(model, p.world_T_robot, look_ahead_steps,
                                  la.localisation_particles, la.resample_threshold,
                                  la.motion_mixture, storage_.look_ahead, rng_)
          : SampleLookAhead(model, p.world_T_robot, look_ahead_steps, la.localisation_particles,
                            la.resample_threshold, storage_.look_ahead, rng_);
  p.world_T_robot = r.sample;
  telemetry_.lp_resamplings += r.resamplings;
  if (la.sampling == LookAheadSampling::kScanMatched) {
    telemetry_.smp_evaluations += evaluations;
    telemetry_.smp_fallbacks += look_ahead_steps + 1 - r.guided_steps;
  }
  // LP weight: only the newest scan z_{t+k} enters the weight; at the end of the data (Flush) the
  // newest scan was already counted by the previous step, so the weight is unchanged.
  if (!newest_counted) p.log_weight += params_.weight_scale * r.log_weight_increment;
}

void GridSlamCore::ProcessOldest(int look_ahead_steps) {
  RBSLAM_ASSERT(pending_count_ > 0 && look_ahead_steps < pending_count_);
  const int slot = pending_head_;
  const PendingScan& scan = storage_.pending[static_cast<std::size_t>(slot)];
  const bool newest_counted = look_ahead_steps < params_.look_ahead.steps;
  int fallbacks = 0;
  telemetry_.smp_evaluations = 0;
  telemetry_.smp_fallbacks = 0;
  telemetry_.lp_resamplings = 0;
  for (int i = 0; i < particle_count_; ++i) {
    switch (params_.proposal) {
      case Proposal::kOdometry:
        ProposeOdometry(i, slot);
        break;
      case Proposal::kScanMatching:
        if (!ProposeScanMatching(i, slot)) {
          ++fallbacks;
          ProposeOdometry(i, slot);
        }
        break;
      case Proposal::kLookAhead:
        ProposeLookAhead(i, look_ahead_steps, newest_counted);
        break;
    }
  }
  // Record poses and integrate the scan into each particle's map at its new pose.
  const LaserScanView view = PendingView(slot);
  int not_integrated = 0;
  int directory_full = 0;
  int gaps = 0;
  for (int i = 0; i < particle_count_; ++i) {
    GridParticle& p = storage_.particles[static_cast<std::size_t>(i)];
    const Result<TrajectoryNodeId> node =
        storage_.trajectories->Append(p.trajectory, {p.world_T_robot, scan.scan_index});
    if (node.ok()) {
      if (p.trajectory != kNoNode) storage_.trajectories->Release(p.trajectory);
      p.trajectory = node.value();
    } else {
      ++gaps;
    }
    OccupancyGrid& map = storage_.maps[static_cast<std::size_t>(i)];
    const Status st =
        IntegrateScan(map, p.world_T_robot * params_.robot_T_laser, view, params_.map_update);
    if (!st.ok()) {  // pool or directory exhausted: this particle's map misses the scan
      ++not_integrated;
      if (map.directory_full()) ++directory_full;
    }
  }
  telemetry_.processed = true;
  telemetry_.processed_scan = static_cast<std::int32_t>(scan.scan_index);
  telemetry_.smp_fallbacks += fallbacks;
  telemetry_.not_integrated = not_integrated;
  telemetry_.directory_full = directory_full;
  telemetry_.total_directory_full += static_cast<std::uint32_t>(directory_full);
  telemetry_.trajectory_gaps = gaps;
  telemetry_.total_not_integrated += static_cast<std::uint32_t>(not_integrated);
  telemetry_.total_trajectory_gaps += static_cast<std::uint32_t>(gaps);
  ++telemetry_.total_steps;
  pending_head_ = PendingSlot(1);
  --pending_count_;
  NormaliseAndResample();
  telemetry_.patches_in_use = storage_.pool->in_use();
  telemetry_.patch_capacity = storage_.pool->capacity();
  telemetry_.patches_peak = storage_.pool->peak_in_use();
  telemetry_.trajectory_nodes_in_use = storage_.trajectories->in_use();
}

void GridSlamCore::NormaliseAndResample() {
  const int n = particle_count_;
  float max_log = -1e30f;
  int best = 0;
  for (int i = 0; i < n; ++i) {
    const float lw = storage_.particles[static_cast<std::size_t>(i)].log_weight;
    if (lw > max_log) {
      max_log = lw;
      best = i;
    }
  }
  float sum = 0.0f;
  for (int i = 0; i < n; ++i) {
    GridParticle& p = storage_.particles[static_cast<std::size_t>(i)];
    p.log_weight -= max_log;
    if (p.log_weight < -80.0f) p.log_weight = -80.0f;  // keep exp() > 0 in float
    const float w = std::exp(p.log_weight);
    storage_.weights[static_cast<std::size_t>(i)] = w;
    sum += w;
  }
  float sum_sq = 0.0f;
  for (int i = 0; i < n; ++i) {
    float& w = storage_.weights[static_cast<std::size_t>(i)];
    w /= sum;
    sum_sq += w * w;
  }
  best_ = best;
  telemetry_.neff = 1.0f / sum_sq;
  telemetry_.resampled = false;
  if (telemetry_.neff < params_.resample_threshold * static_cast<float>(n)) {
    Resample();
    telemetry_.resampled = true;
    ++telemetry_.total_resamplings;
  }
  telemetry_.best_particle = best_;
}

void GridSlamCore::CopyParticle(int from, int to) {
  GridParticle& src = storage_.particles[static_cast<std::size_t>(from)];
  GridParticle& dst = storage_.particles[static_cast<std::size_t>(to)];
  if (src.trajectory != kNoNode) storage_.trajectories->Retain(src.trajectory);
  if (dst.trajectory != kNoNode) storage_.trajectories->Release(dst.trajectory);
  dst.trajectory = src.trajectory;
  dst.world_T_robot = src.world_T_robot;
  storage_.maps[static_cast<std::size_t>(to)].ShareFrom(
      storage_.maps[static_cast<std::size_t>(from)]);
}

void GridSlamCore::Resample() {
  const auto n = static_cast<std::size_t>(particle_count_);
  const Span<const float> w(storage_.weights.data(), n);
  const Span<std::uint32_t> idx(storage_.indices.data(), n);
  Status st = Status::Ok();
  switch (params_.resampling) {
    case ResamplingScheme::kSystematic: st = SystematicResample(w, rng_, idx); break;
    case ResamplingScheme::kStratified: st = StratifiedResample(w, rng_, idx); break;
    case ResamplingScheme::kResidual: st = ResidualResample(w, rng_, idx); break;
  }
  RBSLAM_ASSERT(st.ok());
  if (!st.ok()) return;
  Span<std::uint32_t> counts(storage_.counts.data(), n);
  for (std::size_t i = 0; i < n; ++i) counts[i] = 0;
  for (std::size_t i = 0; i < n; ++i) ++counts[idx[i]];
  // Best particle after resampling: the heaviest survivor.
  if (counts[static_cast<std::size_t>(best_)] == 0) {
    float best_w = -1.0f;
    for (std::size_t i = 0; i < n; ++i) {
      if (counts[i] > 0 && w[i] > best_w) {
        best_w = w[i];
        best_ = static_cast<std::int32_t>(i);
      }
    }
  }
  // In place: survivors stay where they are; each extra copy overwrites a dead particle.
  std::size_t dead = 0;
  for (std::size_t src = 0; src < n; ++src) {
    for (std::uint32_t c = 1; c < counts[src]; ++c) {
      while (dead < n && counts[dead] != 0) ++dead;
      RBSLAM_ASSERT(dead < n);
      CopyParticle(static_cast<int>(src), static_cast<int>(dead));
      ++dead;
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    storage_.particles[i].log_weight = 0.0f;
    storage_.weights[i] = 1.0f / static_cast<float>(n);
  }
}

}  // namespace rbslam
