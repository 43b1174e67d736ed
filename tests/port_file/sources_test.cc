// Image-sequence sources (folder, TUM, EuRoC) and trajectory readers on small folders generated
// at run time in the temp dir, including bad rows, missing and corrupt images.
#include <doctest/doctest.h>
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "image_fixtures.h"
#include "rbslam/port_file/euroc_source.h"
#include "rbslam/port_file/folder_source.h"
#include "rbslam/port_file/trajectory_reader.h"
#include "rbslam/port_file/tsukuba_source.h"
#include "rbslam/port_file/tum_source.h"
#include "test_files.h"

using rbslam::PinholeCamera;
using rbslam::Se3d;
using rbslam::Span;
using rbslam::Status;
using rbslam::Vec3d;
using rbslam::Mat3d;
using namespace rbslam::port_file;
using namespace rbslam::test;

namespace {
std::string MakeDir(const char* name) {
  std::string d = TempPath(name);
  std::string cmd = "rm -rf '" + d + "'";
  REQUIRE(std::system(cmd.c_str()) == 0);
  REQUIRE(::mkdir(d.c_str(), 0755) == 0);
  return d;
}
void RemoveDir(const std::string& d) {
  std::string cmd = "rm -rf '" + d + "'";
  CHECK(std::system(cmd.c_str()) == 0);
}
/// A w x h grey PGM whose pixels are all `value`.
Bytes FlatPgm(int w, int h, int value) {
  return EncodePnm(Bytes(static_cast<std::size_t>(w * h), static_cast<std::uint8_t>(value)), w, h, 1);
}
Span<std::uint8_t> Storage(Bytes& b) { return Span<std::uint8_t>(b.data(), b.size()); }
}  // namespace

TEST_CASE("ImageFolderSource: image files only, sorted, timestamps = index, then NotFound") {
  const std::string d = MakeDir("folder");
  WriteBytes(d + "/b.pgm", FlatPgm(8, 6, 20));
  WriteBytes(d + "/a.PNG", EncodePng(Bytes(48, 10), 8, 6, PNG_COLOR_TYPE_GRAY, 8));
  WriteBytes(d + "/c.jpg", EncodeJpeg(Bytes(48, 30), 8, 6, 1, 100));
  WriteText(d + "/notes.txt", "not an image");
  WriteBytes(d + "/.hidden.png", FlatPgm(8, 6, 99));
  REQUIRE(::mkdir((d + "/d.png").c_str(), 0755) == 0);  // a folder with an image name

  ImageFolderSource source;
  REQUIRE(source.Open(d.c_str()).ok());
  REQUIRE(source.frame_count() == 3);
  CHECK(source.frame_path(0) == d + "/a.PNG");
  CHECK(source.frame_path(2) == d + "/c.jpg");
  CHECK(source.Camera().status() == Status::NotFound());
  Bytes storage(64);
  const int expected[3] = {10, 20, 30};
  for (int i = 0; i < 3; ++i) {
    Frame f;
    REQUIRE(source.Next(Storage(storage), &f).ok());
    CHECK(f.index == i);
    CHECK(f.timestamp_s == doctest::Approx(i));
    CHECK(f.image.width() == 8);
    CHECK(f.image.height() == 6);
    CHECK(f.image.data() == storage.data());
    CHECK(std::abs(int{f.image.at(3, 2)} - expected[i]) <= 1);
  }
  Frame end;
  end.index = 77;
  CHECK(source.Next(Storage(storage), &end) == Status::NotFound());
  CHECK(end.index == 77);  // untouched
  source.Rewind();

  // Too-small storage: OutOfRange, frame untouched, and the frame is skipped.
  Bytes small(47);
  Frame f;
  CHECK(source.Next(Storage(small), &f) == Status::OutOfRange());
  CHECK(f.image.data() == nullptr);
  CHECK(std::string(source.error().file) == d + "/a.PNG");
  REQUIRE(source.Next(Storage(storage), &f).ok());
  CHECK(f.index == 1);

  // A camera of another size makes every frame DataLoss; the right size passes.
  source.SetCamera(PinholeCamera<float>::Create(10, 10, 4, 3, 9, 6).value());
  REQUIRE(source.Seek(0).ok());
  CHECK(source.Next(Storage(storage), &f) == Status::DataLoss());
  CHECK(std::strstr(source.error().reason, "camera") != nullptr);
  source.SetCamera(PinholeCamera<float>::Create(10, 10, 4, 3, 8, 6).value());
  REQUIRE(source.Seek(0).ok());
  CHECK(source.Next(Storage(storage), &f).ok());
  CHECK(source.Camera().ok());
  CHECK(source.Seek(4) == Status::OutOfRange());

  // Downsample 2.
  ImageFolderSource half;
  REQUIRE(half.Open(d.c_str(), 2).ok());
  REQUIRE(half.Next(Storage(storage), &f).ok());
  CHECK(f.image.width() == 4);
  CHECK(f.image.height() == 3);
  ImageSize size;
  REQUIRE(half.FrameSize(1, &size).ok());
  CHECK(size.width == 4);
  CHECK(half.Open(d.c_str(), 3) == Status::InvalidArgument());

  // A corrupt image in the middle: DataLoss naming it, then the sequence goes on.
  WriteText(d + "/b.pgm", "P5\n8 6\n255\n\x01\x02");
  REQUIRE(source.Open(d.c_str()).ok());
  REQUIRE(source.Next(Storage(storage), &f).ok());
  CHECK(source.Next(Storage(storage), &f) == Status::DataLoss());
  CHECK(std::string(source.error().file) == d + "/b.pgm");
  CHECK(std::strstr(source.error().reason, "truncated") != nullptr);
  REQUIRE(source.Next(Storage(storage), &f).ok());
  CHECK(f.index == 2);
  RemoveDir(d);
}

TEST_CASE("ImageFolderSource: timestamps file, bad rows with file:line, missing / empty folder") {
  const std::string d = MakeDir("folder_ts");
  for (int i = 0; i < 3; ++i) WriteBytes(d + "/img_" + std::to_string(i) + ".pgm", FlatPgm(4, 4, i));
  const std::string ts = d + "/times.txt";
  WriteText(ts, "# t [s]\n10.5 img_0\n\n10.75\n11.0 extra fields ignored\n");
  ImageFolderSource source;
  REQUIRE(source.Open(d.c_str(), 1, ts.c_str()).ok());
  CHECK(source.frame_timestamp(0) == 10.5);
  CHECK(source.frame_timestamp(1) == 10.75);
  CHECK(source.frame_timestamp(2) == 11.0);

  WriteText(ts, "1.0\nabc\n3.0\n");
  CHECK(source.Open(d.c_str(), 1, ts.c_str()) == Status::DataLoss());
  CHECK(source.error().line == 2);
  CHECK(std::string(source.error().file) == ts);
  WriteText(ts, "1.0\n0.5\n3.0\n");
  CHECK(source.Open(d.c_str(), 1, ts.c_str()) == Status::DataLoss());
  CHECK(source.error().line == 2);
  WriteText(ts, "1.0\n2.0\n");
  CHECK(source.Open(d.c_str(), 1, ts.c_str()) == Status::DataLoss());
  CHECK(std::strstr(source.error().reason, "2 timestamps for 3 images") != nullptr);
  WriteText(ts, "1\n2\n3\n4\n");
  CHECK(source.Open(d.c_str(), 1, ts.c_str()) == Status::DataLoss());
  CHECK(source.error().line == 4);
  WriteText(ts, "1\nnan\n3\n");
  CHECK(source.Open(d.c_str(), 1, ts.c_str()) == Status::DataLoss());
  CHECK(source.Open(d.c_str(), 1, (d + "/none.txt").c_str()) == Status::Unavailable());

  CHECK(source.Open((d + "/missing").c_str()) == Status::Unavailable());
  const std::string empty = MakeDir("folder_empty");
  CHECK(source.Open(empty.c_str()) == Status::NotFound());
  CHECK(source.frame_count() == 0);
  RemoveDir(empty);
  RemoveDir(d);
}

TEST_CASE("TumSource: rgb.txt and groundtruth.txt, comments, bad rows, missing images") {
  const std::string d = MakeDir("tum");
  REQUIRE(::mkdir((d + "/rgb").c_str(), 0755) == 0);
  WriteBytes(d + "/rgb/1.000.png", EncodePng(Bytes(12, 40), 4, 3, PNG_COLOR_TYPE_GRAY, 8));
  WriteBytes(d + "/rgb/1.033.png", EncodePng(Bytes(12, 50), 4, 3, PNG_COLOR_TYPE_GRAY, 8));
  WriteText(d + "/rgb.txt",
            "# color images\n# file: 'x.bag'\n# timestamp filename\n"
            "1.000 rgb/1.000.png\n1.033 rgb/1.033.png\n1.066 rgb/missing.png\n");
  WriteText(d + "/groundtruth.txt",
            "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
            "1.0 1.5 -0.5 2.0 0 0 0 1\n"
            "1.01 1.5 -0.5 2.0 0 0 0.7071 0.7071\n");
  TumSource source;
  REQUIRE(source.Open(d.c_str()).ok());
  CHECK(source.frame_count() == 3);
  CHECK(source.Camera().status() == Status::NotFound());
  Bytes storage(12);
  Frame f;
  REQUIRE(source.Next(Storage(storage), &f).ok());
  CHECK(f.timestamp_s == 1.0);
  CHECK(f.image.at(0, 0) == 40);
  REQUIRE(source.Next(Storage(storage), &f).ok());
  CHECK(f.timestamp_s == 1.033);
  CHECK(f.image.at(3, 2) == 50);
  CHECK(source.Next(Storage(storage), &f) == Status::Unavailable());
  CHECK(std::string(source.error().file) == d + "/rgb/missing.png");
  CHECK(std::strstr(source.error().reason, "list line 6") != nullptr);
  CHECK(source.Next(Storage(storage), &f) == Status::NotFound());

  std::vector<StampedPose> gt;
  REQUIRE(source.ReadGroundTruth(&gt).ok());
  REQUIRE(gt.size() == 2);
  CHECK(gt[0].line == 3);
  CHECK(gt[1].timestamp_s == 1.01);
  CHECK(gt[1].world_T_camera.translation().isApprox(Vec3d(1.5, -0.5, 2.0)));
  // 90 degrees about z (normalised from 0.7071): camera x axis -> world y.
  const Vec3d x_in_world = gt[1].world_T_camera.rotation() * Vec3d(1, 0, 0);
  CHECK(x_in_world.y() == doctest::Approx(1.0).epsilon(1e-6));
  CHECK(gt[1].world_T_camera.rotation().quaternion().norm() == doctest::Approx(1.0));

  const std::string list = d + "/rgb.txt";
  const std::pair<const char*, std::uint32_t> bad_lists[] = {
      {"1.0 rgb/1.000.png\n2.0\n", 2},                  // one field
      {"1.0 rgb/1.000.png\nx.0 rgb/1.033.png\n", 2},    // not a number
      {"2.0 rgb/1.000.png\n1.0 rgb/1.033.png\n", 2},    // going back in time
      {"1.0 rgb/1.000.png extra\n", 1},                 // three fields
      {"inf rgb/1.000.png\n", 1},
  };
  for (const auto& [text, line] : bad_lists) {
    WriteText(list, text);
    CAPTURE(text);
    CHECK(source.Open(d.c_str()) == Status::DataLoss());
    CHECK(source.error().line == line);
    CHECK(std::string(source.error().file) == list);
  }
  WriteText(list, "# nothing\n\n");
  CHECK(source.Open(d.c_str()) == Status::NotFound());
  CHECK(source.Open((d + "/nowhere").c_str()) == Status::Unavailable());

  const std::string gtp = d + "/groundtruth.txt";
  const std::pair<const char*, std::uint32_t> bad_gt[] = {
      {"1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 0\n", 2},        // 7 fields
      {"1.0 0 0 0 0 0 0 0\n", 1},                         // zero quaternion
      {"1.0 0 0 0 0 0 0 2\n", 1},                         // norm 2
      {"1.0 0 0 nan 0 0 0 1\n", 1},
      {"1.0 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n", 2},      // back in time
      {"\x01\x02garbage\xff\n", 1},
  };
  for (const auto& [text, line] : bad_gt) {
    WriteText(gtp, text);
    CHECK(ReadTumTrajectory(gtp.c_str(), &gt, nullptr) == Status::DataLoss());
    ReadError e;
    CHECK(ReadTumTrajectory(gtp.c_str(), &gt, &e) == Status::DataLoss());
    CHECK(e.line == line);
    CHECK(e.reason[0] != '\0');
  }
  WriteText(gtp, "# only comments\n");
  CHECK(ReadTumTrajectory(gtp.c_str(), &gt, nullptr) == Status::NotFound());
  CHECK(ReadTumTrajectory((d + "/none").c_str(), &gt, nullptr) == Status::Unavailable());
  RemoveDir(d);
}

namespace {
const char kSensorYaml[] =
    "# General sensor definitions.\n"
    "sensor_type: camera\n"
    "comment: VI-Sensor cam0 (MT9M034)\n"
    "\n"
    "# Sensor extrinsics wrt. the body-frame.\n"
    "T_BS:\n"
    "  cols: 4\n"
    "  rows: 4\n"
    "  data: [0.0, -1.0, 0.0, -0.02,\n"
    "         1.0, 0.0, 0.0, -0.06,\n"
    "         0.0, 0.0, 1.0, 0.01,\n"
    "         0.0, 0.0, 0.0, 1.0]\n"
    "\n"
    "# Camera specific definitions.\n"
    "rate_hz: 20\n"
    "resolution: [8, 6]\n"
    "camera_model: pinhole\n"
    "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n"
    "distortion_model: radial-tangential\n"
    "distortion_coefficients: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]\n";

std::string MakeEuroc() {
  const std::string d = MakeDir("euroc");
  for (const char* sub : {"/mav0", "/mav0/cam0", "/mav0/cam0/data", "/mav0/imu0",
                          "/mav0/state_groundtruth_estimate0"}) {
    REQUIRE(::mkdir((d + sub).c_str(), 0755) == 0);
  }
  WriteBytes(d + "/mav0/cam0/data/1403636579763555584.png",
             EncodePng(Bytes(48, 60), 8, 6, PNG_COLOR_TYPE_GRAY, 8));
  WriteBytes(d + "/mav0/cam0/data/1403636579813555456.png",
             EncodePng(Bytes(48, 70), 8, 6, PNG_COLOR_TYPE_GRAY, 8));
  WriteText(d + "/mav0/cam0/data.csv",
            "#timestamp [ns],filename\n"
            "1403636579763555584,1403636579763555584.png\n"
            "1403636579813555456,1403636579813555456.png\n");
  WriteText(d + "/mav0/cam0/sensor.yaml", kSensorYaml);
  WriteText(d + "/mav0/imu0/data.csv",
            "#timestamp [ns],w_RS_S_x [rad s^-1],w_RS_S_y [rad s^-1],w_RS_S_z [rad s^-1],"
            "a_RS_S_x [m s^-2],a_RS_S_y [m s^-2],a_RS_S_z [m s^-2]\n"
            "1403636579758555392,-0.099134701513277898,0.14032447186034408,0.02896755770635527,"
            "8.1476917083333333,-0.37592158333333331,-2.4026292499999999\n"
            "1403636579763555584,-0.099134701513277898,0.13962634015954636,0.0282694251055577,"
            "8.033280791666666,-0.40861041666666664,-2.4026292499999999\n");
  WriteText(d + "/mav0/state_groundtruth_estimate0/data.csv",
            "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
            "q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], "
            "b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], "
            "b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n"
            "1403636580838555648,4.688319,-1.786938,0.783338,1,0,0,0,-0.027876,0.033207,"
            "0.800006,-0.003172,0.021267,0.078502,-0.025266,0.136696,0.075593\n"
            "1403636580843555328,4.688177,-1.786770,0.787350,0.7071068,0,0,0.7071068,"
            "-0.029272,0.033992,0.804945,-0.003172,0.021267,0.078502,-0.025266,0.136696,"
            "0.075593\n");
  return d;
}
}  // namespace

TEST_CASE("EurocSource: data.csv frames, sensor.yaml camera (scaled when downsampled), T_BS") {
  const std::string d = MakeEuroc();
  EurocSource source;
  const Status opened = source.Open(d.c_str());  // the folder holding mav0
  INFO(source.error().file, ":", source.error().line, ": ", source.error().reason);
  REQUIRE(opened.ok());
  if (!opened.ok()) return;
  REQUIRE(source.frame_count() == 2);
  auto cam = source.Camera();
  REQUIRE(cam.ok());
  CHECK(cam.value().fx() == doctest::Approx(458.654f));
  CHECK(cam.value().cy() == doctest::Approx(248.375f));
  CHECK(cam.value().width() == 8);
  CHECK(cam.value().distortion().k1 == doctest::Approx(-0.28340811f));
  CHECK(cam.value().distortion().p2 == doctest::Approx(1.76187114e-05f));
  CHECK(cam.value().distortion().k3 == 0.0f);
  CHECK(source.camera_info().rate_hz == 20.0);
  const Se3d& b_T_c = source.camera_info().body_T_camera;
  CHECK(b_T_c.translation().isApprox(Vec3d(-0.02, -0.06, 0.01)));
  CHECK((b_T_c.rotation() * Vec3d(1, 0, 0)).isApprox(Vec3d(0, 1, 0), 1e-12));
  Bytes storage(48);
  Frame f;
  REQUIRE(source.Next(Storage(storage), &f).ok());
  CHECK(f.timestamp_s == doctest::Approx(1403636579.763555584));
  CHECK(f.image.at(0, 0) == 60);
  REQUIRE(source.Next(Storage(storage), &f).ok());
  CHECK(f.image.at(7, 5) == 70);
  CHECK(source.Next(Storage(storage), &f) == Status::NotFound());

  EurocSource half;
  REQUIRE(half.Open((d + "/mav0").c_str(), 2).ok());  // mav0 itself works too
  auto half_cam = half.Camera();
  REQUIRE(half_cam.ok());
  CHECK(half_cam.value().fx() == doctest::Approx(458.654f / 2));
  CHECK(half_cam.value().cx() == doctest::Approx((367.215f - 0.5f) / 2));
  CHECK(half_cam.value().width() == 4);
  CHECK(half_cam.value().height() == 3);
  REQUIRE(half.Next(Storage(storage), &f).ok());
  CHECK(f.image.width() == 4);

  std::vector<StampedPose> body, camera;
  REQUIRE(source.ReadGroundTruth(&body).ok());
  REQUIRE(body.size() == 2);
  CHECK(body[0].world_T_camera.translation().isApprox(Vec3d(4.688319, -1.786938, 0.783338)));
  REQUIRE(source.ReadCameraGroundTruth(&camera).ok());
  const Se3d expect = body[1].world_T_camera * b_T_c;
  CHECK(camera[1].world_T_camera.translation().isApprox(expect.translation()));
  CHECK(camera[1].world_T_camera.rotation().quaternion().isApprox(expect.rotation().quaternion()));

  EurocImuReader imu;
  REQUIRE(imu.Open(source.imu_path().c_str()).ok());
  ImuSample s;
  REQUIRE(imu.Next(&s).ok());
  CHECK(s.timestamp_ns == 1403636579758555392LL);
  CHECK(s.gyro_rad_s.x() == doctest::Approx(-0.099134701513277898));
  CHECK(s.gyro_rad_s.z() == doctest::Approx(0.02896755770635527));
  CHECK(s.accel_m_s2.x() == doctest::Approx(8.1476917083333333));
  CHECK(s.line == 2);
  REQUIRE(imu.Next(&s).ok());
  CHECK(imu.Next(&s) == Status::NotFound());
  std::vector<ImuSample> all;
  REQUIRE(ReadEurocImu(source.imu_path().c_str(), &all, nullptr).ok());
  CHECK(all.size() == 2);
  RemoveDir(d);
}

TEST_CASE("EurocSource: bad data.csv rows, sensor.yaml entries and IMU rows give file:line") {
  const std::string d = MakeEuroc();
  const std::string csv = d + "/mav0/cam0/data.csv";
  const std::string yaml = d + "/mav0/cam0/sensor.yaml";
  const std::string imu_csv = d + "/mav0/imu0/data.csv";
  EurocSource source;
  const std::pair<const char*, std::uint32_t> bad_csv[] = {
      {"#timestamp [ns],filename\n1403636579763555584\n", 2},
      {"#timestamp [ns],filename\n14036365797635x5584,a.png\n", 2},
      {"#h\n2,a.png\n1,b.png\n", 3},
      {"#h\n1,a.png,extra\n", 2},
      {"#h\n-5,a.png\n", 2},
      {"#h\n99999999999999999999999,a.png\n", 2},
  };
  for (const auto& [text, line] : bad_csv) {
    WriteText(csv, text);
    CAPTURE(text);
    CHECK(source.Open(d.c_str()) == Status::DataLoss());
    CHECK(source.error().line == line);
    CHECK(std::string(source.error().file) == csv);
  }
  WriteText(csv, "#timestamp [ns],filename\n1,1403636579763555584.png\n2,nothere.png\n");
  REQUIRE(source.Open(d.c_str()).ok());
  Bytes storage(48);
  Frame f;
  REQUIRE(source.Next(Storage(storage), &f).ok());
  CHECK(source.Next(Storage(storage), &f) == Status::Unavailable());
  CHECK(std::strstr(source.error().reason, "list line 3") != nullptr);

  std::string y = kSensorYaml;
  const std::string intr = "intrinsics: [458.654, 457.296, 367.215, 248.375] #fu, fv, cu, cv\n";
  const struct {
    std::string from, to;
    std::uint32_t line;
  } bad_yaml[] = {
      {intr, "", 0},                                              // no intrinsics
      {intr, "intrinsics: [458.654, 457.296, 367.215]\n", 18},    // 3 numbers
      {intr, "intrinsics: [458.654, abc, 367.215, 248.375]\n", 18},
      {intr, "intrinsics: [-458.654, 457.296, 367.215, 248.375]\n", 18},
      {"resolution: [8, 6]\n", "resolution: [8.5, 6]\n", 16},
      {"resolution: [8, 6]\n", "resolution: [0, 6]\n", 16},
      {"camera_model: pinhole\n", "camera_model: omni\n", 17},
      {"distortion_model: radial-tangential\n", "distortion_model: equidistant\n", 19},
      {"         0.0, 0.0, 0.0, 1.0]\n", "         0.0, 0.0, 0.0, 1.0\n", 9},  // unclosed
      {"  data: [0.0, -1.0, 0.0, -0.02,\n", "  data: [0.0, -2.0, 0.0, -0.02,\n", 9},
  };
  for (const auto& b : bad_yaml) {
    std::string text = y;
    const std::size_t at = text.find(b.from);
    REQUIRE(at != std::string::npos);
    text.replace(at, b.from.size(), b.to);
    WriteText(yaml, text);
    CAPTURE(b.to);
    CHECK(source.Open(d.c_str()) == Status::DataLoss());
    CHECK(source.error().line == b.line);
    CHECK(std::string(source.error().file) == yaml);
  }
  ::unlink(yaml.c_str());
  CHECK(source.Open(d.c_str()) == Status::Unavailable());

  const std::pair<const char*, std::uint32_t> bad_imu[] = {
      {"#h\n1,0,0,0,0,0\n", 2},
      {"#h\n1,0,0,0,0,0,0\n2,0,0,x,0,0,0\n", 3},
      {"#h\n2,0,0,0,0,0,0\n2,0,0,0,0,0,0\n", 3},  // not increasing
      {"#h\n1,0,0,0,0,0,0,0\n", 2},
      {"#h\n1,0,0,0,0,0,inf\n", 2},
  };
  for (const auto& [text, line] : bad_imu) {
    WriteText(imu_csv, text);
    EurocImuReader imu;
    REQUIRE(imu.Open(imu_csv.c_str()).ok());
    ImuSample s;
    Status st;
    while ((st = imu.Next(&s)).ok()) {
    }
    CAPTURE(text);
    CHECK(st == Status::DataLoss());
    CHECK(imu.error().line == line);
    std::vector<ImuSample> all;
    ReadError e;
    CHECK(ReadEurocImu(imu_csv.c_str(), &all, &e) == Status::DataLoss());
    CHECK(e.line == line);
  }
  std::vector<ImuSample> all;
  CHECK(ReadEurocImu((d + "/none.csv").c_str(), &all, nullptr) == Status::Unavailable());
  WriteText(d + "/gt.csv", "#h\n1,0,0,0,1,0,0\n");
  std::vector<StampedPose> gt;
  ReadError e;
  CHECK(ReadEurocGroundTruth((d + "/gt.csv").c_str(), &gt, &e) == Status::DataLoss());
  CHECK(e.line == 2);
  RemoveDir(d);
}

TEST_CASE("Tsukuba ground truth: S R S rotation, centimetres to metres, bad rows") {
  const std::string d = MakeDir("tsukuba_gt");
  const std::string path = d + "/groundtruth.txt";
  // Line 2: R = rotation by +10 degrees about the y-up axis of the file's frame.
  const double c = std::cos(10.0 * M_PI / 180.0), s = std::sin(10.0 * M_PI / 180.0);
  char line2[256];
  std::snprintf(line2, sizeof(line2), "1.0 -2.0 30.0 %.9f 0 %.9f 0 1 0 %.9f 0 %.9f\n", c, s, -s, c);
  WriteText(path, std::string("0 0 0 1 0 0 0 1 0 0 0 1\n") + line2);
  std::vector<StampedPose> poses;
  std::vector<TsukubaRawPose> raw;
  REQUIRE(ReadTsukubaGroundTruth(path.c_str(), &poses, nullptr, 0.5, &raw).ok());
  REQUIRE(poses.size() == 2);
  CHECK(poses[1].timestamp_s == 0.5);
  CHECK(poses[1].world_T_camera.translation().isApprox(Vec3d(0.01, -0.02, 0.30)));
  CHECK(raw[1].t_cm.isApprox(Vec3d(1.0, -2.0, 30.0)));
  const Mat3d S = Vec3d(1, -1, -1).asDiagonal();
  CHECK(poses[1].world_T_camera.rotation().matrix().isApprox(S * raw[1].r * S, 1e-9));
  // S R S about y keeps the angle but flips its sign (y and z both flip): -10 degrees.
  const Vec3d w = poses[1].world_T_camera.rotation().Log();
  CHECK(w.y() == doctest::Approx(-10.0 * M_PI / 180.0));

  const std::pair<const char*, std::uint32_t> bad[] = {
      {"0 0 0 1 0 0 0 1 0 0 0 1\n0 0 0 1 0 0 0 1 0 0 0\n", 2},
      {"0 0 0 2 0 0 0 1 0 0 0 1\n", 1},   // not orthonormal
      {"0 0 0 -1 0 0 0 1 0 0 0 1\n", 1},  // reflection
      {"0 0 x 1 0 0 0 1 0 0 0 1\n", 1},
  };
  for (const auto& [text, line] : bad) {
    WriteText(path, text);
    ReadError e;
    CHECK(ReadTsukubaGroundTruth(path.c_str(), &poses, &e) == Status::DataLoss());
    CHECK(e.line == line);
  }
  CHECK(ReadTsukubaGroundTruth(path.c_str(), &poses, nullptr, 0.0) == Status::InvalidArgument());
  TsukubaSource source;
  CHECK(source.Open(d.c_str()) == Status::NotFound());
  RemoveDir(d);
}
