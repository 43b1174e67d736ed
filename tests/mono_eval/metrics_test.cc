#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mono_eval/evaluate.h"

using namespace rbslam;
using namespace rbslam::mono_eval;

namespace {

std::string Data(const char* name) { return std::string(RBSLAM_MONO_EVAL_DATA) + "/" + name; }

Se3d At(double x, double y, double z, double yaw = 0.0) {
  return Se3d(So3<double>::FromRollPitchYaw(0.0, 0.0, yaw), Vec3d(x, y, z));
}

// The unit square; the estimate lifts corners 0, 2 by +d and 1, 3 by -d.
void Square(double d, std::vector<Se3d>* gt, std::vector<Se3d>* est) {
  const double xy[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  for (int i = 0; i < 4; ++i) {
    gt->push_back(At(xy[i][0], xy[i][1], 0.0));
    est->push_back(At(xy[i][0], xy[i][1], i % 2 == 0 ? d : -d));
  }
}

}  // namespace

TEST_CASE("ATE by hand: the square with alternating heights, SE(3) and Sim(3)") {
  std::vector<Se3d> gt, est;
  Square(0.5, &gt, &est);
  // SE(3): Sigma_xy = diag(1/4, 1/4, 0) -> R = I, t = 0; errors (0, 0, +-0.5).
  AlignOptions o;
  o.kind = AlignmentKind::kSe3;
  AlignmentResult a;
  REQUIRE(AlignTrajectory(gt, est, o, &a).ok());
  CHECK((a.gt_S_est.rotation - Mat3d::Identity()).norm() < 1e-12);
  CHECK(a.gt_S_est.translation.norm() < 1e-12);
  std::vector<Se3d> aligned;
  for (const Se3d& p : est) aligned.push_back(a.gt_S_est.Apply(p));
  AteStats s;
  REQUIRE(ComputeAte(gt, aligned, &s).ok());
  CHECK(s.count == 4);
  CHECK(s.rmse_m == doctest::Approx(0.5));
  CHECK(s.mean_m == doctest::Approx(0.5));
  CHECK(s.median_m == doctest::Approx(0.5));
  CHECK(s.max_m == doctest::Approx(0.5));
  CHECK(s.path_length_m == doctest::Approx(3.0));
  CHECK(s.rmse_percent == doctest::Approx(100.0 * 0.5 / 3.0));
  CHECK(s.position_sigma_m.x() == doctest::Approx(0.0));
  CHECK(s.position_sigma_m.z() == doctest::Approx(0.5));
  CHECK(s.position_mean_m.norm() < 1e-12);
  CHECK(s.position_rms_m.z() == doctest::Approx(0.5));
  CHECK(s.rotation_rmse_rad == doctest::Approx(0.0));
  // Sim(3): sigma_x^2 = 0.5 + d^2 = 0.75, tr(D) = 0.5 -> s = 2/3; errors (s - 1)(+-1/2, +-1/2)
  // in x, y and s (+-d) in z: RMSE^2 = (1/9)(1/2) + (4/9)(1/4) = 1/6.
  o.kind = AlignmentKind::kSim3;
  REQUIRE(AlignTrajectory(gt, est, o, &a).ok());
  CHECK(a.gt_S_est.scale == doctest::Approx(2.0 / 3.0));
  aligned.clear();
  for (const Se3d& p : est) aligned.push_back(a.gt_S_est.Apply(p));
  REQUIRE(ComputeAte(gt, aligned, &s).ok());
  CHECK(s.rmse_m == doctest::Approx(std::sqrt(1.0 / 6.0)));
  CHECK(s.position_sigma_m.x() == doctest::Approx(1.0 / 6.0));
  CHECK(s.position_sigma_m.z() == doctest::Approx(1.0 / 3.0));
}

TEST_CASE("ATE orientation spread by hand: yaw errors +a, -a, +a, -a and a roll offset") {
  std::vector<Se3d> gt, est;
  const double a = 0.05;
  for (int i = 0; i < 4; ++i) {
    gt.push_back(At(i, 0, 0, 0.3 * i));
    // dR = R_gt^T R_est = Rz(+-a) Rx(0.02): roll 0.02 (constant), yaw +-a.
    est.push_back(Se3d(gt.back().rotation() *
                           So3<double>::FromRollPitchYaw(0.02, 0.0, i % 2 == 0 ? a : -a),
                       gt.back().translation()));
  }
  AteStats s;
  REQUIRE(ComputeAte(gt, est, &s).ok());
  CHECK(s.rmse_m == doctest::Approx(0.0));
  CHECK(s.rpy_mean_rad.x() == doctest::Approx(0.02));
  CHECK(s.rpy_sigma_rad.x() == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(s.rpy_sigma_rad.y() == doctest::Approx(0.0).epsilon(1e-9));
  CHECK(s.rpy_sigma_rad.z() == doctest::Approx(a));
  CHECK(s.rpy_mean_rad.z() == doctest::Approx(0.0));
  CHECK(s.rotation_rmse_rad ==
        doctest::Approx(So3<double>::FromRollPitchYaw(0.02, 0.0, a).Log().norm()));
  CHECK(ComputeAte({}, {}, &s) == Status::InvalidArgument());
}

TEST_CASE("ATE orientation spread in world axes: a heading error of a camera looking sideways") {
  // Level cameras (y = world down) looking along +y; the estimate turned about the world
  // vertical by +-a: in world axes that is yaw, in the camera's axes a turn about its y axis.
  std::vector<Se3d> gt, est;
  Mat3d world_R_camera;
  world_R_camera << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // x = x, y_cam = -z, z_cam = +y
  const So3<double> R = So3<double>::FromMatrix(world_R_camera);
  const double a = 0.03;
  for (int i = 0; i < 6; ++i) {
    gt.push_back(Se3d(R, Vec3d(i, 0, 0)));
    est.push_back(Se3d(So3<double>::FromRollPitchYaw(0.0, 0.0, i % 2 == 0 ? a : -a) * R,
                       Vec3d(i, 0, 0)));
  }
  AteStats s;
  REQUIRE(ComputeAte(gt, est, &s).ok());
  CHECK(s.rpy_world_sigma_rad.z() == doctest::Approx(a));
  CHECK(s.rpy_world_sigma_rad.x() == doctest::Approx(0.0));
  CHECK(s.rpy_world_sigma_rad.y() == doctest::Approx(0.0));
  CHECK(s.rpy_sigma_rad.y() == doctest::Approx(a));  // body: about the camera's y axis
  CHECK(s.rpy_sigma_rad.z() == doctest::Approx(0.0));
  CHECK(s.rpy_sigma_rad.x() == doctest::Approx(0.0));
  CHECK(ComputeAte(gt, {}, &s) == Status::InvalidArgument());
}

TEST_CASE("RPE by hand: one turn of 0.1 rad, frames and seconds") {
  // Ground truth: 1 m steps along x, no rotation. Estimate: same positions, but turned by
  // 0.1 rad (yaw) from pose 1 on.
  std::vector<Se3d> gt, est;
  for (int i = 0; i < 4; ++i) {
    gt.push_back(At(i, 0, 0));
    est.push_back(At(i, 0, 0, i == 0 ? 0.0 : 0.1));
  }
  RpeStats r;
  RpeOptions o;
  REQUIRE(ComputeRpe(gt, est, {}, o, &r).ok());
  // Pair (0,1): E = (Rz(0.1), 0). Pairs (1,2), (2,3): E = (I, Rz(-0.1) e_x - e_x), |.| = 2 sin 0.05.
  const double c = 2.0 * std::sin(0.05);
  CHECK(r.count == 3);
  CHECK(r.trans_rmse_m == doctest::Approx(c * std::sqrt(2.0 / 3.0)));
  CHECK(r.trans_mean_m == doctest::Approx(2.0 * c / 3.0));
  CHECK(r.trans_median_m == doctest::Approx(c));
  CHECK(r.trans_max_m == doctest::Approx(c));
  CHECK(r.rot_mean_rad == doctest::Approx(0.1 / 3.0));
  CHECK(r.rot_rmse_rad == doctest::Approx(0.1 / std::sqrt(3.0)));
  CHECK(r.rot_max_rad == doctest::Approx(0.1));
  o.delta = 2;  // (0,2): (Rz(0.1), 0); (1,3): 2 m turned by 0.1 -> 2 c.
  REQUIRE(ComputeRpe(gt, est, {}, o, &r).ok());
  CHECK(r.count == 2);
  CHECK(r.trans_max_m == doctest::Approx(2.0 * c));
  CHECK(r.trans_median_m == doctest::Approx(c));  // mean of the two middle values 0 and 2c
  CHECK(r.rot_mean_rad == doctest::Approx(0.05));
  o.delta = 4;  // longer than the trajectory: no pairs, not an error
  REQUIRE(ComputeRpe(gt, est, {}, o, &r).ok());
  CHECK(r.count == 0);
  o.delta = 1.5;
  CHECK(ComputeRpe(gt, est, {}, o, &r) == Status::InvalidArgument());
  o.delta = 0.0;
  CHECK(ComputeRpe(gt, est, {}, o, &r) == Status::InvalidArgument());

  // Seconds: times 0, 0.1, 0.2, 0.35, 0.4 and delta 0.2 s pair (0,2), (1,3), (2,4). The
  // estimate drifts in y by c_i = 0, 0, 1, 3, 7, so pair (i, j) has |E| = c_j - c_i = 1, 3, 6.
  gt.clear();
  est.clear();
  const double drift[5] = {0, 0, 1, 3, 7};
  for (int i = 0; i < 5; ++i) {
    gt.push_back(At(i, 0, 0));
    est.push_back(At(i, drift[i], 0));
  }
  const std::vector<double> times = {0.0, 0.1, 0.2, 0.35, 0.4};
  o.delta = 0.2;
  o.unit = DeltaUnit::kSeconds;
  REQUIRE(ComputeRpe(gt, est, times, o, &r).ok());
  CHECK(r.count == 3);
  CHECK(r.trans_mean_m == doctest::Approx(10.0 / 3.0));
  CHECK(r.trans_max_m == doctest::Approx(6.0));
  CHECK(r.trans_median_m == doctest::Approx(3.0));
  CHECK(ComputeRpe(gt, est, {0.0}, o, &r) == Status::InvalidArgument());  // times missing
}

TEST_CASE("RPE after the Sim(3) scale: a scaled estimate has zero RPE once aligned") {
  std::vector<StampedPose> gt, est;
  for (int i = 0; i < 30; ++i) {
    StampedPose g;
    g.timestamp_s = 0.1 * i;
    g.world_T_body = At(std::cos(0.2 * i) * 3, std::sin(0.2 * i) * 3, 0.1 * i, 0.2 * i);
    gt.push_back(g);
    StampedPose e = g;
    e.world_T_body.translation() *= 0.25;  // monocular: the map at a quarter of the scale
    est.push_back(e);
  }
  EvalOptions o;
  EvalResult r;
  std::string error;
  REQUIRE(Evaluate(gt, est, o, &r, &error).ok());
  CHECK(r.alignment.gt_S_est.scale == doctest::Approx(4.0));
  CHECK(r.rpe.count == 29);
  CHECK(r.rpe.trans_rmse_m < 1e-9);
  CHECK(r.ate.rmse_m < 1e-9);
  o.align.kind = AlignmentKind::kSe3;  // unscaled, the relative motions are 4x too short
  REQUIRE(Evaluate(gt, est, o, &r, &error).ok());
  CHECK(r.rpe.trans_rmse_m > 0.1);
}

TEST_CASE("Evaluate: the fixture estimate is a known Sim(3) of the circle; errors") {
  std::vector<StampedPose> gt, est, two;
  std::string error;
  REQUIRE(ReadTumTrajectory(Data("gt_circle.txt").c_str(), &gt, &error).ok());
  REQUIRE(ReadTumTrajectory(Data("est_sim3.txt").c_str(), &est, &error).ok());
  EvalOptions o;
  EvalResult r;
  REQUIRE(Evaluate(gt, est, o, &r, &error).ok());
  CHECK(r.matches.size() == 72);
  CHECK(r.alignment.rotation_source == RotationSource::kPositions);
  CHECK(r.alignment.gt_S_est.scale == doctest::Approx(2.0).epsilon(1e-7));
  const Vec3d rpy = So3<double>::FromMatrix(r.alignment.gt_S_est.rotation).ToRollPitchYaw();
  CHECK(rpy.x() == doctest::Approx(10.0 * M_PI / 180.0).epsilon(1e-7));
  CHECK(rpy.y() == doctest::Approx(-20.0 * M_PI / 180.0).epsilon(1e-7));
  CHECK(rpy.z() == doctest::Approx(30.0 * M_PI / 180.0).epsilon(1e-7));
  CHECK((r.alignment.gt_S_est.translation - Vec3d(1, 2, 3)).norm() < 1e-7);
  CHECK(r.ate.rmse_m < 1e-7);
  CHECK(r.ate.rpy_sigma_rad.norm() < 1e-7);
  CHECK(r.rpe.trans_rmse_m < 1e-7);
  CHECK(r.ate.path_length_m == doctest::Approx(71 * 2 * 7 * std::sin(M_PI / 72)).epsilon(0.01));

  REQUIRE(ReadTumTrajectory(Data("two_poses.txt").c_str(), &two, &error).ok());
  CHECK(Evaluate(gt, two, o, &r, &error) == Status::NotFound());
  CHECK(error.find("too few associated poses: 2") != std::string::npos);
  o.max_dt_s = 0.001;  // tighter than the +-5 ms jitter: only some stamps match
  const Status s = Evaluate(gt, est, o, &r, &error);
  CHECK(r.matches.size() < 72);
  if (s.ok()) CHECK(r.matches.size() >= 3);
  o.max_dt_s = -1.0;
  CHECK(Evaluate(gt, est, o, &r, &error) == Status::InvalidArgument());
}
