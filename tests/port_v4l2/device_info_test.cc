// QueryV4l2Device, the errno -> Status mapping and the small name helpers.
#include <doctest/doctest.h>
#include <linux/videodev2.h>

#include <cerrno>
#include <cstring>
#include <memory>

#include "rbslam/port_v4l2/v4l2_status.h"
#include "v4l2_test_util.h"

namespace rbslam::test {
namespace {

using port_v4l2::FourCcToString;
using port_v4l2::PixelFormat;
using port_v4l2::QueryV4l2Device;
using port_v4l2::StatusFromErrno;
using port_v4l2::V4l2DeviceInfo;
using port_v4l2::V4l2FrameSizes;

TEST_CASE("v4l2 query: capabilities, formats and discrete frame sizes") {
  FakeV4l2Device fake;
  fake.config().card = "Board camera";
  fake.config().formats = {V4L2_PIX_FMT_YUYV, V4L2_PIX_FMT_MJPEG, V4L2_PIX_FMT_H264};
  auto info = std::make_unique<V4l2DeviceInfo>();
  port_file::ReadError error;
  REQUIRE(QueryV4l2Device(fake, "/dev/video-fake", info.get(), &error).ok());
  CHECK(std::strcmp(info->caps.driver, "fake_v4l2") == 0);
  CHECK(std::strcmp(info->caps.card, "Board camera") == 0);
  CHECK(std::strcmp(info->caps.bus_info, "platform:fake") == 0);
  CHECK(info->caps.device_caps == (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING));
  CHECK(info->caps.effective_caps == info->caps.device_caps);
  CHECK(info->caps.can_capture());
  CHECK(info->caps.can_stream());
  REQUIRE(info->format_count == 3);
  CHECK(info->formats[0].fourcc == V4L2_PIX_FMT_YUYV);
  CHECK(std::strcmp(info->formats[0].description, "YUYV 4:2:2") == 0);
  CHECK(info->formats[1].flags == V4L2_FMT_FLAG_COMPRESSED);
  CHECK(info->formats[2].fourcc == V4L2_PIX_FMT_H264);
  const V4l2FrameSizes& sizes = info->formats[0].sizes;
  CHECK(sizes.kind == V4l2FrameSizes::Kind::kDiscrete);
  REQUIRE(sizes.count == 3);
  CHECK(sizes.discrete[2].width == 640);
  CHECK(sizes.discrete[2].height == 480);
  CHECK_FALSE(sizes.truncated);
  CheckNoLeaks(fake);  // the query closes what it opened
}

TEST_CASE("v4l2 query: stepwise, missing and truncated frame-size lists") {
  FakeV4l2Device stepwise;
  stepwise.config().stepwise_sizes = true;
  stepwise.config().sizes = {{64, 48}, {1280, 960}};
  auto info = std::make_unique<V4l2DeviceInfo>();
  port_file::ReadError error;
  REQUIRE(QueryV4l2Device(stepwise, "/dev/video-fake", info.get(), &error).ok());
  const V4l2FrameSizes& s = info->formats[0].sizes;
  CHECK(s.kind == V4l2FrameSizes::Kind::kStepwise);
  CHECK(s.min.width == 64);
  CHECK(s.max.height == 960);
  CHECK(s.step.width == 16);
  CHECK(s.step.height == 8);
  // and S_FMT rounds a request into the range: 650x500 -> 64 + 36 * 16 = 640, 48 + 56 * 8 = 496
  port_v4l2::V4l2Camera camera(stepwise);
  port_v4l2::V4l2Options options;
  options.width = 650;
  options.height = 500;
  REQUIRE(camera.Open("/dev/video-fake", options).ok());
  CHECK(camera.width() == 640);
  CHECK(camera.height() == 496);
  camera.Close();

  FakeV4l2Device none;
  none.config().enum_framesizes = false;
  REQUIRE(QueryV4l2Device(none, "/dev/video-fake", info.get(), &error).ok());
  CHECK(info->formats[0].sizes.kind == V4l2FrameSizes::Kind::kNotOffered);

  FakeV4l2Device many;
  for (std::uint32_t i = 1; i <= 20; ++i) many.config().sizes.push_back({16 * i, 12 * i});
  REQUIRE(QueryV4l2Device(many, "/dev/video-fake", info.get(), &error).ok());
  CHECK(info->formats[0].sizes.count == V4l2FrameSizes::kMaxDiscrete);
  CHECK(info->formats[0].sizes.truncated);
  CheckNoLeaks(many);
}

TEST_CASE("v4l2 query: capabilities without V4L2_CAP_DEVICE_CAPS use the device's set") {
  FakeV4l2Device fake;
  fake.config().capabilities = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING;
  fake.config().device_caps = V4L2_CAP_VIDEO_OUTPUT;  // garbage the driver did not flag
  auto info = std::make_unique<V4l2DeviceInfo>();
  port_file::ReadError error;
  REQUIRE(QueryV4l2Device(fake, "/dev/video-fake", info.get(), &error).ok());
  CHECK(info->caps.device_caps == 0);
  CHECK(info->caps.effective_caps == (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING));
}

TEST_CASE("v4l2 query: errors close the fd and say why") {
  auto info = std::make_unique<V4l2DeviceInfo>();
  port_file::ReadError error;
  FakeV4l2Device fake;
  CHECK(QueryV4l2Device(fake, "/dev/video3", info.get(), &error) == Status::NotFound());
  CHECK(std::strcmp(error.file, "/dev/video3") == 0);
  CHECK(std::strstr(error.reason, "ENOENT") != nullptr);
  fake.faults().querycap_errno = ENOTTY;
  CHECK(QueryV4l2Device(fake, "/dev/video-fake", info.get(), &error) ==
        Status::FailedPrecondition());
  CHECK(std::strstr(error.reason, "not a V4L2 device") != nullptr);
  CheckNoLeaks(fake);
}

TEST_CASE("v4l2 errno mapping") {
  CHECK(StatusFromErrno(ENOENT) == Status::NotFound());
  CHECK(StatusFromErrno(ENXIO) == Status::NotFound());
  CHECK(StatusFromErrno(EBUSY) == Status::Unavailable());
  CHECK(StatusFromErrno(ENODEV) == Status::Unavailable());
  CHECK(StatusFromErrno(EAGAIN) == Status::Unavailable());
  CHECK(StatusFromErrno(ETIMEDOUT) == Status::Unavailable());
  CHECK(StatusFromErrno(EINTR) == Status::Unavailable());
  CHECK(StatusFromErrno(EPIPE) == Status::Unavailable());  // anything else
  CHECK(StatusFromErrno(EACCES) == Status::FailedPrecondition());
  CHECK(StatusFromErrno(EPERM) == Status::FailedPrecondition());
  CHECK(StatusFromErrno(ENOTTY) == Status::FailedPrecondition());
  CHECK(StatusFromErrno(EINVAL) == Status::FailedPrecondition());
  CHECK(StatusFromErrno(EIO) == Status::DataLoss());
  CHECK(StatusFromErrno(EFAULT) == Status::DataLoss());
  CHECK(StatusFromErrno(ENOMEM) == Status::ResourceExhausted());
  CHECK(StatusFromErrno(ENOSPC) == Status::ResourceExhausted());
  CHECK(std::strcmp(port_v4l2::ErrnoName(EBUSY), "EBUSY") == 0);
  CHECK(std::strcmp(port_v4l2::ErrnoName(12345), "E?") == 0);
}

TEST_CASE("v4l2 names: fourcc strings and pixel formats") {
  char s[5];
  FourCcToString(V4L2_PIX_FMT_MJPEG, s);
  CHECK(std::strcmp(s, "MJPG") == 0);
  FourCcToString(0x01020341u, s);  // 'A', 0x03, 0x02, 0x01
  CHECK(std::strcmp(s, "A???") == 0);
  CHECK(port_v4l2::PixelFormatFourCc(PixelFormat::kYuyv) == V4L2_PIX_FMT_YUYV);
  CHECK(port_v4l2::PixelFormatFourCc(PixelFormat::kAuto) == 0);
  CHECK(port_v4l2::PixelFormatFromFourCc(V4L2_PIX_FMT_GREY) == PixelFormat::kGrey);
  CHECK(port_v4l2::PixelFormatFromFourCc(V4L2_PIX_FMT_MJPEG) == PixelFormat::kMjpeg);
  CHECK(port_v4l2::PixelFormatFromFourCc(V4L2_PIX_FMT_H264) == PixelFormat::kAuto);
  CHECK(std::strcmp(port_v4l2::PixelFormatName(PixelFormat::kMjpeg), "MJPEG") == 0);
}

}  // namespace
}  // namespace rbslam::test
