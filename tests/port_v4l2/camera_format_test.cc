// V4l2Camera::Open: capability checks and the format negotiation (order, driver changes).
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

constexpr std::uint32_t kGrey = V4L2_PIX_FMT_GREY;
constexpr std::uint32_t kYuyv = V4L2_PIX_FMT_YUYV;
constexpr std::uint32_t kMjpg = V4L2_PIX_FMT_MJPEG;
constexpr std::uint32_t kRgb3 = V4L2_PIX_FMT_RGB24;
constexpr std::uint32_t kH264 = V4L2_PIX_FMT_H264;

PixelFormat OpenAndGetFormat(FakeV4l2Device& fake, PixelFormat preferred = PixelFormat::kAuto) {
  V4l2Camera camera(fake);
  V4l2Options options;
  options.format = preferred;
  const Status status = camera.Open("/dev/video-fake", options);
  REQUIRE_MESSAGE(status.ok(), camera.error().reason);
  return camera.pixel_format();
}

TEST_CASE("v4l2 format: GREY, then YUYV, then MJPEG, whatever the driver's order") {
  FakeV4l2Device fake;
  fake.config().formats = {kMjpg, kYuyv, kRgb3, kGrey};
  CHECK(OpenAndGetFormat(fake) == PixelFormat::kGrey);
  CHECK(fake.s_fmt_requests() == std::vector<std::uint32_t>{kGrey});

  FakeV4l2Device no_grey;
  no_grey.config().formats = {kMjpg, kH264, kYuyv};
  CHECK(OpenAndGetFormat(no_grey) == PixelFormat::kYuyv);
  CheckNoLeaks(no_grey);
}

TEST_CASE("v4l2 format: a preferred format is tried first, then the default order") {
  FakeV4l2Device fake;
  CHECK(OpenAndGetFormat(fake, PixelFormat::kYuyv) == PixelFormat::kYuyv);
  CHECK(fake.s_fmt_requests() == std::vector<std::uint32_t>{kYuyv});

  FakeV4l2Device only_grey;
  only_grey.config().formats = {kGrey};
  CHECK(OpenAndGetFormat(only_grey, PixelFormat::kYuyv) == PixelFormat::kGrey);
  CHECK(only_grey.s_fmt_requests() == std::vector<std::uint32_t>{kGrey});  // YUYV not offered
}

TEST_CASE("v4l2 format: a format the driver substitutes in S_FMT is skipped") {
  FakeV4l2Device fake;
  fake.config().formats = {kGrey, kYuyv};
  fake.faults().refuse_format = kGrey;  // S_FMT(GREY) comes back as YUYV
  CHECK(OpenAndGetFormat(fake) == PixelFormat::kYuyv);
  CHECK(fake.s_fmt_requests() == std::vector<std::uint32_t>{kGrey, kYuyv});
  CheckNoLeaks(fake);
}

TEST_CASE("v4l2 format: no usable format is NotFound, naming what was offered") {
  FakeV4l2Device fake;
  fake.config().formats = {kRgb3, kH264};
  {
    V4l2Camera camera(fake);
    CHECK(camera.Open("/dev/video-fake").code() == StatusCode::kNotFound);
    CHECK(camera.error().status == Status::NotFound());
    CHECK(std::strstr(camera.error().reason, "no usable format") != nullptr);
    CHECK(std::strstr(camera.error().reason, "RGB3 H264") != nullptr);
    CHECK_FALSE(camera.is_open());
    CHECK(fake.s_fmt_requests().empty());
    CheckNoLeaks(fake);
  }
  FakeV4l2Device refusing;
  refusing.faults().refuse_all_formats = true;
  V4l2Camera camera(refusing);
  CHECK(camera.Open("/dev/video-fake").code() == StatusCode::kNotFound);
  CHECK(std::strstr(camera.error().reason, "refused") != nullptr);
  CHECK(refusing.s_fmt_requests().size() == 3);  // GREY, YUYV, MJPEG all tried
  CheckNoLeaks(refusing);
}

TEST_CASE("v4l2 format: the size and stride the driver returns are the ones used") {
  FakeV4l2Device fake;
  fake.config().formats = {kYuyv};
  fake.config().stride_padding = 16;
  fake.faults().force_size = {176, 144};
  V4l2Camera camera(fake);
  V4l2Options options;
  options.width = 640;
  options.height = 480;
  REQUIRE(camera.Open("/dev/video-fake", options).ok());
  CHECK(camera.width() == 176);
  CHECK(camera.height() == 144);
  CHECK(camera.bytes_per_line() == 2 * 176 + 16);
  CHECK(camera.frame_bytes() == 176u * 144u);
  std::vector<std::uint8_t> storage(camera.frame_bytes());
  Frame frame;
  REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
  CHECK(frame.image.width() == 176);
  CHECK(frame.image.height() == 144);
  CHECK(CountWrongPixels(fake, frame, 0) == 0);

  FakeV4l2Device nearest;  // sizes 160x120, 320x240, 640x480: 300x200 -> 320x240
  V4l2Camera camera2(nearest);
  options.width = 300;
  options.height = 200;
  REQUIRE(camera2.Open("/dev/video-fake", options).ok());
  CHECK(camera2.width() == 320);
  CHECK(camera2.height() == 240);
}

TEST_CASE("v4l2 format: an inconsistent bytesperline from the driver is DataLoss") {
  FakeV4l2Device fake;
  fake.faults().bad_bytesperline = true;
  V4l2Camera camera(fake);
  CHECK(camera.Open("/dev/video-fake").code() == StatusCode::kDataLoss);
  CHECK(std::strstr(camera.error().reason, "bytesperline") != nullptr);
  CheckNoLeaks(fake);
}

TEST_CASE("v4l2 caps: capture and streaming are required, from device_caps when flagged") {
  struct Case {
    std::uint32_t capabilities;
    std::uint32_t device_caps;
    bool opens;
  };
  const Case cases[] = {
      // device_caps flagged: it decides (the device also has an output node)
      {V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS,
       V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING, false},
      {V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS,
       V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE, false},  // no streaming on this node
      {V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS,
       V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING, true},
      // no V4L2_CAP_DEVICE_CAPS: device_caps is ignored, capabilities decides
      {V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING, V4L2_CAP_VIDEO_OUTPUT, true},
      {V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE, V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING,
       false},
      {V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING, V4L2_CAP_VIDEO_CAPTURE, false},
  };
  for (const Case& c : cases) {
    CAPTURE(c.capabilities);
    CAPTURE(c.device_caps);
    FakeV4l2Device fake;
    fake.config().capabilities = c.capabilities;
    fake.config().device_caps = c.device_caps;
    V4l2Camera camera(fake);
    const Status status = camera.Open("/dev/video-fake");
    if (c.opens) {
      CHECK(status.ok());
    } else {
      CHECK(status == Status::FailedPrecondition());
      CHECK(std::strlen(camera.error().reason) > 0);
      CheckNoLeaks(fake);
    }
  }
}

}  // namespace
}  // namespace rbslam::test
