// The monocular filter's building blocks against brute force and finite differences.
#include <algorithm>
#include <cmath>

#include <doctest/doctest.h>

#include "rbslam/base/random.h"
#include "rbslam/mono/hypothesis_refinement.h"
#include "rbslam/mono/epipolar_error.h"
#include "rbslam/mono_slam/inverse_depth.h"
#include "rbslam/mono_slam/landmark_table.h"
#include "rbslam/mono_slam/median.h"
#include "rbslam/mono_slam/motion_proposal.h"
#include "rbslam/mono_slam/observation_model.h"
#include "rbslam/mono_slam/scale_estimation.h"
#include "rbslam/mono_slam/triangulation.h"
#include "support/alloc_guard.h"

namespace rbslam::mono_slam {
namespace {

constexpr double kPi = 3.14159265358979323846;

Se3f PoseA() { return Se3f(So3f::FromRollPitchYaw(0.02f, -0.05f, 0.1f), Vec3f(0.1f, -0.2f, 0.3f)); }
Se3f PoseB() { return Se3f(So3f::FromRollPitchYaw(-0.03f, 0.08f, 0.04f), Vec3f(0.9f, -0.1f, 0.5f)); }

TEST_CASE("PredictObservation: Jacobians against finite differences") {
  rbslam::test::NoHeapScope guard;
  const Se3f T = PoseA();
  const Vec3f X(0.7f, 0.4f, 5.0f);
  Vec2f z;
  Mat23f Jp;
  Eigen::Matrix<float, 2, 6> Jx;
  REQUIRE(PredictObservation(T, X, &z, &Jp, &Jx));
  const float h = 1e-3f;
  for (int k = 0; k < 3; ++k) {
    Vec3f d = Vec3f::Zero();
    d(k) = h;
    Vec2f zp;
    Vec2f zm;
    REQUIRE(PredictObservation(T, X + d, &zp));
    REQUIRE(PredictObservation(T, X - d, &zm));
    const Vec2f num = (zp - zm) / (2.0f * h);
    CHECK((num - Jp.col(k)).norm() < 2e-3f * (1.0f + Jp.col(k).norm()));
  }
  for (int k = 0; k < 6; ++k) {
    Vec6f d = Vec6f::Zero();
    d(k) = h;
    Vec2f zp;
    Vec2f zm;
    REQUIRE(PredictObservation(T * Se3f::Exp(d), X, &zp));
    REQUIRE(PredictObservation(T * Se3f::Exp(-d), X, &zm));
    const Vec2f num = (zp - zm) / (2.0f * h);
    CHECK((num - Jx.col(k)).norm() < 2e-3f * (1.0f + Jx.col(k).norm()));
  }
  // Behind the camera: no prediction.
  CHECK_FALSE(PredictObservation(Se3f(), Vec3f(0.0f, 0.0f, -1.0f), &z));
}

TEST_CASE("Eq. 7 weight: N(z; h(m̂), R + J Σ Jᵀ) equals the brute-force integral of N(z; h(m), R) N(m; m̂, Σ)") {
  // A far landmark with a small covariance: h is nearly linear over Σ, so the FastSLAM 1.0
  // Gaussian must match the integral over m on a grid (3-D, ±4σ per axis).
  const Se3f T;  // camera at the origin
  const Vec3f m_hat(0.3f, -0.2f, 4.0f);
  Mat3f Sigma = Mat3f::Zero();
  Sigma(0, 0) = 0.02f * 0.02f;
  Sigma(1, 1) = 0.015f * 0.015f;
  Sigma(2, 2) = 0.2f * 0.2f;
  Sigma(0, 2) = Sigma(2, 0) = 0.5f * 0.02f * 0.2f;
  const float sigma = 0.004f;
  Vec2f z_hat;
  Mat23f J;
  REQUIRE(PredictObservation(T, m_hat, &z_hat, &J));
  const Vec2f z = z_hat + Vec2f(0.003f, -0.002f);
  const Mat2f S = InnovationCovariance(J, Sigma, sigma);
  ObservationNoise noise;
  noise.sigma = sigma;
  noise.outlier_probability = 0.0f;
  noise.log_outlier_density = 0.0f;
  ObservationTerm term;
  REQUIRE(EvaluateObservation(z - z_hat, S, noise, &term));
  const double analytic = std::exp(static_cast<double>(term.log_ratio));
  // Brute force in double, through the eigenvectors of Σ (correlated axes).
  const Eigen::Matrix3d Sd = Sigma.cast<double>();
  const Eigen::Matrix3d L = Sd.llt().matrixL();
  const int kSteps = 40;
  const double span = 4.0;
  const double du = 2.0 * span / kSteps;
  double integral = 0.0;
  for (int a = 0; a < kSteps; ++a) {
    for (int b = 0; b < kSteps; ++b) {
      for (int c = 0; c < kSteps; ++c) {
        const Eigen::Vector3d u(-span + (a + 0.5) * du, -span + (b + 0.5) * du, -span + (c + 0.5) * du);
        const Eigen::Vector3d m = m_hat.cast<double>() + L * u;
        const Eigen::Vector2d zm(m.x() / m.z(), m.y() / m.z());
        const Eigen::Vector2d r = z.cast<double>() - zm;
        const double pz = std::exp(-0.5 * r.squaredNorm() / (sigma * sigma)) / (2.0 * kPi * sigma * sigma);
        const double pu = std::exp(-0.5 * u.squaredNorm()) / std::pow(2.0 * kPi, 1.5);
        integral += pz * pu * du * du * du;
      }
    }
  }
  MESSAGE("Eq. 7 analytic " << analytic << " vs brute force " << integral);
  CHECK(analytic == doctest::Approx(integral).epsilon(0.03));
}

TEST_CASE("EvaluateObservation: the outlier mixture bounds the penalty and is 0 for u-level evidence") {
  ObservationNoise noise;
  noise.sigma = 0.002f;
  noise.outlier_probability = 0.2f;
  noise.log_outlier_density = std::log(1.0f / 0.85f);
  Mat2f S = Mat2f::Identity() * 0.002f * 0.002f;
  ObservationTerm near;
  ObservationTerm far;
  REQUIRE(EvaluateObservation(Vec2f(0.0f, 0.0f), S, noise, &near));
  REQUIRE(EvaluateObservation(Vec2f(0.5f, 0.5f), S, noise, &far));
  CHECK(near.log_ratio > 5.0f);                                   // strong evidence
  CHECK(far.log_ratio == doctest::Approx(std::log(0.2f)).epsilon(1e-4));  // only the outlier term
  CHECK(far.mahalanobis2 > 1e4f);
  CHECK_FALSE(EvaluateObservation(Vec2f::Zero(), Mat2f::Zero(), noise, &near));
}

TEST_CASE("TriangulateTwoView: exact on noise-free data; Σ_m against finite differences") {
  rbslam::test::NoHeapScope guard;
  const Se3f A = PoseA();
  const Se3f B = PoseB();
  const Vec3f X(0.4f, 0.3f, 6.0f);
  const Vec3f qa = (A.Inverse() * X).normalized();
  const Vec3f qb = (B.Inverse() * X).normalized();
  TriangulationParams tp;
  tp.sigma = 0.002f;
  Triangulation tri;
  REQUIRE(TriangulateTwoView(A, qa, B, qb, tp, &tri).ok());
  CHECK((tri.world_p - X).norm() < 1e-4f * X.norm());
  CHECK(tri.rms_error < 1e-5f);
  // Σ_m = σ² (Jᵀ J)⁻¹ with J the 4x3 Jacobian of both projections, by central differences.
  Eigen::Matrix<float, 4, 3> J;
  const float h = 1e-3f;
  for (int k = 0; k < 3; ++k) {
    Vec3f d = Vec3f::Zero();
    d(k) = h;
    Vec2f ap, am, bp, bm;
    REQUIRE(PredictObservation(A, X + d, &ap));
    REQUIRE(PredictObservation(A, X - d, &am));
    REQUIRE(PredictObservation(B, X + d, &bp));
    REQUIRE(PredictObservation(B, X - d, &bm));
    J.block<2, 1>(0, k) = (ap - am) / (2.0f * h);
    J.block<2, 1>(2, k) = (bp - bm) / (2.0f * h);
  }
  const Mat3f expected = tp.sigma * tp.sigma * (J.transpose() * J).inverse();
  CHECK((tri.covariance - expected).norm() < 0.02f * expected.norm());
  // Parallax too small → Degenerate; behind → NotFound; NaN → InvalidArgument.
  tp.min_parallax_rad = 0.5f;
  CHECK(TriangulateTwoView(A, qa, B, qb, tp, &tri) == Status::Degenerate());
  tp.min_parallax_rad = 0.0001f;
  const Vec3f qb_bad = (B.Inverse() * Vec3f(40.0f, -3.0f, -2.0f)).normalized();
  CHECK_FALSE(TriangulateTwoView(A, qa, B, qb_bad, tp, &tri).ok());
  CHECK(TriangulateTwoView(A, Vec3f(NAN, 0.0f, 1.0f), B, qb, tp, &tri) == Status::InvalidArgument());
  // The covariance selection: more parallax, smaller trace.
  const Se3f C = Se3f(So3f(), Vec3f(3.0f, 0.0f, 0.0f));
  Triangulation wide;
  REQUIRE(TriangulateTwoView(A, qa, C, (C.Inverse() * X).normalized(), tp, &wide).ok());
  CHECK(SmallerCovariance(wide.covariance, tri.covariance));
  CHECK_FALSE(SmallerCovariance(tri.covariance, wide.covariance));
}

TEST_CASE("EstimateScale: recovers a known scale, robust to outliers") {
  Pcg32 rng(11);
  const Se3f world_T_c1 = PoseA();
  const So3f R = So3f::FromRollPitchYaw(0.01f, 0.03f, -0.02f);
  const Vec3f t = Vec3f(1.0f, 0.1f, 0.2f).normalized();
  const float s_true = 0.37f;
  const Se3f world_T_c2 = world_T_c1 * Se3f(R, s_true * t);
  MapObservation obs[40];
  for (int k = 0; k < 40; ++k) {
    const Vec3f p_c1(rng.Uniform(-2.0f, 2.0f), rng.Uniform(-1.5f, 1.5f), rng.Uniform(4.0f, 9.0f));
    obs[k].world_p = world_T_c1 * p_c1;
    obs[k].covariance.v[0] = obs[k].covariance.v[3] = obs[k].covariance.v[5] = 1e-6f;
    REQUIRE(PredictObservation(world_T_c2, obs[k].world_p, &obs[k].z));
    if (k % 5 == 0) obs[k].z += Vec2f(0.05f, -0.04f);  // 20 % outliers
  }
  float scratch[40];
  ScaleParams sp;
  sp.sigma = 0.002f;
  ScaleEstimate est;
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(EstimateScale(world_T_c1, R, t, Span<const MapObservation>(obs), sp, Span<float>(scratch), &est).ok());
  }
  CHECK(est.scale == doctest::Approx(s_true).epsilon(1e-3));
  CHECK(est.inliers == 32);
  CHECK(est.variance > 0.0f);
  CHECK(std::sqrt(est.variance) < 0.01f);
  // Too few landmarks, zero direction, small scratch.
  CHECK(EstimateScale(world_T_c1, R, t, Span<const MapObservation>(obs, 2), sp, Span<float>(scratch), &est) ==
        Status::NotFound());
  CHECK(EstimateScale(world_T_c1, R, Vec3f::Zero(), Span<const MapObservation>(obs), sp, Span<float>(scratch), &est) ==
        Status::InvalidArgument());
  CHECK(EstimateScale(world_T_c1, R, t, Span<const MapObservation>(obs), sp, Span<float>(scratch, 3), &est) ==
        Status::InvalidArgument());
}

mono::MotionHypothesis TestHypothesis() {
  mono::MotionHypothesis h;
  h.camera1_R_camera2 = So3f::FromRollPitchYaw(0.02f, 0.05f, -0.01f);
  h.camera1_t_camera2 = Vec3f(0.9f, 0.1f, 0.3f).normalized();
  Eigen::Matrix<float, 5, 5> A;
  A << 3, 1, 0, 0.5f, 0, 1, 2, 0.3f, 0, 0, 0, 0.3f, 1, 0, 0.2f, 0.5f, 0, 0, 4, 1, 0, 0, 0.2f, 1, 2;
  h.covariance = 1e-5f * (A * A.transpose());
  h.flags = mono::kHypothesisRefined;
  return h;
}

TEST_CASE("SampleRelativeMotion: the draws have the hypothesis' mean and covariance") {
  const mono::MotionHypothesis h = TestHypothesis();
  Pcg32 rng(5);
  const Eigen::Matrix<float, 3, 2> B = mono::TangentBasis(h.camera1_t_camera2);
  const int kDraws = 20000;
  Eigen::Matrix<double, 5, 1> mean = Eigen::Matrix<double, 5, 1>::Zero();
  Eigen::Matrix<double, 5, 5> second = Eigen::Matrix<double, 5, 5>::Zero();
  for (int k = 0; k < kDraws; ++k) {
    So3f R;
    Vec3f t;
    REQUIRE(SampleRelativeMotion(h, 1.0f, rng, &R, &t));
    Eigen::Matrix<double, 5, 1> x;
    x.head<3>() = (h.camera1_R_camera2.Inverse() * R).Log().cast<double>();
    // t = normalize(t̂ + B dτ) → dτ ≈ Bᵀ t / (t̂ · t).
    x.tail<2>() = (B.transpose() * t / h.camera1_t_camera2.dot(t)).cast<double>();
    mean += x;
    second += x * x.transpose();
  }
  mean /= kDraws;
  const Eigen::Matrix<double, 5, 5> cov = second / kDraws - mean * mean.transpose();
  const Eigen::Matrix<double, 5, 5> expected = h.covariance.cast<double>();
  CHECK(mean.norm() < 0.05 * std::sqrt(expected.trace()));
  CHECK((cov - expected).norm() < 0.05 * expected.norm());
}

TEST_CASE("RelativePoseCovariance: Σ_x = J Σ Jᵀ with J against finite differences of (R Exp(dθ), s normalize(t + B dτ) + ds t)") {
  const mono::MotionHypothesis h = TestHypothesis();
  const float s = 0.6f;
  const float var_s = 0.01f;
  const Mat6f sigma_x = RelativePoseCovariance(h, s, var_s);
  const Se3f mean(h.camera1_R_camera2, s * h.camera1_t_camera2);
  const Eigen::Matrix<float, 3, 2> B = mono::TangentBasis(h.camera1_t_camera2);
  Mat6f J;  // ∂ Log(mean⁻¹ T(u)) / ∂u, u = [dθ, dτ, ds]
  const float eps = 1e-3f;
  for (int k = 0; k < 6; ++k) {
    Vec6f u = Vec6f::Zero();
    u(k) = eps;
    auto make = [&](const Vec6f& v) {
      const So3f R = h.camera1_R_camera2 * So3f::Exp(v.head<3>());
      const Vec3f t = (s + v(5)) * (h.camera1_t_camera2 + B * v.segment<2>(3)).normalized();
      return (mean.Inverse() * Se3f(R, t)).Log();
    };
    J.col(k) = (make(u) - make(-u)) / (2.0f * eps);
  }
  Mat6f sigma_in = Mat6f::Zero();
  sigma_in.topLeftCorner<5, 5>() = h.covariance;
  sigma_in(5, 5) = var_s;
  const Mat6f expected = J * sigma_in * J.transpose();
  CHECK((sigma_x - expected).norm() < 0.02f * expected.norm());
}

TEST_CASE("Hypothesis covariance Σ_x = σ²(JᵀJ)⁻¹ of the Sampson residuals, J by finite differences") {
  // The search's 5x5 covariance (what the mixture components use) against a numerical one.
  Pcg32 rng(9);
  const So3f R = So3f::FromRollPitchYaw(0.03f, -0.02f, 0.05f);
  const Vec3f t = Vec3f(0.8f, 0.2f, 0.4f).normalized();
  float q1[3][40], q2[3][40];
  for (int k = 0; k < 40; ++k) {
    const Vec3f X2(rng.Uniform(-2.0f, 2.0f), rng.Uniform(-1.5f, 1.5f), rng.Uniform(3.0f, 8.0f));
    const Vec3f a = (R * X2 + t).normalized();
    const Vec3f b = X2.normalized();
    for (int c = 0; c < 3; ++c) {
      q1[c][k] = a(c);
      q2[c][k] = b(c);
    }
  }
  mono::BearingSet set;
  for (int c = 0; c < 3; ++c) {
    set.q1[c] = q1[c];
    set.q2[c] = q2[c];
  }
  set.count = 40;
  const float sigma = 0.0017f;
  mono::RefinedMotion rm;
  REQUIRE(mono::RefineMotion(set, (std::uint64_t{1} << 40) - 1u, R, t, 10, sigma, &rm).ok());
  const Eigen::Matrix<float, 3, 2> B = mono::TangentBasis(rm.camera1_t_camera2);
  Eigen::Matrix<double, 40, 5> J;
  const float eps = 1e-3f;
  for (int d = 0; d < 5; ++d) {
    Eigen::Matrix<float, 5, 1> u = Eigen::Matrix<float, 5, 1>::Zero();
    u(d) = eps;
    for (int k = 0; k < 40; ++k) {
      auto r = [&](const Eigen::Matrix<float, 5, 1>& v) {
        const Mat3f Rv = (rm.camera1_R_camera2 * So3f::Exp(v.head<3>())).matrix();
        const Vec3f tv = (rm.camera1_t_camera2 + B * v.tail<2>()).normalized();
        return mono::SampsonError(Rv, tv, set.Q1(k), set.Q2(k));
      };
      J(k, d) = (static_cast<double>(r(u)) - static_cast<double>(r(-u))) / (2.0 * eps);
    }
  }
  const Eigen::Matrix<double, 5, 5> numeric = (sigma * sigma) * (J.transpose() * J).inverse();
  const Eigen::Matrix<double, 5, 5> ours = rm.covariance.cast<double>();
  MESSAGE("search covariance sd (deg) " << (ours.diagonal().cwiseSqrt() * 57.3).transpose()
          << " numeric " << (numeric.diagonal().cwiseSqrt() * 57.3).transpose());
  CHECK((ours - numeric).norm() < 0.1 * numeric.norm());
}

TEST_CASE("Inverse depth: EKF converges to the point from noise-free views; ρ stays positive") {
  rbslam::test::NoHeapScope guard;
  const Se3f anchor = PoseA();
  const Vec3f X = anchor * Vec3f(0.3f, -0.2f, 6.0f);
  InverseDepthPrior prior;
  prior.rho = 0.5f;
  prior.rho_sigma = 0.5f;
  prior.sigma = 0.002f;
  Vec3f m;
  Mat3f P;
  REQUIRE(InitInverseDepth((anchor.Inverse() * X).normalized(), prior, &m, &P));
  for (int k = 1; k <= 10; ++k) {
    const Se3f cam = anchor * Se3f(So3f(), Vec3f(0.2f * static_cast<float>(k), 0.0f, 0.0f));
    Vec2f z;
    REQUIRE(PredictObservation(cam, X, &z));
    REQUIRE(UpdateInverseDepth(anchor, cam, z, prior.sigma, 1e-6f, &m, &P).ok());
    CHECK(m.z() > 0.0f);
  }
  Vec3f p;
  Mat3f Pw;
  REQUIRE(InverseDepthToWorld(anchor, m, P, &p, &Pw));
  CHECK((p - X).norm() < 0.05f);
  CHECK(std::sqrt(P(2, 2)) < 0.2f * m.z());
  // Jacobian of the prediction against finite differences.
  const Se3f cam = anchor * Se3f(So3f::FromRollPitchYaw(0.0f, 0.02f, 0.0f), Vec3f(1.0f, 0.1f, 0.0f));
  Vec2f z0;
  Mat23f J;
  REQUIRE(PredictInverseDepth(anchor, m, cam, &z0, &J));
  for (int k = 0; k < 3; ++k) {
    Vec3f d = Vec3f::Zero();
    d(k) = 1e-3f;
    Vec2f zp, zm;
    REQUIRE(PredictInverseDepth(anchor, m + d, cam, &zp, nullptr));
    REQUIRE(PredictInverseDepth(anchor, m - d, cam, &zm, nullptr));
    CHECK(((zp - zm) / 2e-3f - J.col(k)).norm() < 1e-2f * (1.0f + J.col(k).norm()));
  }
}

TEST_CASE("LandmarkTable: sorted insert, find, remove") {
  LandmarkRef entries[4];
  std::int32_t n = 0;
  const Span<LandmarkRef> t(entries);
  LandmarkRef r;
  for (std::uint32_t id : {30u, 10u, 20u}) {
    r.track_id = id;
    r.id = static_cast<std::uint16_t>(id);
    CHECK(InsertLandmark(t, &n, r));
  }
  CHECK_FALSE(InsertLandmark(t, &n, r));  // 20 again
  CHECK(n == 3);
  CHECK(entries[0].track_id == 10u);
  CHECK(entries[2].track_id == 30u);
  CHECK(FindLandmark(t, n, 20u) == 1);
  CHECK(FindLandmark(t, n, 25u) == -1);
  r.track_id = 40u;
  CHECK(InsertLandmark(t, &n, r));
  r.track_id = 50u;
  CHECK_FALSE(InsertLandmark(t, &n, r));  // full
  RemoveLandmarkAt(t, &n, 0);
  CHECK(n == 3);
  CHECK(FindLandmark(t, n, 10u) == -1);
  CHECK(FindLandmark(t, n, 40u) == 2);
}

}  // namespace
}  // namespace rbslam::mono_slam

namespace rbslam::mono_slam {
namespace {

TEST_CASE("MedianInPlace: equals the middle of the sorted array (duplicates, sorted, reversed)") {
  Pcg32 rng(11);
  float v[200];
  float sorted[200];
  int checked = 0;
  for (int n = 1; n <= 200; ++n) {
    for (int pattern = 0; pattern < 4; ++pattern) {
      for (int i = 0; i < n; ++i) {
        const float x = pattern == 0   ? rng.Uniform(-5.0f, 5.0f)
                        : pattern == 1 ? static_cast<float>(static_cast<int>(rng.Uniform(0.0f, 4.0f)))
                        : pattern == 2 ? static_cast<float>(i)
                                       : static_cast<float>(n - i);
        v[i] = x;
        sorted[i] = x;
      }
      std::sort(sorted, sorted + n);
      const float expect = n % 2 == 1 ? sorted[n / 2] : 0.5f * (sorted[n / 2 - 1] + sorted[n / 2]);
      const float got = MedianInPlace(v, n);
      if (got != expect) {
        FAIL("n " << n << " pattern " << pattern << ": " << got << " != " << expect);
      }
      // A permutation of the input.
      std::sort(v, v + n);
      for (int i = 0; i < n; ++i) {
        if (v[i] != sorted[i]) FAIL("not a permutation at n " << n);
      }
      ++checked;
    }
  }
  CHECK(checked == 800);
}

}  // namespace
}  // namespace rbslam::mono_slam
