#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "mono_sim/scene.h"

using namespace rbslam;
using namespace rbslam::mono_sim;

namespace {

constexpr double kPi = 3.14159265358979323846;

Scene Make(const SceneConfig& c) {
  Scene s;
  REQUIRE(MakeScene(c, &s).ok());
  return s;
}

SceneConfig NoiseFree(SceneConfig c) {
  c.pixel_sigma_px = 0.0f;
  c.outlier_fraction = 0.0f;
  return c;
}

}  // namespace

TEST_CASE("Noise-free observations are the projections of their landmarks") {
  // Counted per property and checked once (thousands of observations; keeps Debug/ASan fast).
  for (const SceneConfig& base : {SceneConfig::Circle(), SceneConfig::Line()}) {
    const Scene s = Make(NoiseFree(base));
    std::size_t checked = 0, bad_flags = 0, bad_pixel = 0, bad_bearing = 0, bad_back = 0;
    for (const Frame& f : s.frames) {
      const Se3d camera_T_world = f.world_T_camera.Inverse();
      for (const Observation& o : f.observations) {
        if (o.is_outlier || o.track_id != o.landmark_id) ++bad_flags;
        const Vec3d p_camera = camera_T_world * s.landmarks[o.landmark_id];
        Vec2f uv = Vec2f::Zero();
        REQUIRE(s.camera.Project(p_camera.cast<float>(), &uv));
        // The same arithmetic: bit-identical.
        if (o.pixel.x() != uv.x() || o.pixel.y() != uv.y()) ++bad_pixel;
        // The bearing points at the landmark (angle below 1e-6 rad, float rounding), unit norm.
        const double sin_angle = o.bearing.cast<double>().cross(p_camera.normalized()).norm();
        if (!(sin_angle < 1e-6) || !(std::fabs(o.bearing.norm() - 1.0f) < 1e-6f)) ++bad_bearing;
        // And it reprojects onto the pixel.
        Vec2f back = Vec2f::Zero();
        if (!s.camera.Project(o.bearing, &back) || !((back - o.pixel).norm() < 1e-3f)) ++bad_back;
        ++checked;
      }
    }
    CHECK(checked > 500);
    CHECK(bad_flags == 0);
    CHECK(bad_pixel == 0);
    CHECK(bad_bearing == 0);
    CHECK(bad_back == 0);
  }
}

TEST_CASE("A landmark on the optical axis projects to the principal point") {
  Scene s = Make(NoiseFree(SceneConfig::Circle()));
  const Se3d& pose = s.frames[0].world_T_camera;  // at (7, 0, 0) looking at the origin
  CHECK((pose.translation() - Vec3d(7.0, 0.0, 0.0)).norm() < 1e-12);
  Vec2f uv;
  Vec3d p_camera;
  REQUIRE(ProjectLandmark(s, pose, Vec3d(0.0, 0.0, 0.0), &uv, &p_camera));
  CHECK(uv.x() == doctest::Approx(160.0f).epsilon(1e-6));
  CHECK(uv.y() == doctest::Approx(120.0f).epsilon(1e-6));
  CHECK(p_camera.z() == doctest::Approx(7.0));
  // 1 m above the origin: up in the world is up in the image (smaller v), f / 7 px per metre.
  REQUIRE(ProjectLandmark(s, pose, Vec3d(0.0, 0.0, 1.0), &uv));
  CHECK(uv.y() == doctest::Approx(120.0 - 300.0 / 7.0).epsilon(1e-5));
  CHECK(uv.x() == doctest::Approx(160.0f).epsilon(1e-6));
  // Behind the camera or outside the image: not visible.
  CHECK_FALSE(ProjectLandmark(s, pose, Vec3d(8.0, 0.0, 0.0), &uv));
  CHECK_FALSE(ProjectLandmark(s, pose, Vec3d(0.0, 5.0, 0.0), &uv));  // 35.5 deg off-axis
}

TEST_CASE("Camera paths: circle looks at the centre, line looks sideways; documented steps") {
  const Scene c = Make(SceneConfig::Circle());
  REQUIRE(c.frames.size() == 72);
  for (std::size_t k = 0; k < c.frames.size(); ++k) {
    const Se3d& T = c.frames[k].world_T_camera;
    const Mat3d R = T.rotation().matrix();
    CHECK(T.translation().norm() == doctest::Approx(7.0));
    CHECK(T.translation().z() == doctest::Approx(0.0));
    // Optical axis towards the centre, image y axis = world down, proper rotation.
    CHECK((R.col(2) + T.translation().normalized()).norm() < 1e-9);
    CHECK((R.col(1) - Vec3d(0.0, 0.0, -1.0)).norm() < 1e-9);
    CHECK(R.determinant() == doctest::Approx(1.0));
    CHECK(c.frames[k].timestamp_s == doctest::Approx(0.1 * static_cast<double>(k)));
    const std::size_t next = (k + 1) % c.frames.size();  // the loop closes
    const Se3d rel = T.Inverse() * c.frames[next].world_T_camera;
    CHECK(rel.rotation().Log().norm() == doctest::Approx(5.0 * kPi / 180.0));
    // In the camera's roll-pitch-yaw (what the pose search's grid spans) the turn is 5 deg of
    // pitch (about the camera y axis = world down), inside the +-10 deg region.
    const Vec3d rpy = rel.rotation().ToRollPitchYaw() * (180.0 / kPi);
    CHECK(std::fabs(rpy.x()) < 1e-9);
    CHECK(std::fabs(rpy.y()) == doctest::Approx(5.0));
    CHECK(std::fabs(rpy.z()) < 1e-9);
    CHECK(rel.translation().norm() == doctest::Approx(2.0 * 7.0 * std::sin(2.5 * kPi / 180.0)));
  }
  const Scene l = Make(SceneConfig::Line());
  REQUIRE(l.frames.size() == 33);
  CHECK((l.frames.back().world_T_camera.translation() - Vec3d(16.0, 0.0, 0.0)).norm() < 1e-12);
  for (std::size_t k = 0; k + 1 < l.frames.size(); ++k) {
    const Se3d rel = l.frames[k].world_T_camera.Inverse() * l.frames[k + 1].world_T_camera;
    CHECK(rel.rotation().Log().norm() < 1e-12);
    CHECK(rel.translation().norm() == doctest::Approx(0.5));
    // Motion along +x of the world is along +x of the camera... no: the camera looks at +y, so
    // world +x is camera -x (x = y_cam x z_cam = (0,0,-1) x (0,1,0) = (1,0,0)).
    const Mat3d R = l.frames[k].world_T_camera.rotation().matrix();
    CHECK((R.col(2) - Vec3d(0.0, 1.0, 0.0)).norm() < 1e-12);
    CHECK((R.col(0) - Vec3d(1.0, 0.0, 0.0)).norm() < 1e-12);
  }
}

TEST_CASE("Visibility: circle sees every landmark, line tracks enter and leave") {
  const Scene c = Make(NoiseFree(SceneConfig::Circle()));
  for (const Frame& f : c.frames) CHECK(f.observations.size() == c.landmarks.size());

  const Scene l = Make(NoiseFree(SceneConfig::Line()));
  std::size_t min_seen = 1000, max_seen = 0, bad_visible = 0, missed = 0;
  std::vector<int> first(l.landmarks.size(), -1), last(l.landmarks.size(), -1),
      count(l.landmarks.size(), 0);
  for (const Frame& f : l.frames) {
    min_seen = std::min(min_seen, f.observations.size());
    max_seen = std::max(max_seen, f.observations.size());
    for (const Observation& o : f.observations) {
      // Every observation is a landmark in front of the camera, inside the image.
      const Vec3d p_camera = f.world_T_camera.Inverse() * l.landmarks[o.landmark_id];
      if (!(p_camera.z() > 0.1) || !l.camera.IsInImage(o.pixel, 2.0f)) ++bad_visible;
      if (first[o.landmark_id] < 0) first[o.landmark_id] = static_cast<int>(f.index);
      last[o.landmark_id] = static_cast<int>(f.index);
      ++count[o.landmark_id];
    }
    // Every landmark not observed is really invisible.
    std::set<std::uint32_t> seen;
    for (const Observation& o : f.observations) seen.insert(o.landmark_id);
    for (std::uint32_t i = 0; i < l.landmarks.size(); ++i) {
      if (seen.count(i) == 0 && ProjectLandmark(l, f.world_T_camera, l.landmarks[i], nullptr)) {
        ++missed;
      }
    }
  }
  CHECK(bad_visible == 0);
  CHECK(missed == 0);
  std::printf("line scene: %zu..%zu landmarks in view per frame\n", min_seen, max_seen);
  CHECK(min_seen >= 15);
  CHECK(max_seen < l.landmarks.size());  // never the whole wall at once
  // Tracks are contiguous runs (a landmark leaves the view once and for all).
  int entering_late = 0;
  for (std::size_t i = 0; i < l.landmarks.size(); ++i) {
    if (first[i] < 0) continue;
    CHECK(count[i] == last[i] - first[i] + 1);
    entering_late += first[i] > 0 ? 1 : 0;
  }
  CHECK(entering_late > 50);
}

TEST_CASE("Consecutive frames have the parallax the README promises") {
  const Scene c = Make(SceneConfig::Circle());
  std::uint32_t common = 0;
  const double circle = MedianParallaxDeg(c, 0, 1, &common);
  CHECK(common == 50);
  CHECK(circle > 4.0);
  CHECK(circle < 6.0);
  const Scene l = Make(SceneConfig::Line());
  double lo = 1e9, hi = 0.0;
  std::uint32_t min_common = 1000;
  for (std::uint32_t k = 0; k + 1 < l.frames.size(); ++k) {
    const double p = MedianParallaxDeg(l, k, k + 1, &common);
    lo = std::min(lo, p);
    hi = std::max(hi, p);
    min_common = std::min(min_common, common);
  }
  std::printf("parallax between consecutive frames: circle %.2f deg, line %.2f..%.2f deg "
              "(>= %u landmarks in common)\n", circle, lo, hi, min_common);
  CHECK(lo > 3.0);
  CHECK(hi < 6.0);
  CHECK(min_common >= 20);
  CHECK(MedianParallaxDeg(l, 0, 99, &common) == 0.0);
}

TEST_CASE("Deterministic by seed") {
  const Scene a = Make(SceneConfig::Circle());
  const Scene b = Make(SceneConfig::Circle());
  SceneConfig other = SceneConfig::Circle();
  other.seed = 99;
  const Scene d = Make(other);
  REQUIRE(a.landmarks.size() == b.landmarks.size());
  bool landmarks_equal = true, landmarks_differ = false;
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    landmarks_equal = landmarks_equal && a.landmarks[i] == b.landmarks[i];
    landmarks_differ = landmarks_differ || a.landmarks[i] != d.landmarks[i];
    for (int axis = 0; axis < 3; ++axis) {
      CHECK(a.landmarks[i][axis] >= a.config.landmark_box.min[axis]);
      CHECK(a.landmarks[i][axis] < a.config.landmark_box.max[axis]);
    }
  }
  CHECK(landmarks_equal);
  CHECK(landmarks_differ);
  bool pixels_equal = true;
  for (std::size_t k = 0; k < a.frames.size(); ++k) {
    REQUIRE(a.frames[k].observations.size() == b.frames[k].observations.size());
    for (std::size_t j = 0; j < a.frames[k].observations.size(); ++j) {
      const Observation& x = a.frames[k].observations[j];
      const Observation& y = b.frames[k].observations[j];
      pixels_equal = pixels_equal && x.pixel == y.pixel && x.track_id == y.track_id &&
                     x.is_outlier == y.is_outlier;
    }
  }
  CHECK(pixels_equal);
}

TEST_CASE("Outlier fraction honoured; mistracked outliers keep their ids; noise level") {
  SceneConfig config = SceneConfig::Circle();
  const Scene s = Make(config);
  config.outlier_fraction = 0.0f;
  const Scene clean = Make(config);
  std::size_t total = 0, outliers = 0;
  double sum2 = 0.0;
  std::size_t inliers = 0, bad = 0;
  for (std::size_t k = 0; k < s.frames.size(); ++k) {
    const Frame& f = s.frames[k];
    std::size_t frame_outliers = 0;
    REQUIRE(f.observations.size() == clean.frames[k].observations.size());
    for (std::size_t j = 0; j < f.observations.size(); ++j) {
      const Observation& o = f.observations[j];
      if (o.track_id != o.landmark_id || !s.camera.IsInImage(o.pixel)) ++bad;
      Vec2f truth;
      if (!ProjectLandmark(s, f.world_T_camera, s.landmarks[o.landmark_id], &truth)) {
        ++bad;
        continue;
      }
      if (o.is_outlier) {
        ++frame_outliers;
      } else {
        // The inliers' noise does not depend on the outlier settings (separate streams).
        if (o.pixel != clean.frames[k].observations[j].pixel) ++bad;
        sum2 += static_cast<double>((o.pixel - truth).squaredNorm());
        ++inliers;
      }
    }
    // round(0.2 * 50) = 10 per image.
    CHECK(frame_outliers == 10);
    total += f.observations.size();
    outliers += frame_outliers;
  }
  CHECK(bad == 0);
  CHECK(static_cast<double>(outliers) / static_cast<double>(total) == doctest::Approx(0.2));
  const double sigma = std::sqrt(sum2 / (2.0 * static_cast<double>(inliers)));
  CHECK(sigma == doctest::Approx(0.5).epsilon(0.05));
  // Outliers are far from their landmark's projection on average (uniform in the image).
  double outlier_dist = 0.0;
  for (const Frame& f : s.frames) {
    for (const Observation& o : f.observations) {
      if (!o.is_outlier) continue;
      Vec2f truth;
      if (!ProjectLandmark(s, f.world_T_camera, s.landmarks[o.landmark_id], &truth)) {
        ++bad;
        continue;
      }
      outlier_dist += static_cast<double>((o.pixel - truth).norm());
    }
  }
  CHECK(bad == 0);
  CHECK(outlier_dist / static_cast<double>(outliers) > 50.0);
}

TEST_CASE("Spurious-track outliers get fresh track ids and no landmark") {
  SceneConfig config = SceneConfig::Line();
  config.outlier_mode = OutlierMode::kSpuriousTrack;
  config.outlier_fraction = 0.3f;
  const Scene s = Make(config);
  std::set<std::uint32_t> spurious;
  std::size_t outliers = 0, bad = 0;
  for (const Frame& f : s.frames) {
    const auto n = f.observations.size();
    std::size_t frame_outliers = 0;
    for (std::size_t j = 0; j < n; ++j) {
      const Observation& o = f.observations[j];
      if (j > 0 && !(f.observations[j - 1].track_id < o.track_id)) ++bad;  // sorted by track
      if (o.is_outlier) {
        ++frame_outliers;
        if (o.landmark_id != kNoLandmark || o.track_id < config.num_landmarks) ++bad;
        if (!spurious.insert(o.track_id).second) ++bad;  // never reused
      } else if (o.track_id != o.landmark_id) {
        ++bad;
      }
    }
    CHECK(frame_outliers ==
          static_cast<std::size_t>(std::floor(0.3 * static_cast<double>(n) + 0.5)));
    outliers += frame_outliers;
  }
  CHECK(bad == 0);
  CHECK(spurious.size() == outliers);
  CHECK(outliers > 100);
}

TEST_CASE("Bad configurations are rejected and leave the scene untouched") {
  Scene s = Make(SceneConfig::Circle());
  const std::size_t frames = s.frames.size();
  auto expect_bad = [&](SceneConfig c) {
    CHECK(MakeScene(c, &s) == Status::InvalidArgument());
    CHECK(s.frames.size() == frames);
  };
  SceneConfig c = SceneConfig::Circle();
  c.num_landmarks = 0;
  expect_bad(c);
  c = SceneConfig::Circle();
  c.num_frames = 1;
  expect_bad(c);
  c = SceneConfig::Circle();
  c.circle_radius_m = std::nan("");
  expect_bad(c);
  c = SceneConfig::Circle();
  c.outlier_fraction = 1.5f;
  expect_bad(c);
  c = SceneConfig::Circle();
  c.pixel_sigma_px = -1.0f;
  expect_bad(c);
  c = SceneConfig::Circle();
  c.fx_px = 0.0f;
  expect_bad(c);
  c = SceneConfig::Circle();
  c.landmark_box.max.x() = c.landmark_box.min.x();
  expect_bad(c);
  c = SceneConfig::Circle();
  c.border_px = 200.0f;
  expect_bad(c);
}
