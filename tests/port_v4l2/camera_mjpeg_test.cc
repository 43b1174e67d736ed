// V4l2Camera with MJPEG frames (the fake encodes them with libjpeg, YCbCr 4:2:2 like UVC
// cameras; the camera decodes them with port_file's DecodeJpeg to the luma plane).
#include <doctest/doctest.h>
#include <linux/videodev2.h>

#include <cstring>
#include <vector>

#include "v4l2_test_util.h"

namespace rbslam::test {
namespace {

using port_file::Frame;
using port_v4l2::PixelFormat;
using port_v4l2::V4l2Camera;
using port_v4l2::V4l2Options;

// A smooth moving triangle wave (JPEG's error stays small on it; sharp steps would ring).
std::uint8_t Triangle(std::int32_t x, std::int32_t y, std::int64_t frame) {
  const std::int64_t t = (x + y + 4 * frame) % 510;
  return static_cast<std::uint8_t>(t < 255 ? t : 509 - t);
}

TEST_CASE("v4l2 camera: 100 MJPEG frames decode to the served images") {
  const std::uint32_t sizes[][2] = {{320, 240}, {168, 120}};  // 168: not a multiple of 16
  for (const auto& size : sizes) {
    CAPTURE(size[0]);
    FakeV4l2Device fake;
    fake.config().formats = {V4L2_PIX_FMT_MJPEG};
    fake.config().sizes = {{size[0], size[1]}};
    fake.SetPattern(Triangle);
    V4l2Camera camera(fake);
    V4l2Options options;
    options.width = static_cast<std::int32_t>(size[0]);
    options.height = static_cast<std::int32_t>(size[1]);
    REQUIRE_MESSAGE(camera.Open("/dev/video-fake", options).ok(), camera.error().reason);
    CHECK(camera.pixel_format() == PixelFormat::kMjpeg);
    CHECK(camera.bytes_per_line() == 0);
    std::vector<std::uint8_t> storage(camera.frame_bytes());
    double worst_mean = 0.0;
    int worst_max = 0;
    double previous = -1.0;
    for (int i = 0; i < 100; ++i) {
      Frame frame;
      REQUIRE_MESSAGE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok(),
                      camera.error().reason);
      CHECK(frame.index == i);
      CHECK(frame.image.width() == static_cast<std::int32_t>(size[0]));
      CHECK(frame.image.height() == static_cast<std::int32_t>(size[1]));
      CHECK(frame.timestamp_s > previous);
      CHECK(frame.timestamp_s == doctest::Approx(1000.0 + i / 30.0).epsilon(1e-9));
      previous = frame.timestamp_s;
      double mean = 0.0;
      int max = 0;
      PixelError(fake, frame, i, &mean, &max);
      if (mean > worst_mean) worst_mean = mean;
      if (max > worst_max) worst_max = max;
    }
    MESSAGE("MJPEG q95 " << size[0] << "x" << size[1] << ": worst mean |error| " << worst_mean
                         << ", worst max " << worst_max);
    CHECK(worst_mean < 0.1);  // measured 0.006-0.010
    CHECK(worst_max <= 2);    // measured 1
    camera.Close();
    CheckNoLeaks(fake);
  }
}

TEST_CASE("v4l2 camera: MJPEG frames carry the pattern, not a constant (the check can fail)") {
  FakeV4l2Device fake;
  fake.config().formats = {V4L2_PIX_FMT_MJPEG};
  fake.SetPattern(Triangle);
  V4l2Camera camera(fake);
  REQUIRE(camera.Open("/dev/video-fake").ok());
  std::vector<std::uint8_t> storage(camera.frame_bytes());
  Frame frame;
  REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
  double mean = 0.0;
  int max = 0;
  PixelError(fake, frame, 40, &mean, &max);  // frame 40 is the pattern shifted by 160 px
  CHECK(mean > 50.0);
}

TEST_CASE("v4l2 faults: a corrupt or short MJPEG frame is DataLoss, the stream carries on") {
  FakeV4l2Device fake;
  fake.config().formats = {V4L2_PIX_FMT_MJPEG};
  fake.faults().corrupt_jpeg_at = 1;
  fake.faults().short_frame_at = 3;
  V4l2Camera camera(fake);
  REQUIRE(camera.Open("/dev/video-fake").ok());
  std::vector<std::uint8_t> storage(camera.frame_bytes());
  Frame frame;
  REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
  CHECK(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame) ==
        Status::DataLoss());
  CHECK(std::strstr(camera.error().reason, "MJPEG") != nullptr);
  REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
  CHECK(frame.index == 1);
  CHECK(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame) ==
        Status::DataLoss());
  for (int i = 0; i < 6; ++i) {
    REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
  }
  CHECK(FakeFrameOf(fake, frame.timestamp_s) == 9);
  camera.Close();
  CheckNoLeaks(fake);
}

TEST_CASE("v4l2 faults: an MJPEG frame of another size than the stream is DataLoss") {
  FakeV4l2Device fake;
  fake.config().formats = {V4L2_PIX_FMT_MJPEG};
  fake.faults().small_jpeg_at = 0;
  V4l2Camera camera(fake);
  REQUIRE(camera.Open("/dev/video-fake").ok());
  std::vector<std::uint8_t> storage(camera.frame_bytes());
  Frame frame;
  CHECK(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame) ==
        Status::DataLoss());
  INFO(camera.error().reason);
  CHECK(std::strstr(camera.error().reason, "624x480, stream is 640x480") != nullptr);
  REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
  CHECK(frame.index == 0);
}

TEST_CASE("v4l2 format: MJPEG only when neither GREY nor YUYV is offered") {
  FakeV4l2Device fake;
  fake.config().formats = {V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_H264};
  V4l2Camera camera(fake);
  REQUIRE(camera.Open("/dev/video-fake").ok());
  CHECK(camera.pixel_format() == PixelFormat::kMjpeg);

  FakeV4l2Device both;
  both.config().formats = {V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_YUYV};
  V4l2Camera camera2(both);
  REQUIRE(camera2.Open("/dev/video-fake").ok());
  CHECK(camera2.pixel_format() == PixelFormat::kYuyv);

  FakeV4l2Device preferred;  // asked for: MJPEG first
  V4l2Camera camera3(preferred);
  V4l2Options options;
  options.format = PixelFormat::kMjpeg;
  REQUIRE(camera3.Open("/dev/video-fake", options).ok());
  CHECK(camera3.pixel_format() == PixelFormat::kMjpeg);
}

}  // namespace
}  // namespace rbslam::test
