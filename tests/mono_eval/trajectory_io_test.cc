#include <doctest/doctest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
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
      {"bad_row.txt", Status::DataLoss(), "bad_row.txt:4: 7 fields, want 8"},
      {"bad_nan.txt", Status::DataLoss(), "bad_nan.txt:3: field 4 ('nan') is not finite"},
      {"bad_text.txt", Status::DataLoss(), "bad_text.txt:2: 9 fields, want 8"},
      {"bad_quaternion.txt", Status::DataLoss(), "bad_quaternion.txt:2: quaternion norm"},
      {"bad_order.txt", Status::DataLoss(),
       "bad_order.txt:3: timestamp -0.003656000 before the previous 0.103474000"},
      {"no_such_file.txt", Status::Unavailable(), "no_such_file.txt: cannot open file"},
  };
  for (const Case& c : cases) {
    CAPTURE(c.file);
    std::vector<StampedPose> poses(1);
    poses[0].timestamp_s = 42.0;
    std::string error;
    CHECK(ReadTumTrajectory(Data(c.file).c_str(), &poses, &error) == c.status);
    CAPTURE(error);
    CHECK(error.find(c.message) != std::string::npos);
    REQUIRE(poses.size() == 1);
    CHECK(poses[0].timestamp_s == 42.0);
  }
  // Memory texts: every error names the text and the line.
  struct Text {
    std::string text;
    const char* message;
  };
  const Text texts[] = {
      // A repeated timestamp: port_file accepts it, the evaluator does not.
      {"1.0 0 0 0 0 0 0 1\n1.0 1 0 0 0 0 0 1\n",
       "t.txt:2: timestamp 1.000000000 repeats the previous row's"},
      {"1 2 3 4 0 0 0 1 9\n", "t.txt:1: 9 fields, want 8"},
      {"1 2 3 4x 0 0 0 1\n", "t.txt:1: field 4 ('4x') is not a number"},
      {"1 2 1e-320 4 0 0 0 1\n", "t.txt:1: field 3 ('1e-320') is out of range"},
      {"1 2 3 1e999 0 0 0 1\n", "t.txt:1: field 4 ('1e999') is out of range"},
      {std::string("# ok\nab") + '\0' + "cd\n", "t.txt:2: NUL byte at column 3"},
  };
  for (const Text& t : texts) {
    CAPTURE(t.text);
    std::vector<StampedPose> poses;
    std::string error;
    CHECK(ReadTumTrajectory(port_file::TextSource::Memory(t.text.data(), t.text.size(), "t.txt"),
                            &poses, &error) == Status::DataLoss());
    CAPTURE(error);
    CHECK(error.find(t.message) != std::string::npos);
    CHECK(poses.empty());
  }
  // An over-long line: the LineReader limit (16383 characters).
  std::string longline(20000, '1');
  longline += "\n";
  WriteText(Tmp("long.txt"), longline.c_str());
  std::vector<StampedPose> poses;
  std::string error;
  CHECK(ReadTumTrajectory(Tmp("long.txt").c_str(), &poses, &error) == Status::DataLoss());
  CHECK(error.find("long.txt:1: line longer than 16383 characters") != std::string::npos);
}

TEST_CASE("Trajectory reader: EuRoC and Tsukuba formats, empty files") {
  std::vector<StampedPose> poses;
  std::string error;
  const std::string euroc =
      "#timestamp, p x, p y, p z, q w, q x, q y, q z\n"
      "1403636579763555584,1,2,3,1,0,0,0\n1403636579768555520,1.5,2,3,1,0,0,0\n";
  REQUIRE(ReadTrajectory(port_file::TextSource::Memory(euroc.data(), euroc.size(), "gt.csv"),
                         TrajectoryFormat::kEuroc, &poses, &error)
              .ok());
  REQUIRE(poses.size() == 2);
  CHECK(poses[1].timestamp_s == doctest::Approx(1403636579.768555520));
  CHECK(poses[1].world_T_body.translation().x() == doctest::Approx(1.5));
  const std::string twice = euroc + "1403636579768555520,1.5,2,3,1,0,0,0\n";
  CHECK(ReadTrajectory(port_file::TextSource::Memory(twice.data(), twice.size(), "gt.csv"),
                       TrajectoryFormat::kEuroc, &poses, &error) == Status::DataLoss());
  CHECK(error.find("gt.csv:4: timestamp 1403636579.768555") != std::string::npos);
  CHECK(poses.size() == 2);  // unchanged
  const std::string tsukuba = "0 0 0 1 0 0 0 1 0 0 0 1\n100 0 0 1 0 0 0 1 0 0 0 1\n";
  REQUIRE(ReadTrajectory(port_file::TextSource::Memory(tsukuba.data(), tsukuba.size(), "ts"),
                         TrajectoryFormat::kTsukuba, &poses, &error, 0.5)
              .ok());
  REQUIRE(poses.size() == 2);
  CHECK(poses[1].timestamp_s == 0.5);
  CHECK(poses[1].world_T_body.translation().x() == doctest::Approx(1.0));  // 100 cm
  // No pose at all (only comments, or nothing) is an empty trajectory, in every format.
  for (TrajectoryFormat f : {TrajectoryFormat::kTum, TrajectoryFormat::kEuroc,
                             TrajectoryFormat::kTsukuba}) {
    poses.resize(3);
    CHECK(ReadTrajectory(port_file::TextSource::Memory(nullptr, 0, "empty"), f, &poses, &error)
              .ok());
    CHECK(poses.empty());
  }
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
  CHECK(ReadLandmarks(Data("bad_landmarks.txt").c_str(), &lm, &error) == Status::DataLoss());
  CHECK(error.find("bad_landmarks.txt:2: expected 3 or 12 finite numbers (x y z [covariance]), "
                   "got 2") != std::string::npos);
  CHECK(lm.size() == 20);
  WriteText(Tmp("asym.txt"), "0 0 0 1 0.5 0 0 1 0 0 0 1\n");
  CHECK(ReadLandmarks(Tmp("asym.txt").c_str(), &lm, &error) == Status::DataLoss());
  CHECK(error.find("asym.txt:1: covariance is not symmetric") != std::string::npos);
  struct Text {
    const char* text;
    const char* message;
  };
  const Text texts[] = {
      {"1 2 3\n1 2 nan\n", "lm.txt:2: value 3 ('nan') is not finite"},
      {"1 2 3x\n", "lm.txt:1: value 3 ('3x') is not a number"},
      {"1 2 1e400\n", "lm.txt:1: value 3 ('1e400') is out of range"},
      {"0 0 0 1 0 0 0 1 0 0 0 1 5\n", "lm.txt:1: expected 3 or 12 finite numbers (x y z "
                                       "[covariance]), got more"},
  };
  for (const Text& t : texts) {
    CAPTURE(t.text);
    CHECK(ReadLandmarks(port_file::TextSource::Memory(t.text, std::strlen(t.text), "lm.txt"), &lm,
                        &error) == Status::DataLoss());
    CAPTURE(error);
    CHECK(error.find(t.message) != std::string::npos);
    CHECK(lm.size() == 20);  // unchanged
  }
  CHECK(ReadLandmarks("/nonexistent_dir/lm.txt", &lm, &error) == Status::Unavailable());
  CHECK(error == "/nonexistent_dir/lm.txt: cannot open file");
  const char* comments = "# x y z\n\n  \t\n1 2 3\r\n";
  REQUIRE(ReadLandmarks(port_file::TextSource::Memory(comments, std::strlen(comments)), &lm,
                        &error).ok());
  REQUIRE(lm.size() == 1);
  CHECK(lm[0].position == Vec3d(1, 2, 3));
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
