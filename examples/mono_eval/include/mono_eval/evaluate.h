// One call from two trajectories to every figure: associate by timestamp, align (Sim(3) or
// SE(3)), ATE + per-axis spreads, RPE. What rbslam_eval prints; usable from any tool.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "mono_eval/alignment.h"
#include "mono_eval/associate.h"
#include "mono_eval/metrics.h"
#include "mono_eval/trajectory_io.h"

namespace rbslam::mono_eval {

struct EvalOptions {
  AlignOptions align;          ///< Sim(3) by default
  double max_dt_s = 0.02;      ///< association tolerance [s] (associate.py's default)
  double offset_s = 0.0;       ///< added to the estimate's timestamps before matching [s]
  RpeOptions rpe;              ///< delta = 1 frame by default
  std::size_t min_matches = 3; ///< fewer matched poses is an error (>= 3)
};

struct EvalResult {
  std::size_t gt_count = 0;               ///< poses in the ground truth [-]
  std::size_t est_count = 0;              ///< poses in the estimate [-]
  std::vector<Match> matches;             ///< gt index <-> est index, by gt time
  std::vector<double> times_s;            ///< ground-truth time of each match [s]
  std::vector<Se3d> gt;                   ///< matched ground-truth poses
  std::vector<Se3d> est_aligned;          ///< matched estimated poses after the alignment
  AlignmentResult alignment;              ///< gt_S_est and how it was found
  AteStats ate;                           ///< absolute trajectory error
  RpeStats rpe;                           ///< relative pose error
};

/// Errors (*error says why; *out is then partly filled at most):
///  * kNotFound: fewer than options.min_matches matched poses;
///  * kDegenerate: the matched positions cannot be aligned (coincident, or collinear without
///    the orientation fallback);
///  * kInvalidArgument: bad options (max_dt not > 0, delta invalid).
Status Evaluate(const std::vector<StampedPose>& gt, const std::vector<StampedPose>& est,
                const EvalOptions& options, EvalResult* out, std::string* error);

}  // namespace rbslam::mono_eval
