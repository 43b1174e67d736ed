// V4l2Camera against every fault the fake injects: the expected Status, a reason, and nothing
// leaked (no fd, mapping or buffer left on the fake) after each.
#include <doctest/doctest.h>
#include <linux/videodev2.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "v4l2_test_util.h"

namespace rbslam::test {
namespace {

using port_file::Frame;
using port_v4l2::V4l2Camera;
using port_v4l2::V4l2Options;

// Opens a camera on a fake prepared by `setup` and returns Open's status (camera closed).
template <typename Setup>
Status OpenWith(Setup setup, const char* expect_in_reason) {
  FakeV4l2Device fake;
  setup(fake);
  Status status;
  {
    V4l2Camera camera(fake);
    status = camera.Open("/dev/video-fake");
    CHECK_FALSE(camera.is_open());
    CHECK(camera.error().status == status);
    CHECK(std::strcmp(camera.error().file, "/dev/video-fake") == 0);
    INFO("reason: " << camera.error().reason);
    CHECK(std::strstr(camera.error().reason, expect_in_reason) != nullptr);
    CheckNoLeaks(fake);  // right after the failing Open, before the destructor
  }
  CheckNoLeaks(fake);
  return status;
}

struct Streaming {
  FakeV4l2Device fake;
  V4l2Camera camera{fake};
  std::vector<std::uint8_t> storage;
  Frame frame;

  explicit Streaming(V4l2Options options = V4l2Options{}) {
    REQUIRE(camera.Open("/dev/video-fake", options).ok());
    storage.resize(camera.frame_bytes());
  }
  Status Next() { return camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame); }
};

TEST_CASE("v4l2 faults: open errors") {
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().open_errno = ENOENT; }, "ENOENT") ==
        Status::NotFound());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.config().path = "/dev/video7"; }, "No such file") ==
        Status::NotFound());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().open_errno = EBUSY; }, "in use") ==
        Status::Unavailable());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().open_errno = EACCES; }, "EACCES") ==
        Status::FailedPrecondition());
}

TEST_CASE("v4l2 faults: not a V4L2 device, not a capture device, no streaming") {
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().querycap_errno = ENOTTY; },
                 "not a V4L2 device") == Status::FailedPrecondition());
  CHECK(OpenWith(
            [](FakeV4l2Device& f) {
              f.config().device_caps = V4L2_CAP_VIDEO_OUTPUT | V4L2_CAP_STREAMING;
            },
            "not a video capture device") == Status::FailedPrecondition());
  CHECK(OpenWith(
            [](FakeV4l2Device& f) {
              f.config().device_caps = V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_READWRITE;
            },
            "V4L2_CAP_STREAMING") == Status::FailedPrecondition());
  CHECK(OpenWith(
            [](FakeV4l2Device& f) {
              f.config().device_caps = V4L2_CAP_VIDEO_CAPTURE_MPLANE | V4L2_CAP_STREAMING;
            },
            "multi-planar capture only") == Status::FailedPrecondition());
}

TEST_CASE("v4l2 faults: format and buffer set-up") {
  CHECK(OpenWith([](FakeV4l2Device& f) { f.config().formats = {V4L2_PIX_FMT_H264}; },
                 "H264") == Status::NotFound());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().s_fmt_errno = EBUSY; }, "VIDIOC_S_FMT") ==
        Status::Unavailable());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().reqbufs_grant = 1; }, "granted 1 of 4") ==
        Status::ResourceExhausted());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().reqbufs_grant = 0; }, "granted 0 of 4") ==
        Status::ResourceExhausted());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().reqbufs_errno = ENOMEM; }, "ENOMEM") ==
        Status::ResourceExhausted());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().reqbufs_errno = EINVAL; }, "mmap") ==
        Status::FailedPrecondition());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().querybuf_errno = EINVAL; },
                 "VIDIOC_QUERYBUF") == Status::FailedPrecondition());
  for (int at = 0; at < 4; ++at) {  // the first, a middle and the last mmap
    CAPTURE(at);
    CHECK(OpenWith([at](FakeV4l2Device& f) { f.faults().mmap_fail_at = at; }, "mmap") ==
          Status::ResourceExhausted());
  }
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().streamon_errno = ENOSPC; },
                 "VIDIOC_STREAMON") == Status::ResourceExhausted());
  CHECK(OpenWith([](FakeV4l2Device& f) { f.faults().streamon_errno = EIO; },
                 "VIDIOC_STREAMON") == Status::DataLoss());
}

TEST_CASE("v4l2 faults: a driver granting fewer buffers than asked (>= 2) is accepted") {
  FakeV4l2Device fake;
  fake.faults().reqbufs_grant = 2;
  V4l2Camera camera(fake);
  REQUIRE(camera.Open("/dev/video-fake").ok());
  CHECK(camera.buffer_count() == 2);
  CHECK(fake.live_mmaps() == 2);
  std::vector<std::uint8_t> storage(camera.frame_bytes());
  for (int i = 0; i < 10; ++i) {
    Frame frame;
    REQUIRE(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame).ok());
    CHECK(CountWrongPixels(fake, frame, i) == 0);
  }
  camera.Close();
  CheckNoLeaks(fake);
}

TEST_CASE("v4l2 faults: poll timeout is Unavailable, the stream carries on") {
  Streaming s;
  s.fake.faults().poll_timeout_at = 3;
  for (int i = 0; i < 3; ++i) REQUIRE(s.Next().ok());
  CHECK(s.Next() == Status::Unavailable());
  CHECK(std::strstr(s.camera.error().reason, "timeout") != nullptr);
  REQUIRE(s.Next().ok());
  CHECK(s.frame.index == 3);
  CHECK(CountWrongPixels(s.fake, s.frame, 3) == 0);
  s.camera.Close();
  CheckNoLeaks(s.fake);
}

TEST_CASE("v4l2 faults: EINTR and EAGAIN are retried transparently") {
  Streaming s;
  s.fake.faults().poll_eintr_at = 1;
  s.fake.faults().dqbuf_eintr_at = 2;
  s.fake.faults().dqbuf_eagain_at = 3;
  for (int i = 0; i < 6; ++i) {
    REQUIRE_MESSAGE(s.Next().ok(), s.camera.error().reason);
    CHECK(s.frame.index == i);
    CHECK(CountWrongPixels(s.fake, s.frame, i) == 0);
  }
}

TEST_CASE("v4l2 faults: DQBUF EIO is DataLoss; the next call restarts the stream") {
  Streaming s;
  s.fake.faults().dqbuf_eio_at = 2;  // the fake then says EIO until STREAMOFF, like vb2
  REQUIRE(s.Next().ok());
  REQUIRE(s.Next().ok());
  CHECK(s.Next() == Status::DataLoss());
  CHECK(std::strstr(s.camera.error().reason, "EIO") != nullptr);
  CHECK(s.camera.stream_restarts() == 0);
  for (int i = 0; i < 6; ++i) {  // all 4 buffers are back in circulation after the restart
    REQUIRE_MESSAGE(s.Next().ok(), s.camera.error().reason);
    CHECK(s.frame.index == 2 + i);
    CHECK(FakeFrameOf(s.fake, s.frame.timestamp_s) == 3 + i);
    CHECK(CountWrongPixels(s.fake, s.frame, 3 + i) == 0);
  }
  CHECK(s.camera.stream_restarts() == 1);
  CHECK(s.camera.dropped_frames() == 1);
  CHECK(s.fake.live_mmaps() == 4);
  s.camera.Close();
  CheckNoLeaks(s.fake);
}

TEST_CASE("v4l2 faults: an unplug right after the restart that follows EIO is Unavailable") {
  Streaming s;
  s.fake.faults().dqbuf_eio_at = 1;
  REQUIRE(s.Next().ok());
  CHECK(s.Next() == Status::DataLoss());
  s.fake.faults().unplug_at = 2;  // fires on the next DQBUF, after the restart
  CHECK(s.Next() == Status::Unavailable());
  CHECK(s.Next() == Status::Unavailable());
  s.camera.Close();
  CheckNoLeaks(s.fake);
}

TEST_CASE("v4l2 faults: ENODEV mid-stream (unplugged) is Unavailable until Close") {
  Streaming s;
  s.fake.faults().unplug_at = 5;
  for (int i = 0; i < 5; ++i) REQUIRE(s.Next().ok());
  CHECK(s.Next() == Status::Unavailable());
  CHECK(std::strstr(s.camera.error().reason, "disconnected") != nullptr);
  CHECK(s.Next() == Status::Unavailable());  // stays lost, no more ioctls needed
  CHECK(s.camera.is_open());
  CHECK(s.fake.live_mmaps() == 4);
  s.camera.Close();
  CheckNoLeaks(s.fake);
  // the node is gone: reopening fails with NotFound
  CHECK(s.camera.Open("/dev/video-fake") == Status::NotFound());
  CheckNoLeaks(s.fake);
}

TEST_CASE("v4l2 faults: V4L2_BUF_FLAG_ERROR frames are skipped and counted") {
  Streaming s;
  s.fake.faults().error_frames = {2, 3, 7};
  std::vector<std::int64_t> delivered;
  for (int i = 0; i < 8; ++i) {
    REQUIRE(s.Next().ok());
    CHECK(s.frame.index == i);
    const std::int64_t k = FakeFrameOf(s.fake, s.frame.timestamp_s);
    CHECK(CountWrongPixels(s.fake, s.frame, k) == 0);
    delivered.push_back(k);
  }
  CHECK(delivered == std::vector<std::int64_t>{0, 1, 4, 5, 6, 8, 9, 10});
  CHECK(s.camera.error_frames() == 3);
  CHECK(s.camera.dropped_frames() == 0);  // flagged frames are not gaps in the sequence
}

TEST_CASE("v4l2 faults: a run of error frames ends in DataLoss, and the stream recovers") {
  Streaming s;
  for (std::int64_t k = 1; k <= 40; ++k) s.fake.faults().error_frames.insert(k);
  REQUIRE(s.Next().ok());
  CHECK(s.Next() == Status::DataLoss());
  CHECK(s.camera.error_frames() == V4l2Camera::kMaxSkippedFrames);
  CHECK(s.Next() == Status::DataLoss());  // frames 17..32 skipped
  REQUIRE(s.Next().ok());                 // 33..40 skipped, then frame 41
  CHECK(s.camera.error_frames() == 40);
  CHECK(FakeFrameOf(s.fake, s.frame.timestamp_s) == 41);
  CHECK(CountWrongPixels(s.fake, s.frame, 41) == 0);
  s.camera.Close();
  CheckNoLeaks(s.fake);
}

TEST_CASE("v4l2 faults: a short frame is DataLoss and its buffer is requeued") {
  Streaming s;
  s.fake.faults().short_frame_at = 1;
  REQUIRE(s.Next().ok());
  CHECK(s.Next() == Status::DataLoss());
  CHECK(std::strstr(s.camera.error().reason, "short frame") != nullptr);
  for (int i = 0; i < 8; ++i) REQUIRE(s.Next().ok());  // all 4 buffers still circulate
  CHECK(FakeFrameOf(s.fake, s.frame.timestamp_s) == 9);
}

TEST_CASE("v4l2 faults: storage too small is OutOfRange and dequeues nothing") {
  Streaming s;
  std::vector<std::uint8_t> small(s.camera.frame_bytes() - 1);
  const Frame before = s.frame;
  CHECK(s.camera.Next(Span<std::uint8_t>(small.data(), small.size()), &s.frame) ==
        Status::OutOfRange());
  CHECK(s.frame.image.data() == before.image.data());  // out untouched
  CHECK(s.fake.next_frame() == 0);
  CHECK(s.camera.Next(Span<std::uint8_t>(), &s.frame) == Status::OutOfRange());
  REQUIRE(s.Next().ok());
  CHECK(s.frame.index == 0);
}

TEST_CASE("v4l2 camera: state errors, bad options, Close idempotent, destructor closes") {
  FakeV4l2Device fake;
  {
    V4l2Camera camera(fake);
    Frame frame;
    std::vector<std::uint8_t> storage(16);
    CHECK(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame) ==
          Status::FailedPrecondition());
    camera.Close();  // before Open: harmless
    V4l2Options bad;
    bad.width = 0;
    CHECK(camera.Open("/dev/video-fake", bad) == Status::InvalidArgument());
    bad = V4l2Options{};
    bad.height = 100000;
    CHECK(camera.Open("/dev/video-fake", bad) == Status::InvalidArgument());
    bad = V4l2Options{};
    bad.buffer_count = 1;
    CHECK(camera.Open("/dev/video-fake", bad) == Status::InvalidArgument());
    bad.buffer_count = V4l2Camera::kMaxBuffers + 1;
    CHECK(camera.Open("/dev/video-fake", bad) == Status::InvalidArgument());
    bad = V4l2Options{};
    bad.timeout_ms = -1;
    CHECK(camera.Open("/dev/video-fake", bad) == Status::InvalidArgument());
    CHECK(camera.Open("") == Status::InvalidArgument());
    CHECK(camera.Open(nullptr) == Status::InvalidArgument());
    CHECK(fake.ioctl_calls() == 0);
    CheckNoLeaks(fake);

    REQUIRE(camera.Open("/dev/video-fake").ok());
    CHECK(camera.Open("/dev/video-fake") == Status::FailedPrecondition());
    CHECK(camera.is_open());  // the failed second Open left the stream alone
    CHECK(fake.open_fds() == 1);
    camera.Close();
    CheckNoLeaks(fake);
    camera.Close();
    camera.Close();
    CheckNoLeaks(fake);
    CHECK(camera.Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame) ==
          Status::FailedPrecondition());
    REQUIRE(camera.Open("/dev/video-fake").ok());
    CHECK(fake.live_mmaps() == 4);
  }  // destructor while streaming
  CheckNoLeaks(fake);
}

}  // namespace
}  // namespace rbslam::test
