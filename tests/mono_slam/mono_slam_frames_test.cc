// MonoSlam: poses of the frames between key frames, the failure stage, the best trajectory
// during re-initialisation, the RANSAC hypothesis source and a full trajectory pool.
#include <cmath>
#include <string>

#include <doctest/doctest.h>

#include "rbslam/mono_slam/mono_slam.h"
#include "rbslam/mono_slam/ransac_hypotheses.h"
#include "support/alloc_guard.h"
#include "test_scene.h"

namespace rbslam::mono_slam {
namespace {

using SmallConfig = MonoSlamConfig<8, 64, 128, 1024, 512, 4>;
using ShortTrajectoryConfig = MonoSlamConfig<4, 64, 128, 1024, 24, 4>;

MonoSlamParams Params(int particles = 8, int hypotheses = 4) {
  MonoSlamParams p;
  p.particles = particles;
  p.max_hypotheses = hypotheses;
  p.keyframes.mode = KeyframeMode::kFixed;
  p.keyframes.init_gap = 4;
  p.keyframes.every = 4;
#if defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL
  p.search_half_range_deg = 7.0f;  // the bare-metal score table (pose_search_core.h)
#endif
  return p;
}

/// Frame k's observations to `slam`.
template <class Slam>
Status Feed(Slam& slam, const test::Scene& scene, Pcg32& rng, int k, std::uint32_t id_offset = 0) {
  static TrackObservation obs[64];
  const int n = scene.Observe(k, rng, obs, 64);
  for (int j = 0; j < n; ++j) obs[j].track_id += id_offset;
  return slam.AddFrame(Span<const TrackObservation>(obs, static_cast<std::size_t>(n)), k * 0.1);
}

TEST_CASE("Frame poses: every frame after the initialisation is localised, on the truth") {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.frames = 41;
  const test::Scene scene(sc);
  MonoSlamParams p = Params();
  p.pixel_sigma = 0.02f;
  p.search.bearing_sigma_rad = 0.02f / 300.0f;
  REQUIRE(slam.Init(p, scene.camera).ok());
  Pcg32 rng(3);
  // The scale: the filter's unit is the initial baseline (frames 0 to 4).
  const Se3f gt0 = scene.Pose(0);
  const float unit = (scene.Pose(4).translation() - gt0.translation()).norm();
  int localised = 0;
  float worst_m = 0.0f;
  float worst_deg = 0.0f;
  for (int k = 0; k < sc.frames; ++k) {
    Status fed;
    {
      rbslam::test::NoHeapScope guard;
      fed = Feed(slam, scene, rng, k);
    }
    REQUIRE(fed.ok());
    const MonoSlamTelemetry& t = slam.telemetry();
    if (k == 0) CHECK(t.frame_localised);  // the reference: the world origin
    if (k > 0 && k < 4) CHECK_FALSE(t.frame_localised);  // no map yet
    if (k < 4) continue;
    REQUIRE(t.frame_localised);
    if (!t.keyframe) CHECK(t.frame_inliers >= 20);
    ++localised;
    const Se3f gt = gt0.Inverse() * scene.Pose(k);
    const Se3f& est = slam.frame_pose();
    worst_m = std::fmax(worst_m, (gt.translation() - unit * est.translation()).norm());
    worst_deg = std::fmax(worst_deg, (gt.rotation().Inverse() * est.rotation()).Log().norm() * 57.29578f);
  }
  MESSAGE("noise-free circle, " << localised << " frames localised: worst position error "
          << worst_m << " m (path 7.3 m), rotation " << worst_deg << " deg");
  CHECK(localised == sc.frames - 4);
  CHECK(worst_m < 0.03f);
  CHECK(worst_deg < 0.1f);
}

TEST_CASE("LocaliseObservations: the frames from before the initialisation, localised in the map afterwards") {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  const test::Scene scene(sc);
  MonoSlamParams p = Params();
  p.pixel_sigma = 0.02f;
  p.search.bearing_sigma_rad = 0.02f / 300.0f;
  static TrackObservation early[4][64];
  int n_early[4] = {};
  Pcg32 rng(3);
  Se3f pose;
  for (int k = 1; k < 4; ++k) n_early[k] = scene.Observe(k, rng, early[k], 64);
  const auto span = [&](int k) {
    return Span<const TrackObservation>(early[k], static_cast<std::size_t>(n_early[k]));
  };
  CHECK(slam.LocaliseObservations(span(3), Se3f(), &pose) == Status::FailedPrecondition());  // before Init
  REQUIRE(slam.Init(p, scene.camera).ok());
  CHECK(slam.LocaliseObservations(span(3), Se3f(), &pose) == Status::FailedPrecondition());  // no map
  for (int k = 0; k <= 4; ++k) {  // frames 1-3 as observed above; the map starts at frame 4
    if (k >= 1 && k <= 3) {
      REQUIRE(slam.AddFrame(span(k), k * 0.1).ok());
    } else {
      REQUIRE(Feed(slam, scene, rng, k).ok());
    }
  }
  REQUIRE(slam.has_map());
  const Se3f best_before = slam.pose(slam.best_particle());
  const std::uint32_t frames_before = slam.telemetry().frames;
  // Backwards from the initialisation's frame, each from the next one's pose.
  const float unit = (scene.Pose(4).translation() - scene.Pose(0).translation()).norm();
  Se3f guess = slam.frame_pose();
  for (int k = 3; k >= 1; --k) {
    std::int32_t inliers = 0;
    Status s;
    {
      rbslam::test::NoHeapScope guard;
      s = slam.LocaliseObservations(span(k), guess, &pose, &inliers);
    }
    REQUIRE(s.ok());
    const Se3f gt = scene.Pose(0).Inverse() * scene.Pose(k);
    INFO("frame " << k);
    CHECK((gt.translation() - unit * pose.translation()).norm() < 0.01f);
    CHECK((gt.rotation().Inverse() * pose.rotation()).Log().norm() < 0.002f);
    CHECK(inliers >= 20);
    guess = pose;
  }
  // Nothing of the filter changed; the next frame is processed as usual.
  CHECK(slam.telemetry().frames == frames_before);
  CHECK(slam.pose(slam.best_particle()).translation() == best_before.translation());
  CHECK(Feed(slam, scene, rng, 5).ok());
  // Bad input.
  TrackObservation bad[2] = {early[3][0], early[3][1]};
  bad[1].pixel.x() = NAN;
  CHECK(slam.LocaliseObservations(Span<const TrackObservation>(bad), guess, &pose) == Status::InvalidArgument());
  CHECK(slam.LocaliseObservations(span(3), guess, nullptr) == Status::InvalidArgument());
  // Tracks the map has no landmarks for.
  for (int j = 0; j < n_early[3]; ++j) early[3][j].track_id += 9000u;
  CHECK(slam.LocaliseObservations(span(3), guess, &pose) == Status::NotFound());
}

TEST_CASE("Frame poses: the localisation changes nothing of the filter") {
  static MonoSlam<SmallConfig> on;
  static MonoSlam<SmallConfig> off;
  test::SceneConfig sc;
  sc.frames = 25;
  sc.pixel_sigma = 0.5f;
  const test::Scene scene(sc);
  MonoSlamParams p = Params();
  REQUIRE(on.Init(p, scene.camera).ok());
  p.localisation.enabled = false;
  REQUIRE(off.Init(p, scene.camera).ok());
  Pcg32 ra(8);
  Pcg32 rb(8);
  int localised_off = 0;
  for (int k = 0; k < sc.frames; ++k) {
    CHECK(Feed(on, scene, ra, k).ok());
    CHECK(Feed(off, scene, rb, k).ok());
    if (off.telemetry().frame_localised && !off.telemetry().keyframe && k > 0) ++localised_off;
  }
  CHECK(localised_off == 0);
  REQUIRE(on.has_map());
  REQUIRE(on.particle_count() == off.particle_count());
  for (int i = 0; i < on.particle_count(); ++i) {
    CHECK(on.pose(i).translation() == off.pose(i).translation());
    CHECK(on.log_weight(i) == off.log_weight(i));
  }
  CHECK(on.telemetry().landmarks == off.telemetry().landmarks);
  CHECK(on.landmark_pool().in_use() == off.landmark_pool().in_use());
}

TEST_CASE("Frame poses: parameters out of range are rejected") {
  static MonoSlam<SmallConfig> slam;
  const test::Scene scene{test::SceneConfig{}};
  MonoSlamParams p = Params();
  p.localisation.iterations = 0;
  CHECK(slam.Init(p, scene.camera) == Status::InvalidArgument());
  p = Params();
  p.localisation.min_landmarks = 2;
  CHECK(slam.Init(p, scene.camera) == Status::InvalidArgument());
  p = Params();
  p.localisation.prior_rotation_rad = NAN;
  CHECK(slam.Init(p, scene.camera) == Status::InvalidArgument());
  p = Params();
  p.localisation.min_inlier_fraction = 1.5f;
  CHECK(slam.Init(p, scene.camera) == Status::InvalidArgument());
}

TEST_CASE("Failure stage: too few matches, then a false motion refused by the map check") {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.frames = 20;
  const test::Scene scene(sc);
  MonoSlamParams p = Params();
  p.velocity_component = false;  // only the given hypothesis
  p.reinit_after_failures = 100;
  REQUIRE(slam.Init(p, scene.camera).ok());
  Pcg32 rng(1);
  for (int k = 0; k < 9; ++k) REQUIRE(Feed(slam, scene, rng, k).ok());
  CHECK(slam.telemetry().failure_stage == FailureStage::kNone);
  CHECK(std::string(FailureStageName(FailureStage::kNone)) == "none");
  // Every track renamed: nothing in common with the last key frame.
  for (int k = 9; k <= 12; ++k) static_cast<void>(Feed(slam, scene, rng, k, 5000u));  // key frame at 12
  CHECK(slam.telemetry().last_status == Status::NotFound());
  CHECK(slam.telemetry().failure_stage == FailureStage::kTooFewMatches);
  CHECK(std::string(FailureStageName(slam.telemetry().failure_stage)) == "too_few_matches");
  // Back to the scene's tracks (frame 13, forced key frame after key frame 8), with a hypothesis
  // rotated by 15°: the landmarks do not fit, the key frame fails at the map check.
  static BearingObservation bearings[64];
  static TrackObservation obs[64];
  const int n = scene.Observe(13, rng, obs, 64);
  for (int j = 0; j < n; ++j) {
    bearings[j].track_id = obs[j].track_id;
    REQUIRE(scene.camera.Unproject(obs[j].pixel, &bearings[j].bearing));
  }
  const Se3f motion = scene.Pose(8).Inverse() * scene.Pose(13);
  mono::MotionHypothesis h;
  h.camera1_R_camera2 = motion.rotation() * So3f::Exp(Vec3f(0.0f, 0.26f, 0.0f));
  h.camera1_t_camera2 = motion.translation().normalized();
  h.covariance = Eigen::Matrix<float, 5, 5>::Identity() * 1e-6f;
  const Se3f before = slam.pose(slam.best_particle());
  CHECK(slam.AddKeyframeWithHypotheses(Span<const BearingObservation>(bearings, static_cast<std::size_t>(n)),
                                       1.3, Span<const mono::MotionHypothesis>(&h, 1)) ==
        Status::NotFound());
  CHECK(slam.telemetry().failure_stage == FailureStage::kMapInconsistent);
  CHECK(slam.pose(slam.best_particle()).translation() == before.translation());
  // The frame is still localised in the unchanged map.
  CHECK(slam.telemetry().frame_localised);
}

TEST_CASE("Best trajectory: kept while the filter re-initialises, continued by the next segment") {
  static MonoSlam<SmallConfig> slam;
  test::SceneConfig sc;
  sc.frames = 30;
  const test::Scene scene(sc);
  MonoSlamParams p = Params();
  p.reinit_after_failures = 2;
  REQUIRE(slam.Init(p, scene.camera).ok());
  CHECK(slam.BestTrajectoryLength() == 0);
  Pcg32 rng(1);
  for (int k = 0; k < 13; ++k) REQUIRE(Feed(slam, scene, rng, k).ok());
  const int before = slam.BestTrajectoryLength();
  CHECK(before == 4);  // key frames 0, 4, 8, 12
  static KeyframePoint a[64];
  static KeyframePoint b[64];
  REQUIRE(slam.CopyBestTrajectory(Span<KeyframePoint>(a)) == before);
  // Renamed tracks: frames 13-15 are not key frames, 16 and 17 fail (nothing in common with
  // key frame 12), 18 drops the map and becomes the new reference.
  {
    rbslam::test::NoHeapScope guard;
    for (int k = 13; k <= 18; ++k) static_cast<void>(Feed(slam, scene, rng, k, 5000u));
  }
  REQUIRE_FALSE(slam.has_map());
  CHECK(slam.BestTrajectoryLength() == before);
  REQUIRE(slam.CopyBestTrajectory(Span<KeyframePoint>(b)) == before);
  for (int k = 0; k < before; ++k) {
    CHECK(b[k].frame == a[k].frame);
    CHECK(b[k].world_T_camera.translation() == a[k].world_T_camera.translation());
  }
  for (int k = 19; k < 30; ++k) static_cast<void>(Feed(slam, scene, rng, k, 5000u));
  REQUIRE(slam.has_map());
  CHECK(slam.telemetry().segments == 2u);
  const int after = slam.CopyBestTrajectory(Span<KeyframePoint>(b));
  CHECK(after >= before + 2);  // the new reference and its initialisation at least
  CHECK(b[before].segment == 1u);
  CHECK(b[0].frame == a[0].frame);
}

TEST_CASE("RansacHypotheses: the 8-point RANSAC as the motion model tracks the noise-free circle") {
  static MonoSlam<SmallConfig> slam;
  static RansacHypotheses ransac;
  test::SceneConfig sc;
  sc.frames = 25;
  const test::Scene scene(sc);
  MonoSlamParams p = Params();
  p.pixel_sigma = 0.1f;
  p.search.bearing_sigma_rad = 0.1f / 300.0f;
  REQUIRE(slam.Init(p, scene.camera).ok());
  slam.SetPoseSearch(&ransac);
  Pcg32 rng(3);
  {
    rbslam::test::NoHeapScope guard;
    for (int k = 0; k < sc.frames; ++k) REQUIRE(Feed(slam, scene, rng, k).ok());
  }
  REQUIRE(slam.has_map());
  CHECK(slam.telemetry().hypotheses == 1);
  CHECK(slam.telemetry().rotations_scored == 1000u);  // RANSAC's samples
  CHECK(slam.last_hypotheses().size() == 1u);
  float rot = 0.0f;
  const float err = test::MaxAlignedError(slam, scene, slam.best_particle(), &rot);
  MESSAGE("RANSAC source, noise-free circle: max position error " << err << " m, rotation " << rot << " deg");
  CHECK(err < 0.1f);
  CHECK(rot < 0.5f);
  // nullptr restores the pose search.
  slam.SetPoseSearch(nullptr);
  REQUIRE(slam.Init(p, scene.camera).ok());
  for (int k = 0; k < 9; ++k) REQUIRE(Feed(slam, scene, rng, k).ok());
  CHECK(slam.telemetry().rotations_scored != 1000u);
  // Fewer than 8 matches: RANSAC cannot run (OutOfRange), the search's Status is returned.
  static RansacHypotheses tiny;
  StaticVector<mono::MotionHypothesis, 4> out;
  std::uint32_t samples = 0;
  Vec3f q[5] = {Vec3f(0, 0, 1), Vec3f(0.1f, 0, 1), Vec3f(0, 0.1f, 1), Vec3f(0.1f, 0.1f, 1), Vec3f(-0.1f, 0, 1)};
  CHECK(tiny.Run(Span<const Vec3f>(q), Span<const Vec3f>(q), mono::RotationSearchRegion::Identity(10.0f, 1.0f),
                 p, &out, &samples) == Status::OutOfRange());
  CHECK(out.empty());
}

TEST_CASE("Trajectory pool: a full pool is survived and counted; the filter keeps tracking") {
  static MonoSlam<ShortTrajectoryConfig> slam;
  test::SceneConfig sc;
  sc.frames = 61;
  const test::Scene scene(sc);
  MonoSlamParams p = Params(4, 4);
  p.keyframes.every = 2;
  p.pixel_sigma = 0.02f;
  p.search.bearing_sigma_rad = 0.02f / 300.0f;
  REQUIRE(slam.Init(p, scene.camera).ok());
  Pcg32 rng(3);
  int failed = 0;
  {
    rbslam::test::NoHeapScope guard;
    for (int k = 0; k < sc.frames; ++k) failed += Feed(slam, scene, rng, k).ok() ? 0 : 1;
  }
  CHECK(failed == 0);
  REQUIRE(slam.has_map());
  // 29 key frames (4 particles' branches share nodes), 24 nodes: some are not recorded.
  CHECK(slam.telemetry().keyframes == 29u);
  CHECK(slam.telemetry().trajectory_gaps > 0u);
  CHECK(slam.trajectories().in_use() <= 24);
  const int n = slam.BestTrajectoryLength();
  CHECK(n >= 1);
  CHECK(n <= 24);
  // The poses keep coming: the last key frame's pose is on the truth.
  const Se3f gt = scene.Pose(0).Inverse() * scene.Pose(60);
  const float unit = (scene.Pose(4).translation() - scene.Pose(0).translation()).norm();
  CHECK((gt.translation() - unit * slam.pose(slam.best_particle()).translation()).norm() < 0.05f);
}

}  // namespace
}  // namespace rbslam::mono_slam
