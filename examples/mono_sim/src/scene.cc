#include "mono_sim/scene.h"

#include <algorithm>
#include <cmath>

namespace rbslam::mono_sim {
namespace {

// Independent Pcg32 streams, so that e.g. changing the outlier fraction leaves the landmarks and
// the pixel noise of the inliers unchanged.
constexpr std::uint64_t kLandmarkStream = 1;
constexpr std::uint64_t kNoiseStream = 2;
constexpr std::uint64_t kOutlierStream = 3;

constexpr double kPi = 3.14159265358979323846;

bool FinitePositive(double x) { return std::isfinite(x) && x > 0.0; }

double UniformDouble(Pcg32& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng.Uniform01());
}

}  // namespace

Status ValidateConfig(const SceneConfig& c) {
  if (c.num_landmarks < 1 || c.num_landmarks > 100000) return Status::InvalidArgument();
  if (c.num_frames < 2 || c.num_frames > 100000) return Status::InvalidArgument();
  if (!FinitePositive(c.circle_radius_m) || !FinitePositive(c.line_length_m)) {
    return Status::InvalidArgument();
  }
  for (int a = 0; a < 3; ++a) {
    if (!std::isfinite(c.landmark_box.min[a]) || !std::isfinite(c.landmark_box.max[a]) ||
        !(c.landmark_box.min[a] < c.landmark_box.max[a])) {
      return Status::InvalidArgument();
    }
  }
  if (!FinitePositive(c.frame_period_s) || !std::isfinite(c.start_time_s)) {
    return Status::InvalidArgument();
  }
  if (!(c.border_px >= 0.0f) || !std::isfinite(c.border_px) || !FinitePositive(c.min_depth_m)) {
    return Status::InvalidArgument();
  }
  if (!(c.pixel_sigma_px >= 0.0f) || !std::isfinite(c.pixel_sigma_px)) {
    return Status::InvalidArgument();
  }
  if (!(c.outlier_fraction >= 0.0f && c.outlier_fraction <= 1.0f)) {
    return Status::InvalidArgument();
  }
  if (c.width_px > 100000 || c.height_px > 100000 ||
      2.0f * c.border_px >= static_cast<float>(std::min(c.width_px, c.height_px))) {
    return Status::InvalidArgument();
  }
  return PinholeCameraf::Create(c.fx_px, c.fy_px, c.cx_px, c.cy_px, c.width_px, c.height_px)
      .status();
}

Se3d LevelCameraPose(const Vec3d& position, const Vec3d& forward) {
  const Vec3d z = Vec3d(forward.x(), forward.y(), 0.0).normalized();
  const Vec3d y(0.0, 0.0, -1.0);
  const Vec3d x = y.cross(z);
  Mat3d world_R_camera;
  world_R_camera.col(0) = x;
  world_R_camera.col(1) = y;
  world_R_camera.col(2) = z;
  return Se3d(So3<double>::FromMatrix(world_R_camera), position);
}

Se3d PathPose(const SceneConfig& c, double u) {
  if (c.path == PathKind::kCircle) {
    const double theta = 2.0 * kPi * u;
    const Vec3d position(c.circle_radius_m * std::cos(theta), c.circle_radius_m * std::sin(theta),
                         0.0);
    return LevelCameraPose(position, -position);
  }
  return LevelCameraPose(Vec3d(c.line_length_m * u, 0.0, 0.0), Vec3d(0.0, 1.0, 0.0));
}

bool ProjectLandmark(const Scene& scene, const Se3d& world_T_camera, const Vec3d& point_world,
                     Vec2f* pixel, Vec3d* point_camera) {
  const Vec3d p_camera = world_T_camera.Inverse() * point_world;
  if (!(p_camera.z() >= scene.config.min_depth_m)) return false;
  Vec2f uv;
  if (!scene.camera.Project(p_camera.cast<float>(), &uv)) return false;
  if (!scene.camera.IsInImage(uv, scene.config.border_px)) return false;
  if (pixel != nullptr) *pixel = uv;
  if (point_camera != nullptr) *point_camera = p_camera;
  return true;
}

double MedianParallaxDeg(const Scene& scene, std::uint32_t frame_a, std::uint32_t frame_b,
                         std::uint32_t* common) {
  if (common != nullptr) *common = 0;
  if (frame_a >= scene.frames.size() || frame_b >= scene.frames.size()) return 0.0;
  const Se3d& a = scene.frames[frame_a].world_T_camera;
  const Se3d& b = scene.frames[frame_b].world_T_camera;
  std::vector<double> angles;
  for (const Vec3d& p : scene.landmarks) {
    if (!ProjectLandmark(scene, a, p, nullptr) || !ProjectLandmark(scene, b, p, nullptr)) continue;
    const Vec3d ra = a.translation() - p;
    const Vec3d rb = b.translation() - p;
    angles.push_back(std::atan2(ra.cross(rb).norm(), ra.dot(rb)) * 180.0 / kPi);
  }
  if (common != nullptr) *common = static_cast<std::uint32_t>(angles.size());
  if (angles.empty()) return 0.0;
  std::nth_element(angles.begin(), angles.begin() + static_cast<long>(angles.size() / 2),
                   angles.end());
  return angles[angles.size() / 2];
}

std::uint32_t CountInliers(const Frame& frame) {
  std::uint32_t n = 0;
  for (const Observation& o : frame.observations) n += o.is_outlier ? 0u : 1u;
  return n;
}

Status MakeScene(const SceneConfig& c, Scene* scene) {
  RBSLAM_TRY(ValidateConfig(c));
  Scene s;
  s.config = c;
  s.camera = PinholeCameraf::Create(c.fx_px, c.fy_px, c.cx_px, c.cy_px, c.width_px, c.height_px)
                 .value();

  Pcg32 landmark_rng(c.seed, kLandmarkStream);
  s.landmarks.reserve(c.num_landmarks);
  for (std::uint32_t i = 0; i < c.num_landmarks; ++i) {
    Vec3d p;
    for (int a = 0; a < 3; ++a) {
      p[a] = UniformDouble(landmark_rng, c.landmark_box.min[a], c.landmark_box.max[a]);
    }
    s.landmarks.push_back(p);
  }

  Pcg32 noise_rng(c.seed, kNoiseStream);
  Pcg32 outlier_rng(c.seed, kOutlierStream);
  std::uint32_t next_spurious_track = c.num_landmarks;
  const float max_u = static_cast<float>(c.width_px - 1);
  const float max_v = static_cast<float>(c.height_px - 1);
  const double u_step = c.path == PathKind::kCircle
                            ? 1.0 / static_cast<double>(c.num_frames)
                            : 1.0 / static_cast<double>(c.num_frames - 1);
  s.frames.resize(c.num_frames);
  std::vector<std::uint32_t> order;
  for (std::uint32_t k = 0; k < c.num_frames; ++k) {
    Frame& f = s.frames[k];
    f.index = k;
    f.timestamp_s = c.start_time_s + c.frame_period_s * static_cast<double>(k);
    f.world_T_camera = PathPose(c, u_step * static_cast<double>(k));
    for (std::uint32_t i = 0; i < c.num_landmarks; ++i) {
      Vec2f uv;
      if (!ProjectLandmark(s, f.world_T_camera, s.landmarks[i], &uv)) continue;
      // Two normal draws per visible landmark, even at sigma = 0 (keeps the streams aligned).
      const float du = noise_rng.Normal(0.0f, c.pixel_sigma_px);
      const float dv = noise_rng.Normal(0.0f, c.pixel_sigma_px);
      const Vec2f noisy(uv.x() + du, uv.y() + dv);
      if (!s.camera.IsInImage(noisy)) continue;  // pushed out of the image by the noise
      Observation o;
      o.track_id = i;
      o.landmark_id = i;
      o.pixel = noisy;
      f.observations.push_back(o);
    }
    // Outliers: round(fraction * n) observations chosen uniformly (partial Fisher-Yates).
    const auto n = static_cast<std::uint32_t>(f.observations.size());
    const auto num_outliers = static_cast<std::uint32_t>(
        std::floor(static_cast<double>(c.outlier_fraction) * static_cast<double>(n) + 0.5));
    order.resize(n);
    for (std::uint32_t i = 0; i < n; ++i) order[i] = i;
    for (std::uint32_t j = 0; j < num_outliers; ++j) {
      const std::uint32_t pick = j + outlier_rng.UniformInt(n - j);
      std::swap(order[j], order[pick]);
      Observation& o = f.observations[order[j]];
      o.pixel = Vec2f(outlier_rng.Uniform(0.0f, max_u), outlier_rng.Uniform(0.0f, max_v));
      o.is_outlier = true;
      if (c.outlier_mode == OutlierMode::kSpuriousTrack) {
        o.track_id = next_spurious_track++;
        o.landmark_id = kNoLandmark;
      }
    }
    for (Observation& o : f.observations) {
      // Always succeeds for an in-image pixel of an undistorted camera.
      static_cast<void>(s.camera.Unproject(o.pixel, &o.bearing));
    }
    std::sort(f.observations.begin(), f.observations.end(),
              [](const Observation& a, const Observation& b) { return a.track_id < b.track_id; });
  }
  *scene = std::move(s);
  return Status::Ok();
}

}  // namespace rbslam::mono_sim
