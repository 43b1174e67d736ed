// Timestamp association of two trajectories, as the TUM benchmark's associate.py does it:
// every pair (i, j) with |t_first[i] - (t_second[j] + offset)| < max_dt is a candidate; the
// candidates are taken greedily by increasing difference (ties: smaller i, then smaller j), each
// index at most once (one-to-one). The result is sorted by i.
#pragma once

#include <cstddef>
#include <vector>

namespace rbslam::mono_eval {

struct Match {
  std::size_t first = 0;   ///< index into the first (ground-truth) timestamps [-]
  std::size_t second = 0;  ///< index into the second (estimated) timestamps [-]
  double dt_s = 0.0;       ///< t_first - (t_second + offset) [s]
};

/// Both timestamp lists must be sorted increasingly (ReadTumTrajectory guarantees it); then
/// the candidates of each i form one window of j found by a sweep, so the work is
/// O((n + m + c) log c) for c candidate pairs, not O(n m). max_dt_s <= 0 or NaN gives no match.
std::vector<Match> AssociateTimestamps(const std::vector<double>& first_s,
                                       const std::vector<double>& second_s, double max_dt_s,
                                       double offset_s = 0.0);

}  // namespace rbslam::mono_eval
