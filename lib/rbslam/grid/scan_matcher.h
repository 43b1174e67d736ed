// Hill-climbing scan matcher against one particle's grid (GMapping's ScanMatcher::optimize):
// starting at the odometry prediction, try +-linear_step in x, y and +-angular_step in theta;
// move to the best neighbour while the score improves, otherwise halve the steps, up to
// `refinements` halvings and max_evaluations score evaluations in total. With a prior, the
// initial steps grow with its std-devs (prior_step_fraction), with extra halvings to the same
// final step.
// The score is EndpointScore (sum over beams of exp(-d^2 / 2 sigma^2)) with the matcher's own
// window and beam stride. "Good" compares the score with the number of beams scored.
// With a PosePrior (the odometry prediction and its std-devs) the climber maximises
//   J(x) = score(x) - odometry_weight * 0.5 * mahalanobis^2(x, prior)
// (a Gaussian form of GMapping's linear/angularOdometryReliability): where the scan constrains a
// direction weakly (a corridor, one box face) the match no longer slides along it.
#pragma once

#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/se2.h"
#include "rbslam/grid/observation_model.h"
#include "rbslam/grid/occupancy_grid.h"

namespace rbslam {

struct ScanMatcherParams {
  float linear_step = 0.05f;      ///< [m] initial step.
  float angular_step = 0.05f;     ///< [rad] initial step.
  std::int32_t refinements = 3;   ///< Step halvings (final step 1/8 of the initial one).
  std::int32_t max_evaluations = 200;  ///< Bound on score evaluations per match.
  /// The match is "good" when score >= min_score_fraction * (used beams); otherwise the
  /// scan-matching proposal falls back to the odometry proposal. 0.1: a scan that sees mostly
  /// unmapped space (a new room, after a turn) still matches on the part that is mapped (the
  /// odometry prior holds the rest); at 0.3 all particles fell back to the motion model there and
  /// the filter took 2-4 degree errors per step on Intel (README, "Real buildings").
  float min_score_fraction = 0.1f;
  std::int32_t min_beams = 10;    ///< Fewer used beams than this -> poor match.
  /// Score every beam_stride-th prepared beam (speed); reduced (down to 1) when fewer than
  /// min_beams beams would remain: stride_eff = max(1, min(beam_stride, prepared / min_beams)).
  std::int32_t beam_stride = 2;
  std::int32_t window_cells = 1;  ///< Search half-width of the score (GMapping's kernelSize).
  /// Weight of the odometry prior in the objective [score units per 0.5 sigma^2] (0 = off).
  float odometry_weight = 1.0f;
  /// Convergence basin from the prior (when MatchScan gets one): the initial steps are at least
  /// this fraction of the prior's std-devs (linear: the larger of sigma_x, sigma_y), with as many
  /// extra halvings as keep the final step of linear_step / angular_step (0 = off, the default).
  /// Measured on the shared logs (README, "Real buildings"): 0.5 helps a log with a scan every
  /// metre and 30-60 degree turns between scans (fhw: 1.6 -> 0.73 m at d = 100) but hurts Intel
  /// (0.15 -> 0.39 m: large angular starts on turns jump to wrong optima), so it is off.
  float prior_step_fraction = 0.0f;

  [[nodiscard]] Status Validate() const;
};

struct ScanMatchResult {
  Se2f world_T_laser;          ///< [m, m, rad] best laser pose found.
  float score = 0.0f;          ///< EndpointScore at the best pose.
  float objective = 0.0f;      ///< J at the best pose: score minus the prior's penalty.
  std::int32_t evaluations = 0;
  bool good = false;           ///< score passed min_score_fraction and min_beams.
};

/// Gaussian prior on the laser pose, axis-aligned in the frame of `mean`.
struct PosePrior {
  Se2f mean;                  ///< [m, m, rad]
  float sigma_x = 1.0f;       ///< [m] along mean's x axis.
  float sigma_y = 1.0f;       ///< [m] along mean's y axis.
  float sigma_theta = 1.0f;   ///< [rad]
};

ScanMatchResult MatchScan(const OccupancyGrid& grid, const Se2f& world_T_laser_guess,
                          Span<const BeamEndpoint> beams, const ObservationParams& observation,
                          const ScanMatcherParams& params, const PosePrior* prior = nullptr);

}  // namespace rbslam
