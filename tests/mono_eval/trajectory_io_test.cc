#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mono_eval/landmark_io.h"
#include "mono_eval/trajectory_io.h"

using namespace rbslam;
using namespace rbslam::mono_eval;

namespace {

std::string Data(const char* name) { return std::string(RBSLAM_MONO_EVAL_DATA) + "/" + name; }
std::string Tmp(const char* name) { return std::string(RBSLAM_MONO_EVAL_TMP) + "/" + name; }

void WriteText(const std::string& path, const char* text) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  REQUIRE(f != nullptr);
  std::fputs(text, f);
  std::fclose(f);
}

}  // namespace

TEST_CASE("TUM reader: the circle fixture") {
  std::vector<StampedPose> poses;
  std::string error;
  REQUIRE(ReadTumTrajectory(Data("gt_circle.txt").c_str(), &poses, &error).ok());
  REQUIRE(poses.size() == 72);
  CHECK(poses[0].timestamp_s == 0.0);
  CHECK(poses[71].timestamp_s == doctest::Approx(7.1));
  CHECK((poses[0].world_T_body.translation() - Vec3d(7.0, 0.0, 0.0)).norm() < 1e-9);
  // The camera looks at the centre: optical axis -x at theta = 0; image y = world down.
  const Mat3d R = poses[0].world_T_body.rotation().matrix();
  CHECK((R.col(2) - Vec3d(-1.0, 0.0, 0.0)).norm() < 1e-8);
  CHECK((R.col(1) - Vec3d(0.0, 0.0, -1.0)).norm() < 1e-8);
}

TEST_CASE("TUM writer and reader round trip; comments, blank lines, tabs and CRLF") {
  std::vector<StampedPose> poses;
  for (int i = 0; i < 10; ++i) {
    StampedPose p;
    p.timestamp_s = 1305031102.175304 + 0.033 * i;
    p.world_T_body = Se3d(So3<double>::FromRollPitchYaw(0.1 * i, -0.2 + 0.03 * i, 3.0 - 0.5 * i),
                          Vec3d(1.5 * i, -2.25, 0.001 * i));
    poses.push_back(p);
  }
  const std::string path = Tmp("roundtrip.txt");
  REQUIRE(WriteTumTrajectory(path.c_str(), poses, "round trip").ok());
  std::vector<StampedPose> back;
  std::string error;
  REQUIRE(ReadTumTrajectory(path.c_str(), &back, &error).ok());
  REQUIRE(back.size() == poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    CHECK(back[i].timestamp_s == doctest::Approx(poses[i].timestamp_s).epsilon(1e-15));
    CHECK(std::fabs(back[i].timestamp_s - poses[i].timestamp_s) < 1e-6);
    CHECK((back[i].world_T_body.translation() - poses[i].world_T_body.translation()).norm() < 1e-8);
    const So3<double> d = back[i].world_T_body.rotation().Inverse() * poses[i].world_T_body.rotation();
    CHECK(d.Log().norm() < 1e-8);
  }
  WriteText(Tmp("formats.txt"),
            "# header\n\n   # indented comment\n1.0\t1 2 3\t0 0 0 1\r\n  2.0 4 5 6 0 0 0.7071067811865476 0.7071067811865476  \n");
  REQUIRE(ReadTumTrajectory(Tmp("formats.txt").c_str(), &back, &error).ok());
  REQUIRE(back.size() == 2);
  CHECK(back[1].world_T_body.translation() == Vec3d(4.0, 5.0, 6.0));
  CHECK(back[1].world_T_body.rotation().ToRollPitchYaw().z() == doctest::Approx(M_PI / 2));
  WriteText(Tmp("empty.txt"), "# nothing\n");
  REQUIRE(ReadTumTrajectory(Tmp("empty.txt").c_str(), &back, &error).ok());
  CHECK(back.empty());
}

TEST_CASE("TUM reader: bad rows give file:line errors and leave the output unchanged") {
  struct Case {
    const char* file;
    Status status;
    const char* message;
  };
  const Case cases[] = {
      {"bad_row.txt", Status::InvalidArgument(), "bad_row.txt:4: expected 8 numbers"},
      {"bad_nan.txt", Status::InvalidArgument(), "bad_nan.txt:3: value 4 is not a finite number"},
      {"bad_text.txt", Status::InvalidArgument(), "bad_text.txt:2: not a number after 8 value(s)"},
      {"bad_quaternion.txt", Status::InvalidArgument(), "bad_quaternion.txt:2: quaternion norm"},
      {"bad_order.txt", Status::InvalidArgument(), "bad_order.txt:3: timestamp -0.003656 is not after"},
      {"no_such_file.txt", Status::Unavailable(), "no_such_file.txt: cannot open"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.file);
    std::vector<StampedPose> poses(1);
    poses[0].timestamp_s = 42.0;
    std::string error;
    CHECK(ReadTumTrajectory(Data(c.file).c_str(), &poses, &error) == c.status);
    CHECK(error.find(c.message) != std::string::npos);
    CAPTURE(error);
    REQUIRE(poses.size() == 1);
    CHECK(poses[0].timestamp_s == 42.0);
  }
  // An over-long line.
  std::string longline(5000, '1');
  longline += "\n";
  WriteText(Tmp("long.txt"), longline.c_str());
  std::vector<StampedPose> poses;
  std::string error;
  CHECK(ReadTumTrajectory(Tmp("long.txt").c_str(), &poses, &error) == Status::DataLoss());
  CHECK(error.find("long.txt:1: line of 4095 characters or more") != std::string::npos);
  // Nine numbers.
  WriteText(Tmp("nine.txt"), "1 2 3 4 0 0 0 1 9\n");
  CHECK(ReadTumTrajectory(Tmp("nine.txt").c_str(), &poses, &error) == Status::InvalidArgument());
  CHECK(error.find("nine.txt:1: expected 8 numbers (timestamp tx ty tz qx qy qz qw), got 9") !=
        std::string::npos);
}

TEST_CASE("Landmark files: positions with and without covariance; bad rows") {
  std::vector<Landmark> lm;
  std::string error;
  REQUIRE(ReadLandmarks(Data("landmarks_cov.txt").c_str(), &lm, &error).ok());
  REQUIRE(lm.size() == 20);
  int with = 0;
  for (const Landmark& l : lm) {
    with += l.has_covariance ? 1 : 0;
    if (l.has_covariance) CHECK((l.covariance - l.covariance.transpose()).norm() < 1e-8);
  }
  CHECK(with == 15);
  CHECK(ReadLandmarks(Data("bad_landmarks.txt").c_str(), &lm, &error) == Status::InvalidArgument());
  CHECK(error.find("bad_landmarks.txt:2: expected 3 or 12") != std::string::npos);
  CHECK(lm.size() == 20);
  WriteText(Tmp("asym.txt"), "0 0 0 1 0.5 0 0 1 0 0 0 1\n");
  CHECK(ReadLandmarks(Tmp("asym.txt").c_str(), &lm, &error) == Status::InvalidArgument());
  CHECK(error.find("asym.txt:1: covariance is not symmetric") != std::string::npos);
  const std::string path = Tmp("lm_roundtrip.txt");
  std::vector<Landmark> two(2);
  two[0].position = Vec3d(1, 2, 3);
  two[1].position = Vec3d(-1, 0.5, 7);
  two[1].covariance = Mat3d::Identity() * 0.01;
  two[1].has_covariance = true;
  REQUIRE(WriteLandmarks(path.c_str(), two).ok());
  REQUIRE(ReadLandmarks(path.c_str(), &lm, &error).ok());
  REQUIRE(lm.size() == 2);
  CHECK(!lm[0].has_covariance);
  CHECK(lm[1].has_covariance);
  CHECK((lm[1].covariance - two[1].covariance).norm() < 1e-12);
  CHECK((lm[1].position - two[1].position).norm() < 1e-9);
}
