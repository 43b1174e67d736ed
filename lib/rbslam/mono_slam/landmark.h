// Landmark: one 3-D point of the monocular map (Tomono, ICRA 2007, Sec. V-D), as stored in the
// filter's shared copy-on-write pool (rbslam/base/shared_pool.h). Particles refer to landmarks
// through their tables (landmark_table.h); resampling copies tables, not landmarks.
//
// A landmark starts as a *candidate*: the first view of a track (the camera pose of the
// particle at that key frame and the bearing), no position yet. With the paper's rule
// (LandmarkUpdate::kTriangulation) it becomes *triangulated* at the first later key frame with
// enough parallax, and is re-triangulated from (anchor view, current view) at every key frame,
// replaced when the new covariance is smaller (triangulation.h). With the inverse-depth EKF
// (LandmarkUpdate::kInverseDepth, Montiel, Civera & Davison, RSS 2006) the state is
// (a, b, ρ) in the anchor camera, p_anchor = (a, b, 1) / ρ, updated by an EKF at every key
// frame (inverse_depth.h); `world_p`/covariance are then its Euclidean image (for outputs).
// Why the anchor view is stored in the landmark: particles sharing a landmark descend from the
// particle that created it, so they share its pose at the anchor key frame as well.
// Size: 112 bytes (static_assert below).
#pragma once

#include <cstdint>

#include "rbslam/geometry/se3.h"
#include "rbslam/geometry/types.h"

namespace rbslam::mono_slam {

enum class LandmarkState : std::uint8_t {
  kCandidate = 0,     ///< first view only (anchor pose + bearing), no position
  kTriangulated = 1,  ///< position and covariance from two views (the paper's rule)
  kInverseDepth = 2,  ///< (a, b, ρ) in the anchor camera with an EKF covariance
};

/// Symmetric 3x3 matrix stored as its upper triangle: xx, xy, xz, yy, yz, zz. Size: 24 bytes.
struct SymMat3f {
  float v[6] = {0, 0, 0, 0, 0, 0};

  [[nodiscard]] Mat3f Full() const {
    Mat3f m;
    m << v[0], v[1], v[2], v[1], v[3], v[4], v[2], v[4], v[5];
    return m;
  }
  static SymMat3f FromFull(const Mat3f& m) {
    SymMat3f s;
    s.v[0] = m(0, 0);
    s.v[1] = 0.5f * (m(0, 1) + m(1, 0));
    s.v[2] = 0.5f * (m(0, 2) + m(2, 0));
    s.v[3] = m(1, 1);
    s.v[4] = 0.5f * (m(1, 2) + m(2, 1));
    s.v[5] = m(2, 2);
    return s;
  }
  [[nodiscard]] float Trace() const { return v[0] + v[3] + v[5]; }
};

struct Landmark {
  Se3f world_T_anchor;                   ///< camera pose of the first view [-, scale units]
  Vec3f anchor_bearing = Vec3f::Zero();  ///< unit bearing of the first view, anchor camera [-]
  Vec3f world_p = Vec3f::Zero();         ///< position [scale units] (not for candidates)
  SymMat3f covariance;                   ///< of world_p [units²]; kInverseDepth: of (a, b, ρ)
  Vec3f inverse_depth = Vec3f::Zero();   ///< (a, b, ρ) in the anchor camera (kInverseDepth) [-, -, 1/units]
  std::uint32_t track_id = 0;            ///< the feature track it belongs to [-]
  std::uint32_t anchor_keyframe = 0;     ///< key-frame index of the first view [-]
  std::uint32_t last_keyframe = 0;       ///< key-frame index of the last inlier view [-]
  std::uint16_t views = 0;               ///< key frames that observed it as an inlier [-]
  LandmarkState state = LandmarkState::kCandidate;  ///< see LandmarkState [-]
  std::uint8_t outlier_streak = 0;       ///< consecutive key frames rejected as outlier [-]
};
static_assert(sizeof(Landmark) <= 112, "Landmark budget: 112 bytes");

}  // namespace rbslam::mono_slam
