#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "mono_eval/associate.h"
#include "rbslam/base/random.h"

using namespace rbslam;
using namespace rbslam::mono_eval;

namespace {

// associate.py literally: all pairs under the tolerance, sorted by (diff, i, j), greedy.
std::vector<Match> BruteForce(const std::vector<double>& a, const std::vector<double>& b,
                              double max_dt) {
  std::vector<Match> c;
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (std::size_t j = 0; j < b.size(); ++j) {
      if (std::fabs(a[i] - b[j]) < max_dt) c.push_back(Match{i, j, a[i] - b[j]});
    }
  }
  std::sort(c.begin(), c.end(), [](const Match& x, const Match& y) {
    if (std::fabs(x.dt_s) != std::fabs(y.dt_s)) return std::fabs(x.dt_s) < std::fabs(y.dt_s);
    return x.first != y.first ? x.first < y.first : x.second < y.second;
  });
  std::vector<bool> ua(a.size()), ub(b.size());
  std::vector<Match> out;
  for (const Match& m : c) {
    if (ua[m.first] || ub[m.second]) continue;
    ua[m.first] = ub[m.second] = true;
    out.push_back(m);
  }
  std::sort(out.begin(), out.end(), [](const Match& x, const Match& y) { return x.first < y.first; });
  return out;
}

}  // namespace

TEST_CASE("Association with jitter: every estimate finds its own ground-truth stamp") {
  Pcg32 rng(7);
  std::vector<double> gt, est;
  for (int i = 0; i < 300; ++i) gt.push_back(100.0 + 0.01 * i);           // 100 Hz
  for (int i = 0; i < 100; ++i) {
    est.push_back(100.0 + 0.03 * i + 0.004 * (rng.Uniform01() * 2.0 - 1.0));  // 30 Hz, +-4 ms
  }
  const std::vector<Match> m = AssociateTimestamps(gt, est, 0.02);
  REQUIRE(m.size() == 100);
  for (std::size_t k = 0; k < m.size(); ++k) {
    CHECK(m[k].second == k);
    CHECK(m[k].first == 3 * k);  // the nearest 100 Hz stamp (jitter < 5 ms)
    CHECK(std::fabs(m[k].dt_s) < 0.005);
    CHECK(m[k].dt_s == doctest::Approx(gt[m[k].first] - est[m[k].second]));
  }
}

TEST_CASE("Association is one-to-one and greedy by the smallest difference") {
  // est 0.06 is nearer gt 0.1 (0.04) than gt 0.0 (0.06): gt 0.0 stays unmatched.
  std::vector<Match> m = AssociateTimestamps({0.0, 0.1}, {0.06}, 0.1);
  REQUIRE(m.size() == 1);
  CHECK(m[0].first == 1);
  CHECK(m[0].second == 0);
  // Two estimates compete for gt 2.0: 1.95 wins (0.05); 1.9 takes its second choice, gt 1.0
  // (0.9), only when that is within the tolerance.
  m = AssociateTimestamps({1.0, 2.0}, {1.9, 1.95}, 1.0);
  REQUIRE(m.size() == 2);
  CHECK(m[0].first == 0);
  CHECK(m[0].second == 0);
  CHECK(m[1].first == 1);
  CHECK(m[1].second == 1);
  m = AssociateTimestamps({1.0, 2.0}, {1.9, 1.95}, 0.5);
  REQUIRE(m.size() == 1);
  CHECK(m[0].first == 1);
  CHECK(m[0].second == 1);
}

TEST_CASE("Association: strict tolerance, offset, empty and invalid inputs") {
  CHECK(AssociateTimestamps({0.0}, {0.5}, 0.5).empty());  // |dt| < max_dt, like associate.py
  CHECK(AssociateTimestamps({0.0}, {0.5}, 0.5000001).size() == 1);
  const std::vector<Match> m = AssociateTimestamps({10.0, 11.0}, {0.0, 1.0}, 0.01, 10.0);
  REQUIRE(m.size() == 2);
  CHECK(m[1].first == 1);
  CHECK(m[1].second == 1);
  CHECK(m[1].dt_s == 0.0);
  CHECK(AssociateTimestamps({}, {1.0}, 1.0).empty());
  CHECK(AssociateTimestamps({1.0}, {}, 1.0).empty());
  CHECK(AssociateTimestamps({1.0}, {1.0}, 0.0).empty());
  CHECK(AssociateTimestamps({1.0}, {1.0}, std::nan("")).empty());
  CHECK(AssociateTimestamps({1.0}, {1.0}, 1.0, std::nan("")).empty());
}

TEST_CASE("Association equals the all-pairs greedy of associate.py on random stamps") {
  Pcg32 rng(11);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<double> a, b;
    double t = 0.0;
    for (int i = 0; i < 80; ++i) a.push_back(t += 0.001 + 0.05 * rng.Uniform01());
    t = 0.0;
    for (int i = 0; i < 60; ++i) b.push_back(t += 0.001 + 0.07 * rng.Uniform01());
    const double max_dt = 0.005 + 0.05 * rng.Uniform01();
    const std::vector<Match> fast = AssociateTimestamps(a, b, max_dt);
    const std::vector<Match> slow = BruteForce(a, b, max_dt);
    REQUIRE(fast.size() == slow.size());
    for (std::size_t k = 0; k < fast.size(); ++k) {
      CHECK(fast[k].first == slow[k].first);
      CHECK(fast[k].second == slow[k].second);
    }
  }
}
