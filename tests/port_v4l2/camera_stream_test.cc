// V4l2Camera streaming from the fake: pixels, strides, timestamps, indices, no allocation.
#include <doctest/doctest.h>
#include <linux/videodev2.h>

#include <vector>

#include "support/alloc_guard.h"
#include "v4l2_test_util.h"

namespace rbslam::test {
namespace {

using port_file::Frame;
using port_v4l2::PixelFormat;
using port_v4l2::V4l2Camera;
using port_v4l2::V4l2Options;

struct StreamCase {
  std::uint32_t fourcc;
  PixelFormat expected;
  std::uint32_t width;
  std::uint32_t height;
  std::uint32_t padding;  // bytes per row beyond the pixels
};

// Streams 100 frames and checks every pixel, the index and the timestamp of each.
void CheckHundredFrames(const StreamCase& c) {
  CAPTURE(c.fourcc);
  CAPTURE(c.width);
  CAPTURE(c.padding);
  FakeV4l2Device fake;
  fake.config().formats = {c.fourcc};
  fake.config().sizes = {{c.width, c.height}};
  fake.config().stride_padding = c.padding;
  {
    V4l2Camera camera(fake);
    V4l2Options options;
    options.width = static_cast<std::int32_t>(c.width);
    options.height = static_cast<std::int32_t>(c.height);
    REQUIRE_MESSAGE(camera.Open(fake.config().path.c_str(), options).ok(), camera.error().reason);
    CHECK(camera.pixel_format() == c.expected);
    CHECK(camera.width() == static_cast<std::int32_t>(c.width));
    CHECK(camera.height() == static_cast<std::int32_t>(c.height));
    const std::int32_t row = c.expected == PixelFormat::kYuyv ? 2 * static_cast<std::int32_t>(c.width)
                                                              : static_cast<std::int32_t>(c.width);
    CHECK(camera.bytes_per_line() == row + static_cast<std::int32_t>(c.padding));
    CHECK(camera.buffer_count() == 4);
    CHECK(fake.live_mmaps() == 4);
    CHECK(fake.streaming());
    std::vector<std::uint8_t> storage(camera.frame_bytes());
    double previous = -1.0;
    int wrong_frames = 0;
    for (int i = 0; i < 100; ++i) {
      Frame frame;
      Status status;
      {
        NoHeapScope guard;  // the camera never allocates per frame (the fake neither, for raw)
        status = camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame);
      }
      REQUIRE_MESSAGE(status.ok(), camera.error().reason);
      CHECK(frame.index == i);
      CHECK(frame.image.data() == storage.data());
      CHECK(frame.image.width() == static_cast<std::int32_t>(c.width));
      CHECK(frame.image.height() == static_cast<std::int32_t>(c.height));
      CHECK(frame.image.stride_bytes() == static_cast<std::int32_t>(c.width));  // packed
      CHECK(frame.timestamp_s > previous);
      CHECK(frame.timestamp_s == doctest::Approx(1000.0 + i / 30.0).epsilon(1e-9));
      previous = frame.timestamp_s;
      if (CountWrongPixels(fake, frame, i) != 0) ++wrong_frames;
    }
    CHECK(wrong_frames == 0);
    CHECK(camera.driver_timestamps());
    CHECK(camera.error_frames() == 0);
    CHECK(camera.dropped_frames() == 0);
  }  // the destructor closes
  CheckNoLeaks(fake);
}

TEST_CASE("v4l2 camera: 100 GREY frames, packed and padded strides") {
  CheckHundredFrames({V4L2_PIX_FMT_GREY, PixelFormat::kGrey, 320, 240, 0});
  CheckHundredFrames({V4L2_PIX_FMT_GREY, PixelFormat::kGrey, 320, 240, 64});
  CheckHundredFrames({V4L2_PIX_FMT_GREY, PixelFormat::kGrey, 161, 121, 3});  // odd everything
}

TEST_CASE("v4l2 camera: 100 YUYV frames, packed and padded strides") {
  CheckHundredFrames({V4L2_PIX_FMT_YUYV, PixelFormat::kYuyv, 320, 240, 0});
  CheckHundredFrames({V4L2_PIX_FMT_YUYV, PixelFormat::kYuyv, 320, 240, 32});
  CheckHundredFrames({V4L2_PIX_FMT_YUYV, PixelFormat::kYuyv, 160, 120, 7});
}

TEST_CASE("v4l2 camera: frames from a list of images, sampled to the negotiated size") {
  FakeV4l2Device fake;
  fake.config().formats = {V4L2_PIX_FMT_GREY};
  fake.config().sizes = {{128, 96}};
  std::vector<std::vector<std::uint8_t>> images(3, std::vector<std::uint8_t>(64 * 48));
  for (int n = 0; n < 3; ++n) {
    for (int i = 0; i < 64 * 48; ++i) images[n][i] = static_cast<std::uint8_t>(n * 80 + i % 64);
  }
  fake.SetImages(images, 64, 48);
  V4l2Camera camera(fake);
  REQUIRE(camera.Open("/dev/video-fake").ok());
  std::vector<std::uint8_t> storage(camera.frame_bytes());
  for (int i = 0; i < 6; ++i) {
    Frame frame;
    REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
    // pixel (2x, 2y) of frame i is pixel (x, y) of image i mod 3
    CHECK(frame.image.at(0, 0) == images[i % 3][0]);
    CHECK(frame.image.at(2 * 10, 2 * 5) == images[i % 3][5 * 64 + 10]);
    CHECK(frame.image.at(127, 95) == images[i % 3][47 * 64 + 63]);
    CHECK(CountWrongPixels(fake, frame, i) == 0);
  }
  camera.Close();
  CheckNoLeaks(fake);
}

TEST_CASE("v4l2 camera: without driver timestamps the seam's monotonic clock is used") {
  FakeV4l2Device fake;
  fake.config().monotonic_timestamps = false;  // V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN, tv = 0
  V4l2Camera camera(fake);
  REQUIRE(camera.Open("/dev/video-fake").ok());
  std::vector<std::uint8_t> storage(camera.frame_bytes());
  double previous = 0.0;
  for (int i = 0; i < 5; ++i) {
    Frame frame;
    REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
    CHECK_FALSE(camera.driver_timestamps());
    // the fake's clock reads capture time + 2 ms at dequeue
    CHECK(frame.timestamp_s == doctest::Approx(1000.0 + i / 30.0 + 0.002).epsilon(1e-9));
    CHECK(frame.timestamp_s > previous);
    previous = frame.timestamp_s;
  }
}

TEST_CASE("v4l2 camera: a camera object can be reopened after Close") {
  FakeV4l2Device fake;
  V4l2Camera camera(fake);
  for (int round = 0; round < 3; ++round) {
    REQUIRE(camera.Open("/dev/video-fake").ok());
    std::vector<std::uint8_t> storage(camera.frame_bytes());
    Frame frame;
    REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
    CHECK(frame.index == 0);  // counts restart at each Open
    CHECK(FakeFrameOf(fake, frame.timestamp_s) == round);  // the fake's clock goes on
    CHECK(CountWrongPixels(fake, frame, round) == 0);
    camera.Close();
    CheckNoLeaks(fake);
  }
}

// What an example sees: any FrameSource.
std::int64_t CountFrames(port_file::FrameSource& source, Span<std::uint8_t> storage, int n) {
  Frame frame;
  std::int64_t last = -1;
  for (int i = 0; i < n; ++i) {
    if (!source.Next(storage, &frame).ok()) return -1;
    last = frame.index;
  }
  return last + 1;
}

TEST_CASE("v4l2 camera: used through the FrameSource interface") {
  FakeV4l2Device fake;
  fake.config().formats = {V4L2_PIX_FMT_YUYV};
  V4l2Camera camera(fake);
  REQUIRE(camera.Open("/dev/video-fake").ok());
  std::vector<std::uint8_t> storage(camera.frame_bytes());
  port_file::FrameSource& source = camera;
  CHECK(CountFrames(source, Span<std::uint8_t>(storage.data(), storage.size()), 12) == 12);
  CHECK(source.frame_count() == -1);
  CHECK(source.error().status.ok());
  fake.faults().unplug_at = fake.next_frame();
  CHECK(CountFrames(source, Span<std::uint8_t>(storage.data(), storage.size()), 1) == -1);
  CHECK(source.error().status == Status::Unavailable());
}

TEST_CASE("v4l2 camera: Camera() is NotFound until intrinsics are set") {
  FakeV4l2Device fake;
  V4l2Camera camera(fake);
  CHECK(camera.Camera().status() == Status::NotFound());
  CHECK(camera.frame_count() == -1);
  auto pinhole = PinholeCamera<float>::Create(300.f, 300.f, 160.f, 120.f, 320, 240);
  REQUIRE(pinhole.ok());
  camera.SetCamera(pinhole.value());
  REQUIRE(camera.Camera().ok());
  CHECK(camera.Camera().value().width() == 320);
}

}  // namespace
}  // namespace rbslam::test
