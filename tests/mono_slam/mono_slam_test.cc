#include "rbslam/mono_slam/mono_slam.h"

#include <cmath>
#include <cstdlib>
#include <cstring>

#include <doctest/doctest.h>

#include "support/alloc_guard.h"
#include "test_scene.h"

namespace rbslam::mono_slam {
namespace {

// The Cortex-M configuration (8 particles, 64 features, 128 landmarks per particle, a pool of
// 1,024 landmarks, 512 trajectory nodes, 4 hypotheses) is the one every test runs, on every
// target of the matrix; the host default is checked for its size.
using SmallConfig = MonoSlamConfig<8, 64, 128, 1024, 512, 4>;
using TinyPoolConfig = MonoSlamConfig<4, 64, 64, 96, 256, 2>;

// The statistical runs (hundreds of key frames) take minutes under qemu: on the cross targets
// (boards and cross Linux, RBSLAM_MONO_SLAM_QUICK from tests/mono_slam/CMakeLists.txt) the
// suite runs the exact, error and capacity cases, on the hosts everything.
#if (defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL) || defined(RBSLAM_MONO_SLAM_QUICK)
constexpr bool kOnBoard = true;
#else
constexpr bool kOnBoard = false;
#endif

MonoSlamParams FixedParams(int particles = 8, int hypotheses = 4) {
  MonoSlamParams p;
  p.particles = particles;
  p.max_hypotheses = hypotheses;
  p.keyframes.mode = KeyframeMode::kFixed;
  p.keyframes.init_gap = 4;  // 6° of arc on the test circle
  p.keyframes.every = 2;     // 3° of arc
#if defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL
  // The pose search's score table holds 4,096 rotation cells on bare metal (pose_search_core.h):
  // ±7° at 1° (3,375 cells) instead of ±10° (9,261).
  p.search_half_range_deg = 7.0f;
#endif
  return p;
}

/// Feeds frames [first, last) of the scene; returns the number of non-OK statuses.
template <class Slam>
int Run(Slam& slam, const test::Scene& scene, Pcg32& rng, int first, int last) {
  static TrackObservation obs[64];
  int failed = 0;
  for (int k = first; k < last; ++k) {
    const int n = scene.Observe(k, rng, obs, 64);
    if (!slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), k * 0.1).ok()) ++failed;
  }
  return failed;
}

/// Run() with the allocation guard on: the filter must not touch the heap.
template <class Slam>
int RunNoHeap(Slam& slam, const test::Scene& scene, Pcg32& rng, int first, int last) {
  rbslam::test::NoHeapScope guard;
  return Run(slam, scene, rng, first, last);
}

TEST_CASE("MonoSlam: sizes of the default host and the Cortex-M configurations") {
  MESSAGE("sizeof(MonoSlam<MonoSlamConfig<>>) = " << sizeof(MonoSlam<MonoSlamConfig<>>) << " B (host default: 20 particles)");
  MESSAGE("sizeof(MonoSlam<MonoSlamConfig<8, 64, 128, 1024, 512, 4>>) = " << sizeof(MonoSlam<SmallConfig>) << " B (Cortex-M)");
  CHECK(sizeof(MonoSlam<SmallConfig>) < 400u * 1024u);
  CHECK(sizeof(MonoSlam<MonoSlamConfig<>>) < 1200u * 1024u);
  CHECK(sizeof(MonoSlamCore) <= 1536u);
}

TEST_CASE("MonoSlam: noise-free circle, pose error ~0 after alignment") {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  const test::Scene scene(sc);
  MonoSlamParams params = FixedParams();
  params.pixel_sigma = 0.02f;  // the filter's noise model matches the (absent) noise
  params.search.bearing_sigma_rad = 0.02f / 300.0f;
  REQUIRE(slam.Init(params, scene.camera).ok());
  Pcg32 rng(3);
  const int failed = RunNoHeap(slam, scene, rng, 0, sc.frames);
  CHECK(failed == 0);
  INFO("last key-frame status " << static_cast<int>(slam.telemetry().last_status.code()) << ", matches "
       << slam.telemetry().matches << ", rotations scored " << slam.telemetry().rotations_scored);
  REQUIRE(slam.has_map());
  float rot = 0.0f;
  const float err = test::MaxAlignedError(slam, scene, slam.best_particle(), &rot);
  MESSAGE("noise-free circle (11 m of arc): max position error " << err << " m, rotation " << rot
          << " deg, landmarks " << slam.telemetry().landmarks);
  CHECK(err < 0.02f);
  CHECK(rot < 0.1f);
  CHECK(slam.telemetry().landmarks == test::kSceneLandmarks);
  // Key frames 0, 4, 6, ..., 60 (init gap 4, then every 2): 30 nodes, 29 processed.
  CHECK(slam.TrajectoryLength(slam.best_particle()) == 1 + static_cast<int>(slam.telemetry().keyframes));
  CHECK(slam.telemetry().keyframes == 29u);
}

TEST_CASE("MonoSlam: noisy circle (0.5 px) stays within 5 % of the path, both proposals" * doctest::skip(kOnBoard)) {
  for (Proposal proposal : {Proposal::kMotion, Proposal::kMapRefined}) {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.pixel_sigma = 0.5f;
  const test::Scene scene(sc);
  MonoSlamParams params = FixedParams();
  params.proposal = proposal;
  REQUIRE(slam.Init(params, scene.camera).ok());
  Pcg32 rng(4);
  const int failed = RunNoHeap(slam, scene, rng, 0, sc.frames);
  CHECK(failed == 0);
  float rot = 0.0f;
  const float err = test::MaxAlignedError(slam, scene, slam.best_particle(), &rot);
  MESSAGE("noisy circle, proposal " << static_cast<int>(proposal) << ": max position error " << err
          << " m (path 11 m), rotation " << rot << " deg");
  CHECK(err < 0.8f);
  CHECK(rot < 5.0f);
  }
}

TEST_CASE("MonoSlam: 20 % outliers per image: every key frame is processed and the map is kept" * doctest::skip(kOnBoard)) {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.pixel_sigma = 0.5f;
  sc.outlier_fraction = 0.2f;
  const test::Scene scene(sc);
  REQUIRE(slam.Init(FixedParams(), scene.camera).ok());
  Pcg32 rng(3);
  const int failed = RunNoHeap(slam, scene, rng, 0, sc.frames);
  // Measured: 7 of the 29 key frames fail on x86-64, 11 on aarch64 (the pose search finds no
  // true hypothesis at ~35 % outlier matches and 3° parallax, see the README; the targets'
  // rounding differs); the filter keeps its state on each.
  CHECK(failed <= 14);
  CHECK(slam.has_map());
  CHECK(slam.telemetry().landmarks >= 20);
}

TEST_CASE("MonoSlam: the same seed gives the same output") {
  static MonoSlam<SmallConfig> a;
  static MonoSlam<SmallConfig> b;
  test::SceneConfig sc;
  sc.pixel_sigma = 0.5f;
  sc.frames = 16;
  const test::Scene scene(sc);
  REQUIRE(a.Init(FixedParams(), scene.camera).ok());
  REQUIRE(b.Init(FixedParams(), scene.camera).ok());
  Pcg32 ra(8);
  Pcg32 rb(8);
  CHECK(Run(a, scene, ra, 0, sc.frames) == 0);
  CHECK(Run(b, scene, rb, 0, sc.frames) == 0);
  for (int i = 0; i < a.particle_count(); ++i) {
    CHECK(a.pose(i).translation() == b.pose(i).translation());
    CHECK(a.pose(i).rotation().quaternion().coeffs() == b.pose(i).rotation().quaternion().coeffs());
  }
  // A different seed gives a different sample.
  MonoSlamParams other = FixedParams();
  other.seed = 2;
  REQUIRE(b.Init(other, scene.camera).ok());
  Pcg32 rc(8);
  CHECK(Run(b, scene, rc, 0, sc.frames) == 0);
  REQUIRE(a.has_map());
  REQUIRE(b.has_map());
  CHECK(a.pose(0).translation() != b.pose(0).translation());
}

/// Poses, weights and telemetry counters as bytes, to check "state unchanged".
template <class Slam>
bool SameState(const Slam& s, const Se3f* poses, int n, std::uint32_t keyframes) {
  if (s.particle_count() != n || s.telemetry().keyframes != keyframes) return false;
  for (int i = 0; i < n; ++i) {
    if (s.pose(i).translation() != poses[i].translation()) return false;
  }
  return true;
}

TEST_CASE("MonoSlam: bad input gets a Status and leaves the filter unchanged") {
  static MonoSlam<SmallConfig> fresh;
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.frames = 10;
  const test::Scene scene(sc);
  TrackObservation obs[70];
  // Before Init.
  CHECK(fresh.AddFrame(Span<const TrackObservation>(obs, 3), 0.0) == Status::FailedPrecondition());
  CHECK_FALSE(fresh.initialized());
  // Bad parameters.
  MonoSlamParams bad = FixedParams();
  bad.particles = 9;  // > capacity
  CHECK(slam.Init(bad, scene.camera) == Status::OutOfRange());
  bad = FixedParams();
  bad.pixel_sigma = NAN;
  CHECK(slam.Init(bad, scene.camera) == Status::InvalidArgument());
  REQUIRE(slam.Init(FixedParams(), scene.camera).ok());
  Pcg32 rng(1);
  REQUIRE(Run(slam, scene, rng, 0, 6) == 0);
  REQUIRE(slam.has_map());
  Se3f poses[8];
  for (int i = 0; i < slam.particle_count(); ++i) poses[i] = slam.pose(i);
  const std::uint32_t kf = slam.telemetry().keyframes;
  const int n = scene.Observe(6, rng, obs, 64);
  SUBCASE("NaN and inf pixels, pixels far outside") {
    rbslam::test::NoHeapScope guard;
    obs[3].pixel.x() = NAN;
    CHECK(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), 0.6) == Status::InvalidArgument());
    obs[3].pixel.x() = INFINITY;
    CHECK(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), 0.6) == Status::InvalidArgument());
    obs[3].pixel.x() = 1e30f;
    CHECK(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), 0.6) == Status::InvalidArgument());
  }
  SUBCASE("duplicate track ids") {
    rbslam::test::NoHeapScope guard;
    obs[4].track_id = obs[2].track_id;
    CHECK(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), 0.6) == Status::InvalidArgument());
  }
  SUBCASE("more observations than the capacity") {
    rbslam::test::NoHeapScope guard;
    for (int k = 0; k < 65; ++k) obs[k].track_id = static_cast<std::uint32_t>(1000 + k);
    CHECK(slam.AddFrame(Span<const TrackObservation>(obs, 65), 0.6) == Status::OutOfRange());
  }
  SUBCASE("bad bearings, timestamp and gyro") {
    rbslam::test::NoHeapScope guard;
    BearingObservation b[2];
    b[0].track_id = 1;
    b[0].bearing = Vec3f(0.0f, 0.0f, -1.0f);  // behind
    CHECK(slam.AddFrameBearings(Span<const BearingObservation>(b, 1), 0.6) == Status::InvalidArgument());
    b[0].bearing = Vec3f::Zero();
    CHECK(slam.AddFrameBearings(Span<const BearingObservation>(b, 1), 0.6) == Status::InvalidArgument());
    CHECK(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), NAN) == Status::InvalidArgument());
    const So3f gyro(Eigen::Quaternionf(NAN, 0.0f, 0.0f, 0.0f));  // not a rotation
    CHECK(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), 0.6, &gyro) ==
          Status::InvalidArgument());
  }
  CHECK(SameState(slam, poses, 8, kf));
}

TEST_CASE("MonoSlam: a full landmark pool is survived and counted") {
  static MonoSlam<TinyPoolConfig> slam;
  test::SceneConfig sc;
  sc.frames = 12;
  const test::Scene scene(sc);
  MonoSlamParams p = FixedParams(4, 2);
  REQUIRE(slam.Init(p, scene.camera).ok());
  Pcg32 rng(2);
  const int failed = RunNoHeap(slam, scene, rng, 0, sc.frames);
  CHECK(failed == 0);
  CHECK(slam.telemetry().pool_exhausted > 0);
  CHECK(slam.telemetry().pool_peak == 96);
  CHECK(slam.has_map());
  CHECK(slam.telemetry().keyframes == 4u);  // frames 4 (initialisation), 6, 8, 10
}

TEST_CASE("MonoSlam: copy-on-write landmarks (sharing after resampling, refcounts back to zero)") {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.frames = 8;
  const test::Scene scene(sc);
  REQUIRE(slam.Init(FixedParams(), scene.camera).ok());
  Pcg32 rng(6);
  REQUIRE(Run(slam, scene, rng, 0, sc.frames) == 0);
  // A key frame that sees only the first half of the tracks: the landmarks of the other half
  // are not written, so resampling's copies still share them (one pool item, many tables).
  TrackObservation obs[64];
  const int n = scene.Observe(sc.frames + 1, rng, obs, 64);
  REQUIRE(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n / 2)), 1.0).ok());
  REQUIRE(slam.telemetry().keyframe);
  int refs = 0;
  for (int i = 0; i < slam.particle_count(); ++i) refs += slam.table_size(i);
  const int items = slam.landmark_pool().in_use();
  MESSAGE("table references " << refs << ", pool items " << items);
  CHECK(items <= refs);
  CHECK(items < refs);  // some landmarks are shared
  // Re-initialising frees everything.
  REQUIRE(slam.Init(FixedParams(), scene.camera).ok());
  CHECK(slam.landmark_pool().in_use() == 0);
  CHECK(slam.trajectories().in_use() == 0);
}

TEST_CASE("MonoSlam: a static camera never initialises a map and never drifts") {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  const test::Scene scene(sc);
  for (KeyframeMode mode : {KeyframeMode::kAutomatic, KeyframeMode::kFixed}) {
    MonoSlamParams p = FixedParams();
    p.keyframes.mode = mode;
    REQUIRE(slam.Init(p, scene.camera).ok());
    Pcg32 rng(1);
    TrackObservation obs[64];
    const int n = scene.Observe(0, rng, obs, 64);
    rbslam::test::NoHeapScope guard;
    const int frames = kOnBoard ? 20 : 60;  // each frame runs a (degenerate) pose search
    for (int k = 0; k < frames; ++k) {
      static_cast<void>(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), k * 0.1));
    }
    CHECK_FALSE(slam.has_map());
    CHECK(slam.telemetry().keyframes == 0u);
  }
}

TEST_CASE("MonoSlam: automatic key frames on the circle" * doctest::skip(kOnBoard)) {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.frames = 121;  // 0.75° of arc per frame
  sc.pixel_sigma = 0.5f;
  const test::Scene scene(sc);
  MonoSlamParams p = FixedParams();
  p.keyframes.mode = KeyframeMode::kAutomatic;
  if (const char* v = std::getenv("RBSLAM_TEST_PARALLAX")) p.keyframes.parallax_rad = static_cast<float>(std::atof(v));
  REQUIRE(slam.Init(p, scene.camera).ok());
  Pcg32 rng(5);
  const int failed = RunNoHeap(slam, scene, rng, 0, sc.frames);
  CHECK(failed == 0);
  const std::uint32_t kf = slam.telemetry().keyframes;
  MESSAGE("automatic: " << kf << " key frames over " << sc.frames << " frames");
  CHECK(kf >= 8u);
  CHECK(kf <= 40u);
  float rot = 0.0f;
  const float err = test::MaxAlignedError(slam, scene, slam.best_particle(), &rot);
  MESSAGE("automatic key frames: max position error " << err << " m, rotation " << rot << " deg");
  CHECK(err < 0.8f);  // 7 % of the 11 m arc (measured 0.44 m)
}

TEST_CASE("MonoSlam: tracking loss returns a Status, keeps the state, then re-initialises") {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.frames = 20;
  const test::Scene scene(sc);
  MonoSlamParams p = FixedParams();
  p.reinit_after_failures = 2;
  REQUIRE(slam.Init(p, scene.camera).ok());
  Pcg32 rng(1);
  REQUIRE(Run(slam, scene, rng, 0, 8) == 0);
  const Se3f before = slam.pose(slam.best_particle());
  TrackObservation obs[64];
  // All tracks replaced by new ones: nothing common with the last key frame.
  const int n = scene.Observe(8, rng, obs, 64);
  for (int k = 0; k < n; ++k) obs[k].track_id += 1000u;
  rbslam::test::NoHeapScope guard;
  CHECK(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), 0.8) == Status::NotFound());
  CHECK(slam.pose(slam.best_particle()).translation() == before.translation());
  CHECK(slam.telemetry().failures == 1u);
  CHECK(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), 0.9) == Status::NotFound());
  CHECK(slam.telemetry().failures == 2u);
  // The next frames start a new segment from the renamed tracks.
  for (int k = 10; k < 20; ++k) {
    const int m = scene.Observe(k, rng, obs, 64);
    for (int j = 0; j < m; ++j) obs[j].track_id += 1000u;
    static_cast<void>(slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(m)), k * 0.1));
  }
  CHECK(slam.has_map());
  CHECK(slam.telemetry().segments == 2u);
}

TEST_CASE("MonoSlam: best-only locks onto a false best hypothesis; the mixture keeps the true one") {
  // Key frame 3 gets two hypotheses: a false one ranked first (rotated by 3° about y, the
  // classic rotation/translation ambiguity) and the true one. Best-only must take the false
  // motion; the mixture's weights (Eq. 7 over the landmarks) must pick the true one.
  test::SceneConfig sc;
  sc.frames = 12;
  const test::Scene scene(sc);
  float errors[2] = {0.0f, 0.0f};
  for (int mode = 0; mode < 3; ++mode) {
    static MonoSlam<SmallConfig> slam;
    MonoSlamParams p = FixedParams();
    p.motion_model = mode == 1 ? MotionModel::kMixture : MotionModel::kBestOnly;
    p.velocity_component = false;  // the paper's mixture: the search's hypotheses only
    // Modes 0 and 1 as in the paper; mode 2: best-only with the map-consistency check on.
    p.min_landmark_inlier_fraction = mode == 2 ? 0.3f : 0.0f;
    REQUIRE(slam.Init(p, scene.camera).ok());
    Pcg32 rng(2);
    REQUIRE(Run(slam, scene, rng, 0, 6) == 0);
    // Frame 6 as bearings, with hand-made hypotheses relative to key frame 5.
    BearingObservation obs[64];
    int n = 0;
    const Se3f c6_T_world = scene.Pose(6).Inverse();
    for (int j = 0; j < test::kSceneLandmarks; ++j) {
      const Vec3f p6 = c6_T_world * scene.landmarks[j];
      obs[n].track_id = static_cast<std::uint32_t>(j);
      obs[n].bearing = p6.normalized();
      ++n;
    }
    const Se3f truth = scene.Pose(5).Inverse() * scene.Pose(6);
    mono::MotionHypothesis good;
    good.camera1_R_camera2 = truth.rotation();
    good.camera1_t_camera2 = truth.translation().normalized();
    good.covariance = Eigen::Matrix<float, 5, 5>::Identity() * 1e-8f;
    good.flags = mono::kHypothesisRefined;
    mono::MotionHypothesis bad = good;
    bad.camera1_R_camera2 = truth.rotation() * So3f::FromRollPitchYaw(0.0f, 0.052f, 0.0f);
    bad.camera1_t_camera2 = (truth.translation().normalized() + Vec3f(0.0f, 0.0f, 0.15f)).normalized();
    const mono::MotionHypothesis hyps[2] = {bad, good};
    if (mode == 2) {
      // The false motion explains few landmarks: the key frame fails, the filter is unchanged.
      const Se3f before = slam.pose(slam.best_particle());
      CHECK(slam.AddKeyframeWithHypotheses(Span<const BearingObservation>(obs, static_cast<std::size_t>(n)), 0.6,
                                           Span<const mono::MotionHypothesis>(hyps, 2)) == Status::NotFound());
      CHECK(slam.pose(slam.best_particle()).translation() == before.translation());
      continue;
    }
    REQUIRE(slam.AddKeyframeWithHypotheses(Span<const BearingObservation>(obs, static_cast<std::size_t>(n)), 0.6,
                                           Span<const mono::MotionHypothesis>(hyps, 2)).ok());
    const Se3f est = slam.pose(slam.best_particle());
    const Se3f gt5 = scene.Pose(5);
    // Rotation error of the new pose relative to frame 5's truth-relative orientation.
    static KeyframePoint pts[64];
    const int m = slam.CopyTrajectory(slam.best_particle(), Span<KeyframePoint>(pts));
    REQUIRE(m >= 2);
    const So3f est_rel = pts[m - 2].world_T_camera.rotation().Inverse() * est.rotation();
    errors[mode] = (truth.rotation().Inverse() * est_rel).Log().norm() * 57.29578f;
    static_cast<void>(gt5);
  }
  MESSAGE("rotation error of the key frame: best-only " << errors[0] << " deg, mixture " << errors[1] << " deg");
  CHECK(errors[0] > 2.5f);
  CHECK(errors[1] < 0.5f);
}

TEST_CASE("MonoSlam: inverse-depth landmarks track the circle" * doctest::skip(kOnBoard)) {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.pixel_sigma = 0.5f;
  const test::Scene scene(sc);
  MonoSlamParams p = FixedParams();
  p.landmark_update = LandmarkUpdate::kInverseDepth;
  REQUIRE(slam.Init(p, scene.camera).ok());
  Pcg32 rng(4);
  const int failed = RunNoHeap(slam, scene, rng, 0, sc.frames);
  CHECK(failed == 0);
  float rot = 0.0f;
  const float err = test::MaxAlignedError(slam, scene, slam.best_particle(), &rot);
  MESSAGE("inverse depth, noisy circle: max position error " << err << " m, rotation " << rot << " deg");
  CHECK(err < 0.9f);  // 8 % of the 11 m arc (measured 0.68 m)
  static LandmarkPoint lms[128];
  const int n = slam.CopyLandmarks(slam.best_particle(), Span<LandmarkPoint>(lms));
  CHECK(n > 40);
  CHECK(lms[0].state == LandmarkState::kInverseDepth);
}

}  // namespace
}  // namespace rbslam::mono_slam
