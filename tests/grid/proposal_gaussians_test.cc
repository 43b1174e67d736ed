// The Gaussians of the grid proposals (proposal_gaussians.h) and the localisation model of the
// scan-matched look-ahead (internal/grid_localisation_model.h): sample moments against the
// stated std-devs, densities that integrate to 1, and the guided look-ahead weight against the
// plain one on a room map (both estimate p(z_t | x_{t-1})).
#include "rbslam/grid/proposal_gaussians.h"

#include <doctest/doctest.h>

#include <cmath>

#include "rbslam/grid/internal/grid_localisation_model.h"
#include "rbslam/grid/look_ahead.h"
#include "support/alloc_guard.h"
#include "test_room_map.h"

namespace rbslam {
namespace {

#if RBSLAM_BARE_METAL
constexpr int kDraws = 8000;
constexpr int kRuns = 150;
#else
constexpr int kDraws = 40000;
constexpr int kRuns = 400;
#endif

/// Motion noise whose Gaussian has clearly different std-devs per axis for a 0.5 m step
/// (sigma_y = |trans| sigma_rot1 > sigma_x = sigma_trans): a swap of two axes shows.
OdometryNoise AnisotropicNoise() {
  OdometryNoise n;
  n.alpha1 = 0.02f;
  n.alpha2 = 0.04f;
  n.alpha3 = 0.002f;
  n.alpha4 = 0.001f;
  return n;
}

/// Per-axis running moments of (x, y, theta) errors [m, m, rad].
struct Moments {
  double sum[3] = {};
  double sum_sq[3] = {};
  int n = 0;
  void Add(float ex, float ey, float eth) {
    const double e[3] = {static_cast<double>(ex), static_cast<double>(ey),
                         static_cast<double>(eth)};
    for (int a = 0; a < 3; ++a) {
      sum[a] += e[a];
      sum_sq[a] += e[a] * e[a];
    }
    ++n;
  }
  /// Mean 0 and the given std-devs, each within 4 standard errors.
  void CheckZeroMean(const float sigma[3]) const {
    for (int a = 0; a < 3; ++a) {
      CAPTURE(a);
      const double s = static_cast<double>(sigma[a]);
      const double mean = sum[a] / n;
      const double stddev = std::sqrt(sum_sq[a] / n - mean * mean);
      CHECK(std::fabs(mean) < 4.0 * s / std::sqrt(static_cast<double>(n)));
      CHECK(std::fabs(stddev - s) < 4.0 * s / std::sqrt(2.0 * n));
    }
  }
};

/// Midpoint-rule integral of exp(log_density) over the box centre +- half (per axis) with
/// `steps` cells per axis (world axes, theta as given).
template <class LogDensity>
double Integrate3(const float centre[3], const float half[3], int steps, LogDensity log_density) {
  float h[3];
  for (int a = 0; a < 3; ++a) h[a] = 2.0f * half[a] / static_cast<float>(steps);
  double sum = 0.0;
  for (int i = 0; i < steps; ++i) {
    const float x = centre[0] - half[0] + (static_cast<float>(i) + 0.5f) * h[0];
    for (int j = 0; j < steps; ++j) {
      const float y = centre[1] - half[1] + (static_cast<float>(j) + 0.5f) * h[1];
      for (int k = 0; k < steps; ++k) {
        const float th = centre[2] - half[2] + (static_cast<float>(k) + 0.5f) * h[2];
        sum += std::exp(static_cast<double>(log_density(Se2f(x, y, th))));
      }
    }
  }
  return sum * static_cast<double>(h[0]) * static_cast<double>(h[1]) * static_cast<double>(h[2]);
}

/// A grid localisation model with the Gaussian motion model (kScanMatched) over one step.
struct OneStep {
  GridSlamParams params;
  Se2f odometry[1];
  Span<const BeamEndpoint> endpoints[1];
  std::int32_t evaluations = 0;
  OneStep(const Se2f& increment, const OccupancyGrid& map, Span<const BeamEndpoint> beams) {
    params.map = map.geometry();
    params.motion = AnisotropicNoise();
    params.look_ahead.sampling = LookAheadSampling::kScanMatched;
    odometry[0] = increment;
    endpoints[0] = beams;
  }
  internal::GridLocalisationModel Model(const OccupancyGrid& map) {
    return internal::GridLocalisationModel(map, params, odometry, endpoints, &evaluations);
  }
};

TEST_CASE("Motion Gaussian: MotionSigmas per axis; draws in the predicted frame have them") {
  const OdometryNoise noise = AnisotropicNoise();
  const Se2f increment(0.5f, 0.05f, 0.2f);
  float sigma[3];
  MotionSigmas(increment, noise, &sigma[0], &sigma[1], &sigma[2]);
  // The documented form, from the odometry model's own sigmas.
  float s1 = 0.0f;
  float st = 0.0f;
  float s2 = 0.0f;
  OdometrySigmas(DecomposeOdometry(increment), noise, &s1, &st, &s2);
  CHECK(sigma[0] == doctest::Approx(st));
  CHECK(sigma[1] == doctest::Approx(std::fabs(DecomposeOdometry(increment).trans) * s1));
  CHECK(sigma[2] == doctest::Approx(std::sqrt(s1 * s1 + s2 * s2)));
  CHECK(sigma[1] > 1.5f * sigma[0]);  // the fixture discriminates a swap of x and y
  CHECK(sigma[2] > 1.5f * sigma[1]);
  // Draws of the free function and of the localisation model's Sample() (the same Gaussian),
  // heading near pi so that the predicted frame is not the world frame.
  static test::RoomMap room;  // empty map: only the motion model is used
  OneStep step(increment, room.grid, room.endpoints());
  const internal::GridLocalisationModel model = step.Model(room.grid);
  const Se2f prev(1.0f, -2.0f, 2.9f);
  const Se2f predicted = prev * increment;
  for (int source = 0; source < 2; ++source) {
    CAPTURE(source);
    Pcg32 rng(101);
    Moments m;
    {
      test::NoHeapScope guard;
      for (int i = 0; i < kDraws; ++i) {
        const Se2f x = source == 0 ? SampleMotionGaussian(predicted, increment, noise, rng)
                                   : model.Sample(prev, 0, rng);
        const Se2f e = Se2f::Between(predicted, x);
        m.Add(e.x(), e.y(), e.theta());
      }
    }
    m.CheckZeroMean(sigma);
  }
}

/// Distinct std-devs per axis, heading near pi (samples and grids cross the angle wrap).
PoseGaussian TestPoseGaussian() {
  PoseGaussian g;
  g.mean = Se2f(0.3f, -0.2f, 3.1f);
  g.sigma_x = 0.03f;
  g.sigma_y = 0.07f;
  g.sigma_theta = 0.02f;
  return g;
}

TEST_CASE("Pose Gaussian: draws have the mean and per-axis std-devs (world axes)") {
  const PoseGaussian g = TestPoseGaussian();
  const float sigma[3] = {g.sigma_x, g.sigma_y, g.sigma_theta};
  Pcg32 rng(7);
  Moments m;
  {
    test::NoHeapScope guard;
    for (int i = 0; i < kDraws; ++i) {
      const Se2f x = SamplePoseGaussian(g, rng);
      m.Add(x.x() - g.mean.x(), x.y() - g.mean.y(), NormalizeAngle(x.theta() - g.mean.theta()));
    }
  }
  m.CheckZeroMean(sigma);
}

TEST_CASE("Pose Gaussian and mixture guide densities integrate to 1 over (x, y, theta)") {
  const PoseGaussian g = TestPoseGaussian();
  const float centre[3] = {g.mean.x(), g.mean.y(), g.mean.theta()};
  const float half[3] = {6.0f * g.sigma_x, 6.0f * g.sigma_y, 6.0f * g.sigma_theta};
  const double single = Integrate3(centre, half, 24, [&](const Se2f& x) {
    return PoseGaussianLogDensity(g, x);
  });
  CHECK(single == doctest::Approx(1.0).epsilon(0.01));
  // A two-component guide (weights 0.3 / 0.7, means 0.1 m and 0.05 rad apart).
  static test::RoomMap room;
  OneStep step(Se2f(0.5f, 0.0f, 0.0f), room.grid, room.endpoints());
  const internal::GridLocalisationModel model = step.Model(room.grid);
  internal::PoseMixture mix;
  mix.count = 2;
  mix.component[0] = g;
  mix.component[1] = g;
  mix.component[1].mean = Se2f(0.4f, -0.2f, 3.15f);
  mix.component[1].sigma_x = 0.02f;
  mix.weight[0] = 0.3f;
  mix.weight[1] = 0.7f;
  for (int c = 0; c < 2; ++c) mix.log_weight[c] = std::log(mix.weight[c]);
  const float mix_centre[3] = {0.35f, -0.2f, 3.125f};
  const float mix_half[3] = {0.25f, 6.0f * g.sigma_y, 0.15f};
  const double mixture = Integrate3(mix_centre, mix_half, 32, [&](const Se2f& x) {
    return model.GuideLogDensity(mix, x);
  });
  CHECK(mixture == doctest::Approx(1.0).epsilon(0.01));
}

TEST_CASE("Localisation model: the motion density is MotionLogGaussian and integrates to 1") {
  static test::RoomMap room;
  const Se2f increment(0.5f, 0.05f, 0.2f);
  OneStep step(increment, room.grid, room.endpoints());
  const internal::GridLocalisationModel model = step.Model(room.grid);
  const Se2f prev(0.5f, 0.2f, 0.7f);
  const Se2f predicted = prev * increment;
  float sx = 0.0f;
  float sy = 0.0f;
  float sth = 0.0f;
  MotionSigmas(increment, step.params.motion, &sx, &sy, &sth);
  const Se2f off = predicted * Se2f(0.01f, -0.03f, 0.05f);
  CHECK(model.MotionLogDensity(prev, off, 0) ==
        MotionLogGaussian(predicted, off, increment, step.params.motion));
  // World-axis grid around the prediction (rotated by its heading: +-6 of the larger sigma).
  const float centre[3] = {predicted.x(), predicted.y(), predicted.theta()};
  const float half[3] = {6.0f * sy, 6.0f * sy, 6.0f * sth};
#if RBSLAM_BARE_METAL
  constexpr int kSteps = 36;
#else
  constexpr int kSteps = 48;
#endif
  double integral = 0.0;
  {
    test::NoHeapScope guard;
    integral = Integrate3(centre, half, kSteps, [&](const Se2f& x) {
      return model.MotionLogDensity(prev, x, 0);
    });
  }
  CHECK(integral == doctest::Approx(1.0).epsilon(0.01));
}

/// Mean and standard error of exp(log_weight_increment - reference) over runs.
struct WeightMean {
  double sum = 0.0;
  double sum_sq = 0.0;
  int n = 0;
  void Add(float log_w, float reference) {
    const double w = std::exp(static_cast<double>(log_w) - static_cast<double>(reference));
    sum += w;
    sum_sq += w * w;
    ++n;
  }
  [[nodiscard]] double mean() const { return sum / n; }
  [[nodiscard]] double se() const {
    return std::sqrt(std::fmax(sum_sq / n - mean() * mean(), 0.0) / n);
  }
};

LookAheadStorage<Se2f, 50> storage;

TEST_CASE("Guided and plain look-ahead at k = 0 estimate the same p(z_t | x_{t-1}) on a room map") {
  // The robot ends 1.5 sigma_y to the side of the odometry prediction: the plain sampler draws
  // from the motion Gaussian (SampleMotionGaussian), the guided one from the stencil Gaussian
  // around a scan match with the p / q correction (MotionLogDensity, PoseGaussianLogDensity).
  static test::RoomMap room;
  const Se2f prev(2.0f, 1.6f, 0.4f);
  const Se2f increment(0.5f, 0.05f, 0.2f);
  float sx = 0.0f;
  float sy = 0.0f;
  float sth = 0.0f;
  MotionSigmas(increment, AnisotropicNoise(), &sx, &sy, &sth);
  const Se2f truth = prev * increment * Se2f(0.0f, 1.5f * sy, 0.0f);
  ObservationParams obs;
  obs.scale = 0.3f;
  Build(&room, truth, obs);
  REQUIRE(room.beam_count > 100);
  OneStep step(increment, room.grid, room.endpoints());
  step.params.observation = obs;
  step.params.look_ahead.beam_stride = 6;
  const internal::GridLocalisationModel model = step.Model(room.grid);
  // A defensive fraction e bounds p / q by 1 / e: without it the stencil Gaussian (narrower than
  // p(z | x) p(x | prev) along some axis) gives p / q a heavy tail and an unstable standard error.
  constexpr float kMixture = 0.2f;
  Pcg32 rng(2024);
  WeightMean plain;
  WeightMean guided;
  int guided_steps = 0;
  const float reference = model.LogLikelihood(truth, 0);
  {
    test::NoHeapScope guard;
    for (int r = 0; r < kRuns; ++r) {
      const LookAheadResult<Se2f> p =
          SampleLookAhead(model, prev, 0, 50, 0.5f, storage.scratch(), rng);
      plain.Add(p.log_weight_increment, reference);
      const LookAheadResult<Se2f> g =
          SampleLookAheadGuided(model, prev, 0, 50, 0.5f, kMixture, storage.scratch(), rng);
      guided.Add(g.log_weight_increment, reference);
      guided_steps += g.guided_steps;
    }
  }
  CHECK(guided_steps == kRuns);  // every run had a guide (a good match)
  MESSAGE("plain " << plain.mean() << " +- " << plain.se() << ", guided " << guided.mean()
                   << " +- " << guided.se());
  const double se = std::sqrt(plain.se() * plain.se() + guided.se() * guided.se());
  CHECK(std::fabs(plain.mean() - guided.mean()) < 4.0 * se);
  CHECK(guided.se() < plain.se());  // the point of the guide: a less noisy weight
  CHECK(plain.se() < 0.1 * plain.mean());  // a tight comparison
}

TEST_CASE("Mixture guide: starts that reach the same match give one component") {
  // A flat likelihood (scale 0.01) and the robot turned 0.1 rad from the prediction: the
  // motion term pulls the stencil mean ~0.02 rad off the match, twice the matcher's angular
  // step (the de-duplication tolerance). Two of the three starts reach the same match.
  static test::RoomMap room;
  const Se2f prev(2.0f, 1.6f, 0.4f);
  const Se2f increment(0.5f, 0.05f, 0.2f);
  const Se2f predicted = prev * increment;
  PosePrior prior;
  prior.mean = predicted;
  MotionSigmas(increment, AnisotropicNoise(), &prior.sigma_x, &prior.sigma_y, &prior.sigma_theta);
  ObservationParams obs;
  obs.scale = 0.01f;
  Build(&room, predicted * Se2f(0.0f, prior.sigma_y, 0.1f), obs);
  OneStep step(increment, room.grid, room.endpoints());
  step.params.observation = obs;
  step.params.look_ahead.beam_stride = 6;
  step.params.look_ahead.guide_starts = 3;
  step.params.matcher.angular_step = 0.01f;
  // The third start ends in a poor match at the former default acceptance (0.3 of the beams);
  // at today's 0.1 it would be a second, distinct component.
  step.params.matcher.min_score_fraction = 0.3f;
  step.params.smp_sigma_theta = 0.07f;
  const internal::GridLocalisationModel model = step.Model(room.grid);
  internal::PoseMixture mix;
  {
    test::NoHeapScope guard;
    REQUIRE(model.MakeGuide(prev, 0, &mix));
  }
  CHECK(mix.count == 1);
  CHECK(mix.weight[0] == doctest::Approx(1.0f));
  // Fixture: the good matches coincide (within a cell and an angular step), and the component
  // is the stencil Gaussian around the first one, whose mean lies outside that tolerance.
  const float turn = std::fmax(prior.sigma_theta, 2.0f * step.params.matcher.angular_step);
  int good = 0;
  Se2f first;
  for (const float t : {0.0f, -turn, turn}) {
    const ScanMatchResult r = MatchScan(room.grid, predicted * Se2f(0.0f, 0.0f, t),
                                        room.endpoints(), obs, step.params.matcher, &prior);
    if (!r.good) continue;
    if (good++ == 0) first = r.world_T_laser;
    CHECK(std::hypot(r.world_T_laser.x() - first.x(), r.world_T_laser.y() - first.y()) <=
          room.geometry.resolution);
    CHECK(std::fabs(r.world_T_laser.theta() - first.theta()) <= step.params.matcher.angular_step);
  }
  REQUIRE(good >= 2);
  PoseGaussian g;
  StencilGaussian(room.grid, first, predicted, increment, room.endpoints(),
                  step.params.look_ahead.beam_stride, step.params, &g);
  CHECK(mix.component[0].mean.theta() == g.mean.theta());
  CHECK(mix.component[0].sigma_y == g.sigma_y);
  CHECK(std::fabs(g.mean.theta() - first.theta()) > 1.5f * step.params.matcher.angular_step);
}

}  // namespace
}  // namespace rbslam
