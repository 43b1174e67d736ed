#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "mono_eval/alignment.h"
#include "rbslam/base/random.h"

using namespace rbslam;
using namespace rbslam::mono_eval;

namespace {

std::vector<Vec3d> RandomPoints(std::uint64_t seed, int n, double extent) {
  Pcg32 rng(seed);
  std::vector<Vec3d> p;
  for (int i = 0; i < n; ++i) {
    p.emplace_back(extent * (2.0 * rng.Uniform01() - 1.0), extent * (2.0 * rng.Uniform01() - 1.0),
                   extent * (2.0 * rng.Uniform01() - 1.0));
  }
  return p;
}

Sim3 KnownSim3(double scale) {
  Sim3 s;
  s.scale = scale;
  s.rotation = So3<double>::FromRollPitchYaw(0.3, -0.7, 2.1).matrix();
  s.translation = Vec3d(1.5, -20.0, 3.25);
  return s;
}

}  // namespace

TEST_CASE("Umeyama recovers a known similarity exactly (Sim(3)) and a rigid motion (SE(3))") {
  const std::vector<Vec3d> x = RandomPoints(3, 25, 5.0);
  for (const double scale : {2.5, 0.013, 1.0}) {
    const Sim3 truth = KnownSim3(scale);
    std::vector<Vec3d> y;
    for (const Vec3d& p : x) y.push_back(truth * p);
    Sim3 s;
    UmeyamaInfo info;
    REQUIRE(Umeyama(x, y, true, &s, &info).ok());
    CHECK(std::fabs(s.scale - scale) < 1e-9 * scale);
    CHECK((s.rotation - truth.rotation).norm() < 1e-9);
    CHECK((s.translation - truth.translation).norm() < 1e-9);
    CHECK(info.rmse_m < 1e-9);
    CHECK(s.rotation.determinant() == doctest::Approx(1.0));
    if (scale == 1.0) {
      Sim3 r;
      REQUIRE(Umeyama(x, y, false, &r).ok());
      CHECK(r.scale == 1.0);
      CHECK((r.rotation - truth.rotation).norm() < 1e-9);
      CHECK((r.translation - truth.translation).norm() < 1e-9);
    }
  }
}

TEST_CASE("Umeyama: coplanar points (rank-2 covariance) and exactly three points") {
  std::vector<Vec3d> x = RandomPoints(5, 12, 3.0);
  for (Vec3d& p : x) p.z() = 0.0;  // planar
  const Sim3 truth = KnownSim3(0.7);
  std::vector<Vec3d> y;
  for (const Vec3d& p : x) y.push_back(truth * p);
  Sim3 s;
  REQUIRE(Umeyama(x, y, true, &s).ok());
  CHECK(std::fabs(s.scale - 0.7) < 1e-9);
  CHECK((s.rotation - truth.rotation).norm() < 1e-9);
  CHECK((s.translation - truth.translation).norm() < 1e-9);
  x.resize(3);
  y.resize(3);
  REQUIRE(Umeyama(x, y, true, &s).ok());
  CHECK((s.rotation - truth.rotation).norm() < 1e-9);
}

TEST_CASE("Umeyama: the reflection fix keeps a proper rotation for mirrored data") {
  const std::vector<Vec3d> x = RandomPoints(9, 30, 2.0);
  std::vector<Vec3d> y;
  for (const Vec3d& p : x) y.emplace_back(p.x(), p.y(), -p.z());  // a mirror, no rotation
  Sim3 s;
  REQUIRE(Umeyama(x, y, false, &s).ok());
  CHECK(s.rotation.determinant() == doctest::Approx(1.0));
  CHECK((s.rotation * s.rotation.transpose() - Mat3d::Identity()).norm() < 1e-12);
  // Without the fix, U V^T would be the mirror diag(1, 1, -1) itself.
  const Mat3d mirror = Vec3d(1.0, 1.0, -1.0).asDiagonal();
  CHECK((s.rotation - mirror).norm() > 0.5);
  CHECK(NearestRotation(mirror).determinant() == doctest::Approx(1.0));
}

TEST_CASE("Umeyama: degenerate inputs are errors and leave the output untouched") {
  Sim3 s;
  s.scale = 42.0;
  std::vector<Vec3d> two = {Vec3d(0, 0, 0), Vec3d(1, 0, 0)};
  CHECK(Umeyama(two, two, true, &s) == Status::InvalidArgument());
  std::vector<Vec3d> line;
  for (int i = 0; i < 6; ++i) line.emplace_back(0.5 * i, 0.25 * i, -1.0 * i);
  CHECK(Umeyama(line, line, true, &s) == Status::Degenerate());
  std::vector<Vec3d> same(5, Vec3d(1.0, 2.0, 3.0));
  CHECK(Umeyama(same, same, true, &s) == Status::Degenerate());
  const std::vector<Vec3d> x = RandomPoints(1, 5, 1.0);
  CHECK(Umeyama(x, line, true, &s) == Status::InvalidArgument());  // sizes differ
  std::vector<Vec3d> y = x;
  y[2].x() = std::nan("");
  CHECK(Umeyama(x, y, true, &s) == Status::InvalidArgument());
  std::vector<Vec3d> target_line(x.size(), Vec3d::Zero());
  for (std::size_t i = 0; i < x.size(); ++i) target_line[i] = Vec3d(1.0 * i, 0, 0);
  CHECK(Umeyama(x, target_line, true, &s) == Status::Degenerate());
  CHECK(s.scale == 42.0);
}

TEST_CASE("AlignTrajectory: a straight line takes the rotation from the orientations") {
  const Sim3 truth = KnownSim3(3.0);
  std::vector<Se3d> gt, est;
  Pcg32 rng(4);
  for (int i = 0; i < 20; ++i) {
    // Estimated camera on a line with varying heading; ground truth = truth applied.
    const Se3d e(So3<double>::FromRollPitchYaw(0.0, 0.0, 0.2 * rng.Uniform01()),
                 Vec3d(0.25 * i, 0.0, 0.0));
    est.push_back(e);
    gt.push_back(truth.Apply(e));
  }
  AlignmentResult r;
  AlignOptions o;
  REQUIRE(AlignTrajectory(gt, est, o, &r).ok());
  CHECK(r.rotation_source == RotationSource::kOrientations);
  CHECK(r.spread_ratio < 1e-9);
  CHECK(std::fabs(r.gt_S_est.scale - 3.0) < 1e-9);
  CHECK((r.gt_S_est.rotation - truth.rotation).norm() < 1e-9);
  CHECK((r.gt_S_est.translation - truth.translation).norm() < 1e-9);
  o.orientation_fallback = false;
  CHECK(AlignTrajectory(gt, est, o, &r) == Status::Degenerate());
  // A spread-out trajectory uses Umeyama; SE(3) keeps the scale at 1.
  gt.clear();
  est.clear();
  for (const Vec3d& p : RandomPoints(8, 10, 4.0)) {
    est.emplace_back(So3<double>(), p);
    gt.push_back(truth.Apply(est.back()));
  }
  o.orientation_fallback = true;
  REQUIRE(AlignTrajectory(gt, est, o, &r).ok());
  CHECK(r.rotation_source == RotationSource::kPositions);
  CHECK(std::fabs(r.gt_S_est.scale - 3.0) < 1e-9);
  o.kind = AlignmentKind::kSe3;
  REQUIRE(AlignTrajectory(gt, est, o, &r).ok());
  CHECK(r.gt_S_est.scale == 1.0);
  // Coincident positions cannot be aligned even with the fallback.
  std::vector<Se3d> still(5, Se3d(So3<double>(), Vec3d(1, 1, 1)));
  CHECK(AlignTrajectory(still, still, o, &r) == Status::Degenerate());
  CHECK(AlignTrajectory(std::vector<Se3d>(2), std::vector<Se3d>(2), o, &r) ==
        Status::InvalidArgument());
}
