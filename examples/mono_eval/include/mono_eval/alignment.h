// Aligning an estimated trajectory to the ground truth.
//
// Umeyama (IEEE PAMI 13(4), 1991, "Least-squares estimation of transformation parameters
// between two point patterns"): for points x_i (source, the estimate) and y_i (target, the
// ground truth), i = 1..n, find s, R, t minimising (1/n) sum |y_i - (s R x_i + t)|^2:
//   mu_x, mu_y              the centroids,
//   sigma_x^2 = (1/n) sum |x_i - mu_x|^2                                   (Eq. 36)
//   Sigma_xy  = (1/n) sum (y_i - mu_y)(x_i - mu_x)^T = U D V^T (SVD)        (Eq. 38)
//   S = I, or diag(1, 1, -1) when det(U) det(V) < 0 (the reflection fix)    (Eq. 39, 43)
//   R = U S V^T,  s = tr(D S) / sigma_x^2 (1 for SE(3)),  t = mu_y - s R mu_x  (Eq. 40-42)
// All in double.
//
// Straight-line trajectories: positions on a line leave the rotation about that line
// undetermined (Umeyama reports Degenerate). AlignTrajectory then (or when the positions are
// nearly collinear, see AlignOptions::min_spread_ratio) takes the rotation from the
// orientations instead: R = the rotation nearest (Frobenius) to sum_i R_gt,i R_est,i^T (SVD with
// the same reflection fix), then s and t from the positions with R fixed:
//   s = sum (y_i - mu_y) . R (x_i - mu_x) / sum |x_i - mu_x|^2,   t = mu_y - s R mu_x.
#pragma once

#include <cstdint>
#include <vector>

#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/geometry/types.h"

namespace rbslam::mono_eval {

/// A similarity transform y = s R x + t (target_S_source).
struct Sim3 {
  double scale = 1.0;                       ///< s > 0 [-]
  Mat3d rotation = Mat3d::Identity();       ///< R, det = +1
  Vec3d translation = Vec3d::Zero();        ///< t [m, target frame]

  Vec3d operator*(const Vec3d& p) const { return scale * (rotation * p) + translation; }
  /// Maps a pose of the source frame into the target frame: (R R_p, s R t_p + t).
  Se3d Apply(const Se3d& source_T_body) const {
    return Se3d(So3<double>::FromMatrix(rotation * source_T_body.rotation().matrix()),
                *this * source_T_body.translation());
  }
};

/// What Umeyama saw in the data (for conditioning checks).
struct UmeyamaInfo {
  Vec3d singular_values = Vec3d::Zero();  ///< D of Sigma_xy, decreasing [m^2]
  Vec3d source_spread_m = Vec3d::Zero();  ///< sqrt of the eigenvalues of the source covariance, decreasing [m]
  double rmse_m = 0.0;                    ///< residual sqrt((1/n) sum |y - (s R x + t)|^2) [m]
};

/// Umeyama's closed form. with_scale = false gives the SE(3) solution (s = 1).
/// InvalidArgument: sizes differ, fewer than 3 points, or a non-finite coordinate.
/// Degenerate: the source or the target points are collinear or coincident (second principal
/// spread <= 1e-6 x the first, or <= 1e-12 m), or Sigma_xy has rank < 2.
/// On error *out is untouched.
Status Umeyama(const std::vector<Vec3d>& source, const std::vector<Vec3d>& target,
               bool with_scale, Sim3* target_S_source, UmeyamaInfo* info = nullptr);

/// The rotation nearest to M in the Frobenius norm (U S V^T of M = U D V^T, det fix).
Mat3d NearestRotation(const Mat3d& m);

enum class AlignmentKind : std::uint8_t {
  kSim3,  ///< scale, rotation, translation (monocular runs: the scale is unobservable)
  kSe3,   ///< rotation and translation only (s = 1)
};

enum class RotationSource : std::uint8_t {
  kPositions,     ///< Umeyama on the positions
  kOrientations,  ///< nearly collinear positions: rotation from the orientations (see above)
};

struct AlignOptions {
  AlignmentKind kind = AlignmentKind::kSim3;  ///< Sim(3) or SE(3)
  /// Positions count as nearly collinear when the second principal spread (std. dev.) of the
  /// estimated positions is below this fraction of the first [-]; 0 disables the test.
  double min_spread_ratio = 0.02;
  bool orientation_fallback = true;  ///< false: nearly collinear positions are Degenerate
};

struct AlignmentResult {
  Sim3 gt_S_est;                                        ///< maps the estimate onto the ground truth
  RotationSource rotation_source = RotationSource::kPositions;  ///< how R was found
  double spread_ratio = 0.0;   ///< second / first principal spread of the estimated positions [-]
};

/// Aligns matched poses (gt[i] <-> est[i]). InvalidArgument: sizes differ or fewer than 3.
/// Degenerate: Umeyama degenerate and no fallback possible (coincident positions, or the
/// fallback disabled). On error *out is untouched.
Status AlignTrajectory(const std::vector<Se3d>& gt, const std::vector<Se3d>& est,
                       const AlignOptions& options, AlignmentResult* out);

}  // namespace rbslam::mono_eval
