// rbslam::mono_sim — a 3-D scene for the monocular SLAM experiment of Tomono (ICRA 2007),
// Fig. 4: point landmarks, a camera moving along a circle (radius 7 m) or a straight line
// (16 m), per frame the true pose and the feature tracks seen in the image (Gaussian pixel
// noise, a fraction of mistracked features as outliers). Hosted (std::vector), deterministic:
// one seed gives the same scene on every target (Pcg32, no std:: distributions).
//
// Frames (right-handed, metres):
//  * World: z up, x-y the horizontal plane. The circle is centred at the origin in the plane
//    z = 0; the line runs from (0, 0, 0) along +x.
//  * Camera: the usual pinhole frame, x right, y down, z forward (optical axis). The camera is
//    kept level (its x axis horizontal, its y axis = -world z), so all rotation between frames
//    is yaw about the world vertical.
//  * Poses are world_T_camera: p_world = R p_camera + t (t = the camera centre).
//
// Camera orientation along the paths (the paper gives none of this; see README.md):
//  * Circle: at angle theta_k the camera sits at (r cos theta, r sin theta, 0) and looks at the
//    centre. Landmarks fill a box around the centre that stays in view from every point of the
//    circle, so every landmark is visible in every frame; between frames the camera turns by
//    the angular step (5 deg by default: inside a +-10 deg search region even without a
//    prediction) and the baseline 2 r sin(step / 2) (0.61 m) gives ~5 deg parallax at the centre.
//  * Line: the camera looks sideways (+y, to the left of the motion) at a wall-like slab of
//    landmarks beside the line, with no rotation between frames; landmarks enter the image on
//    one side and leave on the other (each stays ~8-16 of the 33 frames in view by default).
#pragma once

#include <cstdint>
#include <vector>

#include "rbslam/base/random.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/pinhole_camera.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/geometry/types.h"

namespace rbslam::mono_sim {

enum class PathKind : std::uint8_t {
  kCircle,  ///< Full circle (closed loop) of radius circle_radius_m, looking at the centre.
  kLine,    ///< Straight line of line_length_m along +x, looking sideways (+y).
};

enum class OutlierMode : std::uint8_t {
  /// The observation keeps its track id and landmark id but its pixel is replaced by a uniformly
  /// random pixel in the image: a feature tracker that jumped to the wrong place.
  kMistrack,
  /// The observation is replaced by a uniformly random pixel with a fresh track id never used
  /// before (a spurious feature that appears once); its landmark_id is kNoLandmark and the true
  /// landmark is not observed in that frame.
  kSpuriousTrack,
};

/// landmark_id of an observation that belongs to no landmark (OutlierMode::kSpuriousTrack).
constexpr std::uint32_t kNoLandmark = 0xFFFFFFFFu;

/// Axis-aligned box [min, max] in world coordinates [m].
struct Box {
  Vec3d min = Vec3d::Zero();  ///< lower corner [m]
  Vec3d max = Vec3d::Zero();  ///< upper corner [m]
};

/// Everything that defines a scene. Defaults: the circle experiment (SceneConfig::Circle());
/// SceneConfig::Line() gives the straight-line experiment. Reasons for every default are in
/// examples/mono_sim/README.md.
struct SceneConfig {
  PathKind path = PathKind::kCircle;  ///< which camera path
  std::uint32_t num_landmarks = 50;   ///< landmarks drawn uniformly in `landmark_box` [-]
  /// Frames along the path [-]. Circle: theta_k = 2 pi k / num_frames, k = 0..num_frames-1
  /// (the last frame is one step before closing the loop). Line: evenly spaced from the start
  /// to the end of the line, both ends included.
  std::uint32_t num_frames = 72;
  double circle_radius_m = 7.0;   ///< circle radius [m] (the paper's 700 cm)
  double line_length_m = 16.0;    ///< line length [m] (the paper's 1600 cm)
  /// Where the landmarks are drawn [m]. Circle default: x, y in [-2, 2], z in [-1.5, 1.5]
  /// (in view from the whole circle with f = 300 px, 320x240, see README.md).
  Box landmark_box = {Vec3d(-2.0, -2.0, -1.5), Vec3d(2.0, 2.0, 1.5)};
  double frame_period_s = 0.1;  ///< time between frames [s]; frame k has t = k * period
  double start_time_s = 0.0;    ///< timestamp of frame 0 [s]

  // Camera (the Fig. 3 tool's: f = 300 px, 320x240, principal point at the centre).
  float fx_px = 300.0f;     ///< focal length x [px]
  float fy_px = 300.0f;     ///< focal length y [px]
  float cx_px = 160.0f;     ///< principal point x [px]
  float cy_px = 120.0f;     ///< principal point y [px]
  std::int32_t width_px = 320;   ///< image width [px]
  std::int32_t height_px = 240;  ///< image height [px]
  /// A landmark is visible when it is at least min_depth_m in front of the camera and its
  /// noise-free pixel lies in [border, width - 1 - border] x [border, height - 1 - border].
  float border_px = 2.0f;
  double min_depth_m = 0.1;  ///< nearer landmarks are not observed [m]

  float pixel_sigma_px = 0.5f;    ///< std. dev. of the Gaussian pixel noise, per axis [px]
  float outlier_fraction = 0.2f;  ///< fraction of each image's observations made outliers [0, 1]
  OutlierMode outlier_mode = OutlierMode::kMistrack;  ///< what an outlier is
  std::uint64_t seed = 2007;      ///< Pcg32 seed: same seed, same scene

  /// The circle experiment (the defaults above).
  static SceneConfig Circle() { return SceneConfig(); }
  /// The straight-line experiment: 16 m along +x, 33 frames (0.5 m apart), camera looking at
  /// +y; landmarks in the slab x in [-3, 19], y in [4, 8], z in [-1.5, 1.5]; 100 landmarks so
  /// that ~25-30 are in view (with 50 only ~13, fewer than the pose search's 12 inliers after
  /// 20 % outliers and the track turnover).
  static SceneConfig Line() {
    SceneConfig c;
    c.path = PathKind::kLine;
    c.num_landmarks = 100;
    c.num_frames = 33;
    c.landmark_box = {Vec3d(-3.0, 4.0, -1.5), Vec3d(19.0, 8.0, 1.5)};
    return c;
  }
};

/// One feature observation in one image.
struct Observation {
  std::uint32_t track_id = 0;     ///< feature track id (= landmark id unless spurious) [-]
  std::uint32_t landmark_id = 0;  ///< the true landmark (kNoLandmark for a spurious track) [-]
  Vec2f pixel = Vec2f::Zero();    ///< measured pixel (noisy, or random for an outlier) [px]
  Vec3f bearing = Vec3f::UnitZ(); ///< unit ray of `pixel` in the camera frame (Unproject) [-]
  bool is_outlier = false;        ///< true when `pixel` is not the landmark's projection + noise
};

/// One image: its time, true pose and observations (sorted by track id).
struct Frame {
  std::uint32_t index = 0;   ///< frame number, 0-based [-]
  double timestamp_s = 0.0;  ///< [s]
  Se3d world_T_camera;       ///< true camera pose (camera centre = translation) [m]
  std::vector<Observation> observations;  ///< every visible landmark, outliers included
};

struct Scene {
  SceneConfig config;               ///< what the scene was made from
  PinholeCameraf camera;            ///< the camera (no distortion)
  std::vector<Vec3d> landmarks;     ///< true landmark positions, index = landmark id [m, world]
  std::vector<Frame> frames;        ///< the frames in time order
};

/// Checks `config`: finite positive sizes and radius/length, num_landmarks in [1, 100000],
/// num_frames in [2, 100000], a box with min < max on every axis, a valid camera,
/// sigma >= 0 and finite, outlier_fraction in [0, 1]. InvalidArgument otherwise.
Status ValidateConfig(const SceneConfig& config);

/// Builds the scene: landmarks, poses, observations. InvalidArgument for a bad config (then
/// *scene is untouched).
Status MakeScene(const SceneConfig& config, Scene* scene);

/// The true pose of a camera at path parameter `u` in [0, 1] (0 = first frame, 1 = last frame
/// of the line, or theta = 2 pi for the circle) for `config`'s path.
Se3d PathPose(const SceneConfig& config, double u);

/// Level camera at `position` looking along the horizontal direction `forward` (world frame,
/// forward.z() is ignored): camera z = forward, y = -world z, x = y x z.
Se3d LevelCameraPose(const Vec3d& position, const Vec3d& forward);

/// Projects a world point through the true pose without noise. False when it is behind
/// min_depth_m or outside the image (with the border). Both outputs may be null.
bool ProjectLandmark(const Scene& scene, const Se3d& world_T_camera, const Vec3d& point_world,
                     Vec2f* pixel, Vec3d* point_camera = nullptr);

/// Median over the landmarks seen (noise-free) in both frames a and b of the parallax angle, the
/// angle at the landmark between the rays to the two camera centres [deg]; 0 when none.
double MedianParallaxDeg(const Scene& scene, std::uint32_t frame_a, std::uint32_t frame_b,
                         std::uint32_t* common = nullptr);

/// Number of observations of `frame` that are not outliers.
std::uint32_t CountInliers(const Frame& frame);

}  // namespace rbslam::mono_sim
