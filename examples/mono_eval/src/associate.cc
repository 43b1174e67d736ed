#include "mono_eval/associate.h"

#include <algorithm>
#include <cmath>

namespace rbslam::mono_eval {

std::vector<Match> AssociateTimestamps(const std::vector<double>& first_s,
                                       const std::vector<double>& second_s, double max_dt_s,
                                       double offset_s) {
  std::vector<Match> candidates;
  if (!(max_dt_s > 0.0) || !std::isfinite(offset_s)) return candidates;
  std::size_t lo = 0;  // first j that may still be within max_dt of some later i
  for (std::size_t i = 0; i < first_s.size(); ++i) {
    while (lo < second_s.size() && second_s[lo] + offset_s <= first_s[i] - max_dt_s) ++lo;
    for (std::size_t j = lo; j < second_s.size(); ++j) {
      const double dt = first_s[i] - (second_s[j] + offset_s);
      if (dt <= -max_dt_s) break;
      if (std::fabs(dt) < max_dt_s) candidates.push_back(Match{i, j, dt});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Match& a, const Match& b) {
    const double da = std::fabs(a.dt_s);
    const double db = std::fabs(b.dt_s);
    if (da != db) return da < db;
    if (a.first != b.first) return a.first < b.first;
    return a.second < b.second;
  });
  std::vector<bool> first_used(first_s.size(), false);
  std::vector<bool> second_used(second_s.size(), false);
  std::vector<Match> matches;
  for (const Match& m : candidates) {
    if (first_used[m.first] || second_used[m.second]) continue;
    first_used[m.first] = true;
    second_used[m.second] = true;
    matches.push_back(m);
  }
  std::sort(matches.begin(), matches.end(),
            [](const Match& a, const Match& b) { return a.first < b.first; });
  return matches;
}

}  // namespace rbslam::mono_eval
