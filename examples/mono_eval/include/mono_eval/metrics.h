// Trajectory error metrics: ATE and the per-axis error spread after alignment (the figures of
// Tomono's Fig. 4 table), and RPE (Sturm et al., "A Benchmark for the Evaluation of RGB-D SLAM
// Systems", IROS 2012). Inputs are matched pose lists: gt[i] and est[i] belong to the same time.
//
// Definitions (Q_i = ground truth, P_i = estimate, S = the alignment gt_S_est, n poses):
//  * aligned estimate   P'_i = S P_i = (R R_Pi, s R t_Pi + t)
//  * position error     e_i = t_P'i - t_Qi                       (ground-truth world axes) [m]
//  * ATE RMSE           sqrt((1/n) sum |e_i|^2); mean, median, max of |e_i|
//  * path length        L = sum_{i>0} |t_Qi - t_Q(i-1)|  (matched ground-truth poses, in order)
//  * ATE % of path      100 * RMSE / L
//  * per-axis sigma     sigma_x = sqrt((1/n) sum (e_i,x - mean_x)^2), likewise y, z
//                       (population std. dev. about the mean error; the per-axis RMS
//                       sqrt((1/n) sum e_i,x^2) is given too)
//  * orientation error  dR_i = R_Qi^T R_P'i (in the ground-truth body frame); its roll, pitch,
//                       yaw as in So3::ToRollPitchYaw (dR = Rz(yaw) Ry(pitch) Rx(roll): roll
//                       about the body x axis, pitch about y, yaw about z; for a camera body
//                       x right, y down, z forward). sigma_roll = the std. dev. of roll_i about
//                       its mean, etc.; rotation RMSE = sqrt((1/n) sum |Log dR_i|^2) [rad]
//  * the same in world axes: dW_i = R_P'i R_Qi^T (the error rotation applied in the world
//                       frame, so for a world with z up its yaw is the heading error); roll,
//                       pitch, yaw of dW_i about the world x, y, z, their means and sigmas.
//                       |Log dW_i| = |Log dR_i|: only the axes differ.
//  * RPE                for pairs (i, j = i + delta): E_i = (Q_i^-1 Q_j)^-1 (P'_i^-1 P'_j);
//                       translational RMSE = sqrt((1/m) sum |trans(E_i)|^2) over m pairs, also
//                       mean/median/max; rotational: the angle |Log rot(E_i)|, mean and RMSE.
//                       P'_i^-1 P'_j = (R_Pi^T R_Pj, s R_Pi^T (t_Pj - t_Pi)): the rigid part of
//                       S cancels, only its scale s acts (the "RPE after the Sim(3) scale").
//                       delta in frames: j = i + delta over the matched list. delta in seconds:
//                       j = the matched pose after i whose time is nearest to t_i + delta, for
//                       every i with t_i + delta <= t_last.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"

namespace rbslam::mono_eval {

struct AteStats {
  std::size_t count = 0;        ///< matched poses n [-]
  double rmse_m = 0.0;          ///< [m]
  double mean_m = 0.0;          ///< [m]
  double median_m = 0.0;        ///< [m]
  double max_m = 0.0;           ///< [m]
  double path_length_m = 0.0;   ///< L [m]
  double rmse_percent = 0.0;    ///< 100 RMSE / L [%] (0 when L = 0)
  Vec3d position_mean_m = Vec3d::Zero();   ///< mean e_i per axis [m]
  Vec3d position_sigma_m = Vec3d::Zero();  ///< sigma_x, sigma_y, sigma_z [m]
  Vec3d position_rms_m = Vec3d::Zero();    ///< per-axis RMS of e_i [m]
  Vec3d rpy_mean_rad = Vec3d::Zero();      ///< mean roll, pitch, yaw of dR_i [rad]
  Vec3d rpy_sigma_rad = Vec3d::Zero();     ///< sigma_roll, sigma_pitch, sigma_yaw [rad]
  double rotation_rmse_rad = 0.0;          ///< sqrt(mean |Log dR_i|^2) [rad]
  Vec3d rpy_world_mean_rad = Vec3d::Zero();   ///< mean roll, pitch, yaw of dW_i [rad]
  Vec3d rpy_world_sigma_rad = Vec3d::Zero();  ///< their sigmas [rad]
};

enum class DeltaUnit : std::uint8_t { kFrames, kSeconds };

struct RpeOptions {
  double delta = 1.0;                    ///< frames (an integer >= 1) or seconds (> 0)
  DeltaUnit unit = DeltaUnit::kFrames;   ///< what delta counts
};

struct RpeStats {
  std::size_t count = 0;          ///< pairs m [-]
  double trans_rmse_m = 0.0;      ///< [m]
  double trans_mean_m = 0.0;      ///< [m]
  double trans_median_m = 0.0;    ///< [m]
  double trans_max_m = 0.0;       ///< [m]
  double rot_rmse_rad = 0.0;      ///< [rad]
  double rot_mean_rad = 0.0;      ///< [rad]
  double rot_max_rad = 0.0;       ///< [rad]
};

/// ATE and spreads of matched, already aligned poses. InvalidArgument: sizes differ or empty.
Status ComputeAte(const std::vector<Se3d>& gt, const std::vector<Se3d>& est_aligned,
                  AteStats* out);

/// RPE of matched poses (est aligned, or at least scaled). times_s: the matched ground-truth
/// times (only used for DeltaUnit::kSeconds; may be empty for frames). InvalidArgument: sizes
/// differ, delta not finite/positive (or not an integer for frames). No pair (the
/// trajectory is shorter than delta): Ok with count = 0.
Status ComputeRpe(const std::vector<Se3d>& gt, const std::vector<Se3d>& est_aligned,
                  const std::vector<double>& times_s, const RpeOptions& options, RpeStats* out);

}  // namespace rbslam::mono_eval
