// A small 3-D scene for the mono_slam suite (no heap; runs on the Cortex-M targets too):
// landmarks in a box, a camera on a circle looking at the box's centre (Fig. 4 (a) in small),
// or on a straight line looking sideways (Fig. 4 (b)); pixels with Gaussian noise and a
// fraction of outliers (random pixels that keep their track id: mistracked features).
#pragma once

#include <cmath>
#include <cstdint>

#include "rbslam/base/random.h"
#include "rbslam/geometry/pinhole_camera.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/mono_slam/mono_slam.h"

namespace rbslam::mono_slam::test {

constexpr int kSceneLandmarks = 50;

struct SceneConfig {
  bool circle = true;          ///< circle (true) or straight line
  float radius = 7.0f;         ///< circle radius [m]
  float arc_per_frame_deg = 1.5f;  ///< arc travelled per frame [deg]
  float line_per_frame = 0.13f;    ///< line travelled per frame [m]
  int frames = 61;             ///< frames (1.5° of arc each on the circle)
  float pixel_sigma = 0.0f;    ///< [px]
  float outlier_fraction = 0.0f;  ///< [-]
  std::uint64_t seed = 7;
};

struct Scene {
  PinholeCamera<float> camera;
  Vec3f landmarks[kSceneLandmarks];
  SceneConfig config;

  explicit Scene(const SceneConfig& c) : config(c) {
    camera = PinholeCamera<float>::Create(300.0f, 300.0f, 160.0f, 120.0f, 320, 240).value();
    Pcg32 rng(c.seed);
    for (Vec3f& p : landmarks) {
      if (c.circle) {
        p = Vec3f(rng.Uniform(-2.5f, 2.5f), rng.Uniform(-1.5f, 1.5f), rng.Uniform(-2.5f, 2.5f));
      } else {  // a slab 5-9 m in front of the line (camera looks along +z, moves along +x)
        p = Vec3f(rng.Uniform(-3.0f, c.line_per_frame * static_cast<float>(c.frames) + 3.0f), rng.Uniform(-1.5f, 1.5f),
                  rng.Uniform(5.0f, 9.0f));
      }
    }
  }

  /// world_T_camera at frame k (camera z towards the centre, y down = world -y... kept simple:
  /// world y is the camera's y axis, the circle lies in the x-z plane).
  [[nodiscard]] Se3f Pose(int k) const {
    const float u = static_cast<float>(k);
    if (config.circle) {
      const float a = u * config.arc_per_frame_deg * 0.017453292f;
      const Vec3f c(config.radius * std::sin(a), 0.0f, -config.radius * std::cos(a));
      // Camera z axis towards the centre (0, 0, 0); y axis = world y.
      const Vec3f z = (-c).normalized();
      const Vec3f y(0.0f, 1.0f, 0.0f);
      const Vec3f x = y.cross(z);
      Mat3f R;
      R.col(0) = x;
      R.col(1) = y;
      R.col(2) = z;
      return Se3f(So3f::FromMatrix(R), c);
    }
    return Se3f(So3f(), Vec3f(u * config.line_per_frame, 0.0f, 0.0f));
  }

  /// Observations of frame k; returns the count.
  int Observe(int k, Pcg32& rng, TrackObservation* out, int capacity) const {
    const Se3f camera_T_world = Pose(k).Inverse();
    int n = 0;
    for (int j = 0; j < kSceneLandmarks && n < capacity; ++j) {
      Vec2f px;
      if (!camera.Project(camera_T_world * landmarks[j], &px) || !camera.IsInImage(px)) continue;
      if (config.pixel_sigma > 0.0f) {
        px += Vec2f(rng.Normal(0.0f, config.pixel_sigma), rng.Normal(0.0f, config.pixel_sigma));
      }
      if (config.outlier_fraction > 0.0f && rng.Uniform01() < config.outlier_fraction) {
        px = Vec2f(rng.Uniform(0.0f, 319.0f), rng.Uniform(0.0f, 239.0f));
      }
      out[n].track_id = static_cast<std::uint32_t>(j);
      out[n].pixel = px;
      ++n;
    }
    return n;
  }
};

/// Camera centres of the estimate aligned to the truth by a similarity (scale s, R, t) that
/// maps the first two key frames exactly... simpler and exact for the tests: align the
/// estimate's frame 0 with the truth's and scale by the ratio of the first key-frame
/// baselines; returns the largest position error over the key frames [m].
template <class Slam>
float MaxAlignedError(const Slam& slam, const Scene& scene, int particle, float* rotation_err_deg) {
  static KeyframePoint points[256];
  const int n = slam.CopyTrajectory(particle, Span<KeyframePoint>(points));
  if (n < 2) return 1e9f;
  const Se3f gt0 = scene.Pose(static_cast<int>(points[0].frame));
  const Se3f gt1 = scene.Pose(static_cast<int>(points[1].frame));
  const float gt_base = (gt1.translation() - gt0.translation()).norm();
  const float est_base = (points[1].world_T_camera.translation() - points[0].world_T_camera.translation()).norm();
  const float s = gt_base / est_base;
  float worst = 0.0f;
  float worst_rot = 0.0f;
  for (int k = 0; k < n; ++k) {
    const Se3f gt = gt0.Inverse() * scene.Pose(static_cast<int>(points[k].frame));
    const Se3f est = points[0].world_T_camera.Inverse() * points[k].world_T_camera;
    const float err = (gt.translation() - s * est.translation()).norm();
    if (err > worst) worst = err;
    const float rot = (gt.rotation().Inverse() * est.rotation()).Log().norm() * 57.29578f;
    if (rot > worst_rot) worst_rot = rot;
  }
  if (rotation_err_deg != nullptr) *rotation_err_deg = worst_rot;
  return worst;
}

}  // namespace rbslam::mono_slam::test
