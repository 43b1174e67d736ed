// The look-ahead proposal on a hidden Markov model whose posteriors are computed exactly
// (forward-backward): a robot on a ring of 10 cells, each cell showing one of three colours.
#include "rbslam/grid/look_ahead.h"

#include <doctest/doctest.h>

#include <cmath>

#include "support/alloc_guard.h"

namespace rbslam {
namespace {

constexpr int kCells = 10;
constexpr int kColour[kCells] = {0, 1, 0, 2, 1, 0, 0, 2, 1, 1};
constexpr int kMaxSteps = 12;

double Motion(int from, int to) {  // p(x_t = to | x_{t-1} = from)
  const int d = ((to - from) % kCells + kCells) % kCells;
  return d == 1 ? 0.6 : (d == 0 || d == 2) ? 0.2 : 0.0;
}
double Observation(int z, int x) { return kColour[x] == z ? 0.8 : 0.1; }

struct RingModel {
  using State = int;
  const int* z;  ///< z[step]: observations from time t on.
  int Sample(const int& prev, int /*step*/, Pcg32& rng) const {
    const float u = rng.Uniform01();
    const int d = u < 0.6f ? 1 : (u < 0.8f ? 0 : 2);
    return (prev + d) % kCells;
  }
  float LogLikelihood(const int& x, int step) const {
    // log 0.8 and log 0.1 as float constants (no double log on a single-precision FPU).
    return kColour[x] == z[step] ? -0.22314355f : -2.3025851f;
  }
};

/// The ring with a guided proposal (SampleLookAheadGuided): the guide of a step is a discrete
/// distribution over all cells, g(x) ~ p(z | x) * (4 near anchor + 1, else 1), a data-driven
/// proposal that also covers cells the motion model cannot reach from some particles. At
/// `no_guide_step` MakeGuide fails (the sampler must fall back to the motion model).
struct GuidedRingModel : RingModel {
  struct Guide {
    float p[kCells];      ///< Normalised probabilities.
    float log_p[kCells];
  };
  int no_guide_step = -1;
  mutable int guides_made = 0;
  bool MakeGuide(const int& anchor, int step, Guide* g) const {
    if (step == no_guide_step) return false;
    ++guides_made;
    float sum = 0.0f;
    for (int x = 0; x < kCells; ++x) {
      const int d = ((x - anchor - 1) % kCells + kCells) % kCells;
      const bool near = d <= 2 || d >= kCells - 2;
      g->p[x] = (kColour[x] == z[step] ? 0.8f : 0.1f) * (near ? 4.0f : 1.0f);
      sum += g->p[x];
    }
    for (int x = 0; x < kCells; ++x) {
      g->p[x] /= sum;
      g->log_p[x] = std::log(g->p[x]);
    }
    return true;
  }
  int SampleGuide(const Guide& g, Pcg32& rng) const {
    const float u = rng.Uniform01();
    float c = 0.0f;
    for (int x = 0; x < kCells - 1; ++x) {
      c += g.p[x];
      if (u < c) return x;
    }
    return kCells - 1;
  }
  float GuideLogDensity(const Guide& g, const int& x) const { return g.log_p[x]; }
  float MotionLogDensity(const int& prev, const int& x, int /*step*/) const {
    const int d = ((x - prev) % kCells + kCells) % kCells;
    return d == 1 ? -0.51082562f : (d == 0 || d == 2) ? -1.6094379f : -1e30f;  // log 0.6, 0.2
  }
};

/// beta[x] = p(z[1..k] | x_t = x) (backward recursion).
void Backward(const int* z, int k, double* beta) {
  for (int x = 0; x < kCells; ++x) beta[x] = 1.0;
  for (int j = k; j >= 1; --j) {
    double next[kCells];
    for (int x = 0; x < kCells; ++x) {
      next[x] = 0.0;
      for (int y = 0; y < kCells; ++y) next[x] += Motion(x, y) * Observation(z[j], y) * beta[y];
    }
    for (int x = 0; x < kCells; ++x) beta[x] = next[x];
  }
}

/// Exact look-ahead proposal p(x_t | x_{t-1} = start, z[0..k]) and evidence Z_k.
double ExactProposal(int start, const int* z, int k, double* out) {
  double beta[kCells];
  Backward(z, k, beta);
  double sum = 0.0;
  for (int x = 0; x < kCells; ++x) {
    out[x] = Motion(start, x) * Observation(z[0], x) * beta[x];
    sum += out[x];
  }
  for (int x = 0; x < kCells; ++x) out[x] /= sum;
  return sum;
}

LookAheadStorage<int, 100> storage;

#if RBSLAM_BARE_METAL
constexpr int kRuns = 1000;
#else
constexpr int kRuns = 4000;
#endif
constexpr int kMapping = 600;

TEST_CASE("LP with k = 0 is the one-step localisation proposal with weight p(z_t | x_{t-1})") {
  const int z[] = {2};
  const RingModel model{z};
  Pcg32 rng(11);
  double exact[kCells];
  const double evidence = ExactProposal(2, z, 0, exact);  // p(z_t | x_{t-1} = 2)
  double hist[kCells] = {};
  double mean_weight = 0.0;
  double mean_weight_sq = 0.0;
  {
    test::NoHeapScope guard;
    for (int r = 0; r < kRuns; ++r) {
      const LookAheadResult<int> res = SampleLookAhead(model, 2, 0, 50, 0.5f, storage.scratch(), rng);
      hist[res.sample] += 1.0 / kRuns;
      const double w = std::exp(static_cast<double>(res.log_weight_increment));
      mean_weight += w / kRuns;
      mean_weight_sq += w * w / kRuns;
      CHECK(res.log_evidence == res.log_weight_increment);  // k = 0: one factor only
      CHECK(res.resamplings == 0);
    }
  }
  // Only cells 2, 3, 4 are reachable; cell 3 (colour 2) dominates.
  for (int x = 0; x < kCells; ++x) {
    const double se = std::sqrt(exact[x] * (1.0 - exact[x]) / kRuns);
    CHECK(std::fabs(hist[x] - exact[x]) < 4.0 * se + 0.01);
  }
  CHECK(exact[3] > 0.8);
  const double se_w = std::sqrt((mean_weight_sq - mean_weight * mean_weight) / kRuns);
  CHECK(std::fabs(mean_weight - evidence) < 4.0 * se_w + 1e-6);
}

// k-step draws: the histogram `hist` of the drawn x_t matches the exact look-ahead posterior
// `exact`, differs from the one-step posterior `one_step` (so the check discriminates), and the
// mean of Z_k estimates the exact evidence.
void CheckLookAheadDraws(const double* hist, const double* exact, const double* one_step,
                         double mean_z, double evidence) {
  double max_diff_exact = 0.0;
  double max_diff_one_step = 0.0;
  for (int x = 0; x < kCells; ++x) {
    max_diff_exact = std::fmax(max_diff_exact, std::fabs(hist[x] - exact[x]));
    max_diff_one_step = std::fmax(max_diff_one_step, std::fabs(hist[x] - one_step[x]));
  }
  CHECK(max_diff_exact < 0.04);
  CHECK(max_diff_one_step > 0.1);
  CHECK(mean_z == doctest::Approx(evidence).epsilon(0.05));
}

// kRuns k = 3 draws from cell 2 with the observations z = (1, 0, 0, 2) by `sample(rng)`, under
// the no-heap guard, checked by CheckLookAheadDraws; `tally(res)` sees every result.
template <class Sample, class Tally>
void CheckK3Draws(std::uint64_t seed, Sample sample, Tally tally) {
  static const int z[] = {1, 0, 0, 2};
  Pcg32 rng(seed);
  double exact[kCells];
  const double evidence = ExactProposal(2, z, 3, exact);
  double one_step[kCells];
  ExactProposal(2, z, 0, one_step);
  double hist[kCells] = {};
  double mean_z = 0.0;
  {
    test::NoHeapScope guard;
    for (int r = 0; r < kRuns; ++r) {
      const LookAheadResult<int> res = sample(z, rng);
      hist[res.sample] += 1.0 / kRuns;
      mean_z += std::exp(static_cast<double>(res.log_evidence)) / kRuns;
      tally(res);
    }
  }
  CHECK(test::AllocationsWhileArmed() == 0);
  CheckLookAheadDraws(hist, exact, one_step, mean_z, evidence);
}

TEST_CASE("LP with k = 3 draws from the exact look-ahead posterior; Z_k is unbiased") {
  // From cell 2 the reachable cells are 2 (colour 0), 3 (colour 2), 4 (colour 1): z_t = 1 alone
  // prefers 4, the future scans (0, 0, 2) shift mass to cells whose successors fit them.
  int resamplings = 0;
  CheckK3Draws(
      5,
      [](const int* z, Pcg32& rng) {
        const RingModel model{z};
        return SampleLookAhead(model, 2, 3, 100, 0.5f, storage.scratch(), rng);
      },
      [&resamplings](const LookAheadResult<int>& res) { resamplings += res.resamplings; });
  // The localisation filter resampled along the way, so the back-propagation through the
  // ancestry (Eq. 9) was exercised, not just per-particle weights.
  CHECK(resamplings > kRuns / 2);
}

// Observations z_1..z_T; start known (cell 0). Mapping particles step t = 1..T-k with
// `step(z + t, k, state, rng)` (an LP draw and its Eq. 10 weight); at t = T-k they must represent
// p(x_t | z_{1:T}), which differs from the filtered p(x_t | z_{1:t}) (so the check discriminates).
template <class Step>
void CheckRingFilterMatchesSmoothed(std::uint64_t seed, const Step& step) {
  constexpr int kT = 9;
  constexpr int kK = 3;
  const int z[kT + 1] = {-1, 1, 0, 0, 2, 1, 1, 0, 2, 1};  // z[0] unused
  static int state[kMapping];
  static double log_w[kMapping];
  Pcg32 rng(seed);
  for (int i = 0; i < kMapping; ++i) {
    state[i] = 0;
    log_w[i] = 0.0;
  }
  constexpr int kLast = kT - kK;
  {
    test::NoHeapScope guard;
    for (int t = 1; t <= kLast; ++t) {
      for (int i = 0; i < kMapping; ++i) {
        const LookAheadResult<int> res = step(z + t, kK, state[i], rng);
        state[i] = res.sample;
        log_w[i] += static_cast<double>(res.log_weight_increment);
      }
    }
  }
  double max_log = log_w[0];
  for (int i = 1; i < kMapping; ++i) max_log = std::fmax(max_log, log_w[i]);
  double hist[kCells] = {};
  double sum = 0.0;
  double sum_sq = 0.0;
  for (int i = 0; i < kMapping; ++i) {
    const double w = std::exp(log_w[i] - max_log);
    hist[state[i]] += w;
    sum += w;
    sum_sq += w * w;
  }
  for (double& h : hist) h /= sum;
  const double ess = sum * sum / sum_sq;
  CHECK(ess > 0.3 * kMapping);
  // Exact forward-backward: alpha_t over x_t given z_1..z_t, beta_t from z_{t+1..T}.
  double alpha[kCells] = {};
  alpha[0] = 1.0;
  for (int t = 1; t <= kLast; ++t) {
    double next[kCells];
    double norm = 0.0;
    for (int y = 0; y < kCells; ++y) {
      next[y] = 0.0;
      for (int x = 0; x < kCells; ++x) next[y] += alpha[x] * Motion(x, y);
      next[y] *= Observation(z[t], y);
      norm += next[y];
    }
    for (int y = 0; y < kCells; ++y) alpha[y] = next[y] / norm;
  }
  double beta[kCells];
  Backward(z + kLast, kK, beta);
  double smoothed[kCells];
  double norm = 0.0;
  for (int x = 0; x < kCells; ++x) {
    smoothed[x] = alpha[x] * beta[x];
    norm += smoothed[x];
  }
  double max_diff = 0.0;
  double max_diff_filtered = 0.0;
  for (int x = 0; x < kCells; ++x) {
    smoothed[x] /= norm;
    max_diff = std::fmax(max_diff, std::fabs(hist[x] - smoothed[x]));
    max_diff_filtered = std::fmax(max_diff_filtered, std::fabs(smoothed[x] - alpha[x]));
  }
  // Tolerance: ~4 standard errors of a weighted histogram with this ESS.
  const double tol = 4.0 * std::sqrt(0.25 / ess);
  CHECK(max_diff < tol);
  CHECK(max_diff_filtered > tol);  // filtered and smoothed differ: the test discriminates
}

TEST_CASE("LP filter on the ring: weighted particles match the exact smoothed posterior") {
  CheckRingFilterMatchesSmoothed(3, [](const int* z, int k, int x, Pcg32& rng) {
    const RingModel model{z};
    return SampleLookAhead(model, x, k, 100, 0.5f, storage.scratch(), rng);
  });
}

TEST_CASE("Guided LP with k = 0: the one-step localisation proposal and an unbiased weight") {
  // The guide puts mass on cells the motion model cannot reach (weight p / q = 0 there) and
  // spreads it differently from the posterior: the p / q correction must undo both.
  const int z[] = {2};
  for (const float mixture : {0.0f, 0.3f}) {
    CAPTURE(mixture);
    GuidedRingModel model;
    model.z = z;
    Pcg32 rng(17);
    double exact[kCells];
    const double evidence = ExactProposal(2, z, 0, exact);
    double hist[kCells] = {};
    double mean_weight = 0.0;
    double mean_weight_sq = 0.0;
    int guided = 0;
    {
      test::NoHeapScope guard;
      for (int r = 0; r < kRuns; ++r) {
        const LookAheadResult<int> res =
            SampleLookAheadGuided(model, 2, 0, 50, 0.5f, mixture, storage.scratch(), rng);
        hist[res.sample] += 1.0 / kRuns;
        const double w = std::exp(static_cast<double>(res.log_weight_increment));
        mean_weight += w / kRuns;
        mean_weight_sq += w * w / kRuns;
        guided += res.guided_steps;
      }
    }
    CHECK(guided == kRuns);
    CHECK(model.guides_made == kRuns);
    for (int x = 0; x < kCells; ++x) {
      const double se = std::sqrt(exact[x] * (1.0 - exact[x]) / kRuns);
      CHECK(std::fabs(hist[x] - exact[x]) < 4.0 * se + 0.01);
    }
    const double se_w = std::sqrt((mean_weight_sq - mean_weight * mean_weight) / kRuns);
    CHECK(std::fabs(mean_weight - evidence) < 4.0 * se_w + 1e-6);
  }
}

TEST_CASE("Guided LP with k = 3 draws from the exact look-ahead posterior; Z_k is unbiased") {
  int guided = 0;
  CheckK3Draws(
      23,
      [](const int* z, Pcg32& rng) {
        GuidedRingModel model;
        model.z = z;
        model.no_guide_step = 2;  // one step falls back to the motion model
        return SampleLookAheadGuided(model, 2, 3, 100, 0.5f, 0.1f, storage.scratch(), rng);
      },
      [&guided](const LookAheadResult<int>& res) { guided += res.guided_steps; });
  CHECK(guided == 3 * kRuns);  // steps 0, 1 and 3
}

TEST_CASE("Guided LP filter on the ring: weighted particles match the exact smoothed posterior") {
  CheckRingFilterMatchesSmoothed(31, [](const int* z, int k, int x, Pcg32& rng) {
    GuidedRingModel model;
    model.z = z;
    return SampleLookAheadGuided(model, x, k, 100, 0.5f, 0.0f, storage.scratch(), rng);
  });
}

TEST_CASE("Ring fixture check: g(x) p(z | x) (the guide without p / q) is far from the posterior") {
  // No library call: checks that the GuidedRingModel guide is a real test of the p / q
  // correction (the guided tests above would miss the exact one-step posterior without it).
  const int z[] = {2};
  GuidedRingModel model;
  model.z = z;
  double exact[kCells];
  ExactProposal(2, z, 0, exact);
  GuidedRingModel::Guide g;
  REQUIRE(model.MakeGuide(2, 0, &g));
  // Uncorrected: weight p(z | x) on guide samples -> proportional to g(x) p(z | x).
  double uncorrected[kCells];
  double sum = 0.0;
  for (int x = 0; x < kCells; ++x) {
    uncorrected[x] = static_cast<double>(g.p[x]) * Observation(z[0], x);
    sum += uncorrected[x];
  }
  double max_diff = 0.0;
  for (int x = 0; x < kCells; ++x) {
    max_diff = std::fmax(max_diff, std::fabs(uncorrected[x] / sum - exact[x]));
  }
  CHECK(max_diff > 0.1);
}

}  // namespace
}  // namespace rbslam
