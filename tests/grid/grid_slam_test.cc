// End-to-end tests of the grid RBPF on a synthetic room: a loop driven with biased odometry and
// scans ray-cast from the true poses (test_world.h).
#include "rbslam/grid/grid_slam.h"

#include <doctest/doctest.h>

#include <cmath>

#include "support/alloc_guard.h"
#include "test_world.h"

namespace rbslam {
namespace {

// Small configuration (the Cortex-M one): 8 particles, 91 beams, 128 x 128 cells (16 patches),
// 512 shared patches, 4096 trajectory nodes, LP up to 100 x 8.
using SmallConfig = GridSlamConfig<8, 91, 16, 512, 4096, 100, 8>;
using Small = GridSlam<SmallConfig>;
static_assert(sizeof(Small) <= 768 * 1024, "small filter budget: 768 KB");
// A pool far too small for 8 maps: exercises exhaustion.
using TinyPoolConfig = GridSlamConfig<8, 91, 16, 24, 2048, 10, 2>;
static_assert(sizeof(GridSlam<TinyPoolConfig>) <= 160 * 1024, "tiny-pool filter budget");
#if !RBSLAM_BARE_METAL
// The Intel-sized configuration (not instantiated as an object in this suite).
using IntelConfig = GridSlamConfig<30, 361, 1024, 6000, 60000, 100, 8>;
static_assert(sizeof(GridSlam<IntelConfig>) <= 9 * 1024 * 1024, "Intel filter budget: 9 MB");
#endif

Small slam;
GridSlam<TinyPoolConfig> tiny_pool_slam;

#if RBSLAM_BARE_METAL
constexpr int kMaxPath = 64;
#else
constexpr int kMaxPath = 200;
#endif

struct Path {
  Se2f truth[kMaxPath];
  Se2f odometry[kMaxPath];  // measured increments (biased)
  int count = 0;
};

/// A loop in the room: forward legs of 0.1 m steps and left turns of ~0.2 rad per step.
/// Odometry over-reports translation by 6 % and rotation by 0.012 rad per step.
Path MakeLoop(int max_steps) {
  Path p;
  RBSLAM_ASSERT(max_steps <= kMaxPath);
  Se2f pose(1.8f, 1.8f, 0.0f);
  const int legs[][2] = {{24, 0}, {8, 1}, {15, 0}, {8, 1}, {24, 0}, {8, 1}, {15, 0}, {8, 1}};
  p.truth[p.count] = pose;
  p.odometry[p.count] = Se2f();
  ++p.count;
  for (const auto& leg : legs) {
    for (int s = 0; s < leg[0] && p.count < max_steps; ++s) {
      const Se2f u = leg[1] == 0 ? Se2f(0.1f, 0.0f, 0.0f) : Se2f(0.02f, 0.0f, 0.19635f);
      pose = pose * u;
      p.truth[p.count] = pose;
      p.odometry[p.count] = Se2f(u.x() * 1.06f, u.y(), u.theta() + 0.012f);
      ++p.count;
    }
  }
  return p;
}

GridSlamParams RoomParams(Proposal proposal) {
  GridSlamParams params;
  params.proposal = proposal;
  params.seed = 42;
  params.map = GridGeometry::Centered(2.5f, 2.0f, 6.4f, 6.4f, 0.05f);
  params.motion.alpha1 = 0.2f;
  params.motion.alpha2 = 0.1f;
  params.motion.alpha3 = 0.2f;
  params.motion.alpha4 = 0.05f;
  params.motion.min_sigma_trans = 0.01f;
  params.motion.min_sigma_rot = 0.01f;
  params.observation.beam_step = 2;
  params.observation.scale = 0.5f;
#if RBSLAM_BARE_METAL
  params.look_ahead.localisation_particles = 16;
#else
  params.look_ahead.localisation_particles = 30;
#endif
  params.look_ahead.steps = 3;
  return params;
}

constexpr int kBeams = 91;
constexpr float kAngleMin = -1.5707963f;
constexpr float kAngleInc = 3.14159265f / 90.0f;
constexpr float kRangeMax = 8.0f;

struct RunStats {
  float final_error = 0.0f;     ///< [m] best particle vs truth at the end.
  float mean_error = 0.0f;      ///< [m] along the best particle's trajectory.
  float dead_reckoning = 0.0f;  ///< [m] odometry-only error at the end.
  int trajectory = 0;
};

/// Runs `steps` of the path through `filter`; scans get N(0, 1 cm) range noise.
template <class Filter>
RunStats Run(Filter& filter, const GridSlamParams& params, const Path& path, int steps) {
  REQUIRE(steps <= path.count);
  const test::SegmentWorld world = test::MakeRoom();
  static LaserScan<kBeams> scan;
  static TrajectoryPoint trajectory[kMaxPath];
  Pcg32 noise(99);
  RunStats stats;
  {
    test::NoHeapScope guard;
    REQUIRE(filter.Init(params, path.truth[0]).ok());
  }
  Se2f dead = path.truth[0];
  for (int t = 0; t < steps; ++t) {
    world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
    for (int i = 0; i < kBeams; ++i) {
      if (scan.ranges[i] < kRangeMax) scan.ranges[i] += 0.01f * noise.Normal();
    }
    dead = dead * path.odometry[t];
    test::NoHeapScope guard;
    const Status st = filter.Update(path.odometry[t], scan.view());
    REQUIRE(st.ok());
    const StepTelemetry& tm = filter.telemetry();
    if (tm.processed) {
      CHECK(tm.neff >= 1.0f - 1e-3f);
      CHECK(tm.neff <= static_cast<float>(filter.particle_count()) + 1e-3f);
      CHECK(tm.resampled ==
            (tm.neff < params.resample_threshold * static_cast<float>(filter.particle_count())));
      float sum_w = 0.0f;
      float sum_sq = 0.0f;
      for (int i = 0; i < filter.particle_count(); ++i) {
        sum_w += filter.weight(i);
        sum_sq += filter.weight(i) * filter.weight(i);
      }
      CHECK(sum_w == doctest::Approx(1.0f).epsilon(1e-4));
      if (!tm.resampled) CHECK(tm.neff == doctest::Approx(1.0f / sum_sq).epsilon(1e-3));
      CHECK(filter.weight(tm.best_particle) >= filter.weight(0) - 1e-6f);
    }
  }
  {
    test::NoHeapScope guard;
    REQUIRE(filter.Flush().ok());
  }
  CHECK(filter.pending_scans() == 0);
  const Se2f best = filter.best_pose();
  const Se2f& truth = path.truth[steps - 1];
  stats.final_error = std::hypot(best.x() - truth.x(), best.y() - truth.y());
  stats.dead_reckoning = std::hypot(dead.x() - truth.x(), dead.y() - truth.y());
  stats.trajectory = filter.CopyTrajectory(filter.best_particle(), Span<TrajectoryPoint>(trajectory));
  float sum = 0.0f;
  for (int i = 0; i < stats.trajectory; ++i) {
    const Se2f& x = trajectory[i].world_T_robot;
    const Se2f& g = path.truth[trajectory[i].scan_index];
    sum += std::hypot(x.x() - g.x(), x.y() - g.y());
    if (i > 0) CHECK(trajectory[i].scan_index > trajectory[i - 1].scan_index);
  }
  stats.mean_error = stats.trajectory > 0 ? sum / static_cast<float>(stats.trajectory) : 1e9f;
  return stats;
}

#if RBSLAM_BARE_METAL
constexpr int kSteps = 30;  // qemu-system-arm is ~10-30x slower than the host
#else
constexpr int kSteps = 111;  // the whole loop
#endif

// Runs `steps` scans of the room loop with `params` and checks that every scan is in the
// trajectory and that the final and mean errors stay below `final_m` and `mean_m`.
RunStats CheckRoomLoop(const char* label, const GridSlamParams& params, int steps, float final_m,
                       float mean_m) {
  static const Path path = MakeLoop(kMaxPath);
  const RunStats s = Run(slam, params, path, steps);
  MESSAGE(doctest::String(label), ": final ", s.final_error, " m, mean ", s.mean_error, " m, odometry ",
          s.dead_reckoning, " m, fallbacks ", slam.telemetry().smp_fallbacks);
  CHECK(s.trajectory == steps);
  CHECK(s.final_error < final_m);
  CHECK(s.mean_error < mean_m);
  return s;
}

TEST_CASE("OP tracks the room loop better than dead reckoning") {
  const RunStats s = CheckRoomLoop("OP", RoomParams(Proposal::kOdometry), kSteps, 0.25f, 0.2f);
  CHECK(s.dead_reckoning > 0.3f);
}

TEST_CASE("SMP tracks the room loop closely") {
  static const Path path = MakeLoop(kMaxPath);
  CheckRoomLoop("SMP", RoomParams(Proposal::kScanMatching), kSteps, 0.1f, 0.1f);
  // The first scan meets an empty map: every particle falls back to OP; the next ones match.
  const test::SegmentWorld world = test::MakeRoom();
  static LaserScan<kBeams> scan;
  test::NoHeapScope guard;
  REQUIRE(slam.Init(RoomParams(Proposal::kScanMatching), path.truth[0]).ok());
  for (int t = 0; t < 3; ++t) {
    world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
    REQUIRE(slam.Update(path.odometry[t], scan.view()).ok());
    CHECK(slam.telemetry().smp_fallbacks == (t == 0 ? 8 : 0));
    // Every particle's hill climb evaluates the start and at least one ring of 6 neighbours;
    // a poor match from the drawn start climbs again from the prediction (at most twice).
    CHECK(slam.telemetry().smp_evaluations >= 8 * 7);
    CHECK(slam.telemetry().smp_evaluations <= 2 * 8 * RoomParams(Proposal::kScanMatching).matcher.max_evaluations);
    if (t == 0) CHECK(slam.telemetry().smp_evaluations >= 2 * 8 * 7);
  }
}

TEST_CASE("SMP from motion-model starts tracks the room loop; the starts are drawn") {
  GridSlamParams from_prediction = RoomParams(Proposal::kScanMatching);
  from_prediction.smp_start = SmpStart::kPrediction;
  const RunStats predicted =
      CheckRoomLoop("SMP predicted starts", from_prediction, kSteps, 0.1f, 0.1f);
  for (const SmpStart start :
       {SmpStart::kSample, SmpStart::kSampleThenPrediction, SmpStart::kBoth}) {
    for (const float scale : {1.0f, 0.5f}) {
      GridSlamParams params = RoomParams(Proposal::kScanMatching);
      params.smp_start = start;
      params.smp_start_scale = scale;
      const char* label = start == SmpStart::kSample                ? "SMP sampled starts"
                          : start == SmpStart::kSampleThenPrediction ? "SMP sampled, then predicted"
                                                                     : "SMP both starts";
      const RunStats s = CheckRoomLoop(label, params, kSteps, 0.1f, 0.1f);
      // The draws are made: the same seed from the prediction gives another path.
      CHECK(s.mean_error != predicted.mean_error);
    }
  }
}

TEST_CASE("LP tracks the room loop, runs k scans behind and flushes") {
  static const Path path = MakeLoop(kMaxPath);
  GridSlamParams params = RoomParams(Proposal::kLookAhead);
  CheckRoomLoop("LP", params, kSteps, 0.15f, 0.15f);
  // The lag: after 5 updates with k = 3 only 2 scans are in the maps.
  const test::SegmentWorld world = test::MakeRoom();
  static LaserScan<kBeams> scan;
  test::NoHeapScope guard;
  REQUIRE(slam.Init(params, path.truth[0]).ok());
  for (int t = 0; t < 5; ++t) {
    world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
    REQUIRE(slam.Update(path.odometry[t], scan.view()).ok());
    CHECK(slam.telemetry().processed == (t >= 3));
    if (t >= 3) CHECK(slam.telemetry().processed_scan == t - 3);
  }
  CHECK(slam.pending_scans() == 3);
  CHECK(slam.TrajectoryLength(0) == 2);
  REQUIRE(slam.Flush().ok());
  CHECK(slam.pending_scans() == 0);
  CHECK(slam.TrajectoryLength(0) == 5);
  CHECK(slam.telemetry().processed_scan == 4);
  // k = 0: the one-step localisation proposal, no lag.
  params.look_ahead.steps = 0;
  REQUIRE(slam.Init(params, path.truth[0]).ok());
  for (int t = 0; t < 3; ++t) {
    world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
    REQUIRE(slam.Update(path.odometry[t], scan.view()).ok());
    CHECK(slam.telemetry().processed);
    CHECK(slam.telemetry().processed_scan == t);
    CHECK(slam.pending_scans() == 0);
  }
}

TEST_CASE("LP with scan-matched localisation particles tracks the room loop") {
  static const Path path = MakeLoop(kMaxPath);
  GridSlamParams params = RoomParams(Proposal::kLookAhead);
  params.look_ahead.sampling = LookAheadSampling::kScanMatched;
  CheckRoomLoop("LP matched", params, kSteps, 0.1f, 0.1f);
  // The first step meets an empty map: no guide at any look-ahead step (k + 1 per particle);
  // later every step matches.
  const test::SegmentWorld world = test::MakeRoom();
  static LaserScan<kBeams> scan;
  test::NoHeapScope guard;
  params.look_ahead.motion_mixture = 0.2f;
  REQUIRE(slam.Init(params, path.truth[0]).ok());
  const int k = params.look_ahead.steps;
  for (int t = 0; t < k + 3; ++t) {
    world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
    REQUIRE(slam.Update(path.odometry[t], scan.view()).ok());
    const StepTelemetry& tm = slam.telemetry();
    if (t < k) {
      CHECK_FALSE(tm.processed);
      continue;
    }
    CHECK(tm.processed);
    if (t == k) CHECK(tm.smp_fallbacks == 8 * (k + 1));
    if (t > k) CHECK(tm.smp_fallbacks == 0);
    CHECK(tm.smp_evaluations >= 8 * (k + 1) * 7);
  }
  // guide_on_poor_match: even the empty-map step is guided.
  params.look_ahead.guide_on_poor_match = true;
  REQUIRE(slam.Init(params, path.truth[0]).ok());
  for (int t = 0; t <= k; ++t) {
    world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
    REQUIRE(slam.Update(path.odometry[t], scan.view()).ok());
  }
  CHECK(slam.telemetry().processed);
  CHECK(slam.telemetry().smp_fallbacks == 0);
  params.look_ahead.guide_on_poor_match = false;
  // The paper's sampler makes no matches.
  params.look_ahead.sampling = LookAheadSampling::kOdometry;
  REQUIRE(slam.Init(params, path.truth[0]).ok());
  for (int t = 0; t < k + 2; ++t) {
    world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
    REQUIRE(slam.Update(path.odometry[t], scan.view()).ok());
    CHECK(slam.telemetry().smp_evaluations == 0);
  }
  // Bad mixture fractions and start counts are rejected.
  params.look_ahead.motion_mixture = 1.0f;
  CHECK(slam.Init(params, path.truth[0]) == Status::InvalidArgument());
  params.look_ahead.motion_mixture = -0.1f;
  CHECK(slam.Init(params, path.truth[0]) == Status::InvalidArgument());
  params.look_ahead.motion_mixture = 0.0f;
  params.look_ahead.guide_starts = 0;
  CHECK(slam.Init(params, path.truth[0]) == Status::InvalidArgument());
  params.look_ahead.guide_starts = kMaxGuideStarts + 1;
  CHECK(slam.Init(params, path.truth[0]) == Status::InvalidArgument());
}

TEST_CASE("LP scan-matched with a three-start mixture guide tracks the room loop") {
  static const Path path = MakeLoop(kMaxPath);
  GridSlamParams params = RoomParams(Proposal::kLookAhead);
  params.look_ahead.sampling = LookAheadSampling::kScanMatched;
  params.look_ahead.guide_starts = 3;
  // The first leg and turn (3 hill climbs per guide make this the slowest case).
  constexpr int kShort = kSteps < 40 ? kSteps / 2 : 40;
  const RunStats s = Run(slam, params, path, kShort);
  MESSAGE("LP matched, 3 starts: final ", s.final_error, " m, mean ", s.mean_error, " m");
  CHECK(s.trajectory == kShort);
  CHECK(s.final_error < 0.1f);
  CHECK(s.mean_error < 0.1f);
  // Three hill climbs per guide: more evaluations than one start on the same scans.
  const test::SegmentWorld world = test::MakeRoom();
  static LaserScan<kBeams> scan;
  std::int32_t evaluations[2] = {0, 0};
  for (int starts = 1; starts <= 3; starts += 2) {
    params.look_ahead.guide_starts = starts;
    test::NoHeapScope guard;
    REQUIRE(slam.Init(params, path.truth[0]).ok());
    for (int t = 0; t < params.look_ahead.steps + 2; ++t) {
      world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
      REQUIRE(slam.Update(path.odometry[t], scan.view()).ok());
    }
    evaluations[starts / 2] = slam.telemetry().smp_evaluations;
  }
  CHECK(evaluations[1] > 2 * evaluations[0]);
}

TEST_CASE("Same seed, same result; another seed, another result") {
  static const Path path = MakeLoop(kMaxPath);
  constexpr int kShort = 16;
  const GridSlamParams params = RoomParams(Proposal::kScanMatching);
  Run(slam, params, path, kShort);
  Se2f first[8];
  float first_w[8];
  for (int i = 0; i < 8; ++i) {
    first[i] = slam.pose(i);
    first_w[i] = slam.weight(i);
  }
  const int patches = slam.telemetry().patches_in_use;
  Run(slam, params, path, kShort);
  for (int i = 0; i < 8; ++i) {
    CHECK(slam.pose(i).x() == first[i].x());
    CHECK(slam.pose(i).y() == first[i].y());
    CHECK(slam.pose(i).theta() == first[i].theta());
    CHECK(slam.weight(i) == first_w[i]);
  }
  CHECK(slam.telemetry().patches_in_use == patches);
  GridSlamParams other = params;
  other.seed = 43;
  Run(slam, other, path, kShort);
  int same = 0;
  for (int i = 0; i < 8; ++i) same += slam.pose(i).x() == first[i].x() ? 1 : 0;
  CHECK(same < 8);
}

/// Everything observable about the filter, to compare before/after a rejected call.
struct Snapshot {
  Se2f pose[8];
  float weight[8];
  std::uint32_t update_index;
  int patches;
  int nodes;
  int pending;
  void Take(const Small& f) {
    for (int i = 0; i < f.particle_count(); ++i) {
      pose[i] = f.pose(i);
      weight[i] = f.weight(i);
    }
    update_index = f.telemetry().update_index;
    patches = f.patch_pool().in_use();
    nodes = f.trajectories().in_use();
    pending = f.pending_scans();
  }
  bool Equals(const Small& f) const {
    for (int i = 0; i < f.particle_count(); ++i) {
      if (!(pose[i].x() == f.pose(i).x() && pose[i].y() == f.pose(i).y() &&
            pose[i].theta() == f.pose(i).theta() && weight[i] == f.weight(i))) {
        return false;
      }
    }
    return update_index == f.telemetry().update_index && patches == f.patch_pool().in_use() &&
           nodes == f.trajectories().in_use() && pending == f.pending_scans();
  }
};

TEST_CASE("The map size does not change a run: same scans, 6.4 m and 819 m squares, same poses") {
  // The room loop with SMP in the 6.4 m square around the room and in squares of 819 m and
  // 3277 m around the same centre (their origins 407 m and 1636 m from the room): the cell
  // arithmetic is anchored on the cell lattice, not on the map's corner, so every pose and
  // weight is the same float, and the pool and trajectory use are the same.
  static const Path path = MakeLoop(kMaxPath);
  const GridSlamParams params = RoomParams(Proposal::kScanMatching);
  Run(slam, params, path, kSteps);
  static Snapshot small;
  small.Take(slam);
  const std::uint32_t resamplings = slam.telemetry().total_resamplings;
  const float sides[] = {819.2f, 3276.8f};
  for (const float side : sides) {
    CAPTURE(side);
    GridSlamParams big = params;
    big.map = GridGeometry::Centered(2.5f, 2.0f, side, side, 0.05f);
    REQUIRE(big.map.width > 16000);
    Run(slam, big, path, kSteps);
    CHECK(small.Equals(slam));
    CHECK(slam.telemetry().total_resamplings == resamplings);
  }
}

TEST_CASE("Bad input returns a Status and leaves the filter unchanged (rng included)") {
  static const Path path = MakeLoop(kMaxPath);
  const test::SegmentWorld world = test::MakeRoom();
  static LaserScan<kBeams> scan;
  static LaserScan<kBeams + 10> big;
  static Snapshot before;
  static Snapshot reference;
  GridSlamParams params = RoomParams(Proposal::kScanMatching);
  params.max_translation_increment = 0.5f;
  params.max_rotation_increment = 0.5f;
  // Update before Init (a minimal filter: the check comes before any capacity check).
  static GridSlam<GridSlamConfig<1, 1, 1, 1, 1, 1, 0>> fresh;
  world.Scan(path.truth[0], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
  {
    test::NoHeapScope guard;
    CHECK(fresh.Update(Se2f(), scan.view()) == Status::FailedPrecondition());
    CHECK(fresh.Flush() == Status::FailedPrecondition());
  }
  // Reference: 6 good steps.
  for (int pass = 0; pass < 2; ++pass) {
    test::NoHeapScope guard;
    REQUIRE(slam.Init(params, path.truth[0]).ok());
    for (int t = 0; t < 6; ++t) {
      world.Scan(path.truth[t], kBeams, kAngleMin, kAngleInc, kRangeMax, &scan);
      if (pass == 1 && t == 3) {
        before.Take(slam);
        const float nan = std::nanf("");
        CHECK(slam.Update(Se2f(nan, 0.0f, 0.0f), scan.view()) == Status::InvalidArgument());
        ScanCheck check;
        CHECK(slam.Update(Se2f(0.9f, 0.0f, 0.0f), scan.view(), &check) == Status::InvalidArgument());
        CHECK(check.problem == ScanProblem::kOdometryJump);
        CHECK(slam.Update(Se2f(0.0f, nan, 0.0f), scan.view(), &check) == Status::InvalidArgument());
        CHECK(check.problem == ScanProblem::kOdometryNotFinite);
        CHECK(slam.Update(Se2f(0.1f, 0.0f, 0.7f), scan.view()) == Status::InvalidArgument());
        LaserScanView bad = scan.view();
        const float saved = scan.ranges[10];
        scan.ranges[10] = nan;
        CHECK(slam.Update(path.odometry[t], bad) == Status::InvalidArgument());
        scan.ranges[10] = -1.0f;
        CHECK(slam.Update(path.odometry[t], bad, &check) == Status::InvalidArgument());
        CHECK(check.problem == ScanProblem::kNegative);
        CHECK(check.beam == 10);
        scan.ranges[10] = saved;
        bad.angle_increment = 0.0f;
        CHECK(slam.Update(path.odometry[t], bad) == Status::InvalidArgument());
        world.Scan(path.truth[t], kBeams + 10, kAngleMin, kAngleInc * 0.9f, kRangeMax, &big);
        CHECK(slam.Update(path.odometry[t], big.view()) == Status::OutOfRange());
        CHECK(before.Equals(slam));
        GridSlamParams bad_params = params;
        bad_params.particles = 9;
        CHECK(slam.Init(bad_params, path.truth[0]) == Status::OutOfRange());
        bad_params = params;
        bad_params.map.width = kMaxGridCells + 1;  // the extent is free, but bounded
        CHECK(slam.Init(bad_params, path.truth[0]) == Status::OutOfRange());
        bad_params = params;
        bad_params.look_ahead.steps = 9;
        CHECK(slam.Init(bad_params, path.truth[0]) == Status::OutOfRange());
        bad_params = params;
        bad_params.resample_threshold = 0.0f;
        CHECK(slam.Init(bad_params, path.truth[0]) == Status::InvalidArgument());
        for (const float w : {0.0f, -0.1f, 1.5f, nan}) {
          bad_params = params;
          bad_params.weight_scale = w;
          CHECK(slam.Init(bad_params, path.truth[0]) == Status::InvalidArgument());
          bad_params = params;
          bad_params.smp_start_scale = w == 1.5f ? 101.0f : w;
          CHECK(slam.Init(bad_params, path.truth[0]) == Status::InvalidArgument());
        }
        bad_params = params;
        bad_params.smp_start = static_cast<SmpStart>(4);
        CHECK(slam.Init(bad_params, path.truth[0]) == Status::InvalidArgument());
        CHECK(before.Equals(slam));
      }
      REQUIRE(slam.Update(path.odometry[t], scan.view()).ok());
    }
    if (pass == 0) reference.Take(slam);
  }
  // The rejected calls changed nothing: the run continued exactly like the reference.
  CHECK(reference.Equals(slam));
}

/// Every patch's refcount equals the number of particle tables pointing at it, and the pool's
/// use equals the number of distinct patches referenced.
template <class Filter>
bool RefcountsConsistent(const Filter& f) {
  static int refs[SmallConfig::kPoolPatches];
  const PatchPoolBase& pool = f.patch_pool();
  if (pool.capacity() > SmallConfig::kPoolPatches) return false;
  for (int id = 0; id < pool.capacity(); ++id) refs[id] = 0;
  for (int i = 0; i < f.particle_count(); ++i) {
    const OccupancyGrid& m = f.map(i);
    int listed = 0;
    for (int slot = 0; slot < m.directory_slots(); ++slot) {
      int px = -1;
      int py = -1;
      const std::uint16_t id = m.SlotPatch(slot, &px, &py);
      if (id == kNoPatch) continue;
      ++refs[id];
      ++listed;
      if (m.PatchId(px, py) != id) return false;  // found again by its coordinates
    }
    if (listed != m.AllocatedPatches()) return false;
  }
  int distinct = 0;
  for (int id = 0; id < pool.capacity(); ++id) {
    const auto uid = static_cast<std::uint16_t>(id);
    if (pool.refcount(uid) != refs[id]) return false;
    if (refs[id] > 0) ++distinct;
  }
  return distinct == pool.in_use();
}

TEST_CASE("Pool exhaustion: scans are not integrated for some particles, the filter survives") {
  static const Path path = MakeLoop(kMaxPath);
  GridSlamParams params = RoomParams(Proposal::kOdometry);
  params.look_ahead.localisation_particles = 10;
  params.look_ahead.steps = 2;
  params.resample_threshold = 0.05f;  // hardly ever resample: maps diverge, sharing ends
  const RunStats s = Run(tiny_pool_slam, params, path, 20);
  const StepTelemetry& tm = tiny_pool_slam.telemetry();
  CHECK(tm.total_not_integrated > 0);
  CHECK(tm.patches_in_use <= 24);
  CHECK(tm.patch_capacity == 24);
  CHECK(tm.patches_peak == 24);
  CHECK(s.trajectory == 20);
  CHECK(RefcountsConsistent(tiny_pool_slam));
}

TEST_CASE("Resampling: schemes, Neff, weights reset, copy-on-write sharing after resampling") {
  static const Path path = MakeLoop(kMaxPath);
  const ResamplingScheme schemes[] = {ResamplingScheme::kSystematic, ResamplingScheme::kStratified,
                                      ResamplingScheme::kResidual};
  for (ResamplingScheme scheme : schemes) {
    GridSlamParams params = RoomParams(Proposal::kOdometry);
    params.resampling = scheme;
    params.resample_threshold = 1.0f;  // resample whenever the weights are not all equal
    Run(slam, params, path, 12);
    const StepTelemetry& tm = slam.telemetry();
    CHECK(tm.total_resamplings >= 10);
    CHECK(tm.resampled);
    for (int i = 0; i < slam.particle_count(); ++i) CHECK(slam.weight(i) == doctest::Approx(0.125f));
    // The 8 maps share most patches: far fewer pool patches than 8 private maps.
    const int per_map = slam.best_map().AllocatedPatches();
    CHECK(per_map > 4);
    CHECK(tm.patches_in_use < 8 * per_map);
    CHECK(RefcountsConsistent(slam));
  }
}

TEST_CASE("Weight tempering: weight_scale s gives the weights at 1 raised to s, same proposals") {
  // No resampling, same seed: the proposals do not depend on the weights, so after two steps the
  // normalised weights at s = 0.25 are those at s = 1 raised to 0.25 (renormalised), and the
  // particles sit at the same poses.
  static const Path path = MakeLoop(kMaxPath);
  for (const Proposal proposal : {Proposal::kOdometry, Proposal::kScanMatching}) {
    CAPTURE(static_cast<int>(proposal));
    GridSlamParams params = RoomParams(proposal);
    params.resample_threshold = 1e-6f;  // never
    params.weight_scale = 1.0f;
    Run(slam, params, path, 3);
    float log_w1[SmallConfig::kParticles];
    Se2f pose1[SmallConfig::kParticles];
    const int n = slam.particle_count();
    const float neff1 = slam.telemetry().neff;
    for (int i = 0; i < n; ++i) {
      log_w1[i] = std::log(slam.weight(i));
      pose1[i] = slam.pose(i);
    }
    const int best1 = slam.best_particle();
    params.weight_scale = 0.25f;
    Run(slam, params, path, 3);
    CHECK(slam.best_particle() == best1);  // a monotone transform keeps the order
    CHECK(slam.telemetry().neff > neff1);  // flatter weights
    CHECK(neff1 < 0.9f * static_cast<float>(n));  // the weights at s = 1 were not flat already
    const float log_best = std::log(slam.weight(best1));
    int compared = 0;
    for (int i = 0; i < n; ++i) {
      CHECK(slam.pose(i).x() == pose1[i].x());
      CHECK(slam.pose(i).theta() == pose1[i].theta());
      if (log_w1[i] - log_w1[best1] < -60.0f) continue;  // near the -80 clamp of the log-weights
      CHECK(std::log(slam.weight(i)) - log_best ==
            doctest::Approx(0.25f * (log_w1[i] - log_w1[best1])).epsilon(1e-3).scale(1.0));
      ++compared;
    }
    CHECK(compared >= 2);
  }
}

TEST_CASE("Motion gating processes a scan only after min_translation / min_rotation") {
  static const Path path = MakeLoop(kMaxPath);
  GridSlamParams params = RoomParams(Proposal::kOdometry);
  params.min_translation = 0.25f;
  params.min_rotation = 0.5f;
  const RunStats s = Run(slam, params, path, 24);  // straight leg: 0.106 m per measured step
  CHECK(slam.telemetry().total_steps == static_cast<std::uint32_t>(s.trajectory));
  CHECK(s.trajectory >= 8);
  CHECK(s.trajectory <= 9);
}

TEST_CASE("Sizes of the filter configurations") {
  // Documented in grid_slam.h; printed for the report.
  MESSAGE("sizeof(GridSlam<8 x 91 beams, 128 x 128 cells, 512 patches>) = ", sizeof(Small));
  CHECK(sizeof(Small) > 512u * 1024u);  // dominated by the 512 KB pool
#if !RBSLAM_BARE_METAL
  MESSAGE("sizeof(GridSlam<Intel: 30 x 361 beams, 1024 x 1024 cells, 6000 patches>) = ",
          sizeof(GridSlam<IntelConfig>), " (30 private full maps: ", 30u * 1024u * 1024u, ")");
#endif
  CHECK(sizeof(GridSlamCore) <= 1024u);
}

}  // namespace
}  // namespace rbslam
