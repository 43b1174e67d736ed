// The fake device enforces the kernel's rules, so a camera that releases things in the wrong
// order (or not at all) fails the tests; and its leak counters do see a leak.
#include <doctest/doctest.h>
#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <cerrno>

#include "v4l2_test_util.h"

namespace rbslam::test {
namespace {

struct Session {
  FakeV4l2Device fake;
  int fd = -1;
  void* address[2] = {nullptr, nullptr};
  std::size_t length[2] = {0, 0};

  // open, S_FMT GREY 160x120, REQBUFS 2, QUERYBUF + mmap both, QBUF both, STREAMON.
  void Start() {
    fd = fake.Open("/dev/video-fake", O_RDWR | O_NONBLOCK);
    REQUIRE(fd >= 0);
    v4l2_format fmt{};
    fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    fmt.fmt.pix.width = 160;
    fmt.fmt.pix.height = 120;
    fmt.fmt.pix.pixelformat = V4L2_PIX_FMT_GREY;
    REQUIRE(fake.Ioctl(fd, VIDIOC_S_FMT, &fmt) == 0);
    v4l2_requestbuffers req{};
    req.count = 2;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    REQUIRE(fake.Ioctl(fd, VIDIOC_REQBUFS, &req) == 0);
    REQUIRE(req.count == 2);
    for (std::uint32_t i = 0; i < 2; ++i) {
      v4l2_buffer buf{};
      buf.index = i;
      buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      buf.memory = V4L2_MEMORY_MMAP;
      REQUIRE(fake.Ioctl(fd, VIDIOC_QUERYBUF, &buf) == 0);
      length[i] = buf.length;
      REQUIRE(fake.Mmap(buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd, buf.m.offset,
                        &address[i]) == 0);
      REQUIRE(fake.Ioctl(fd, VIDIOC_QBUF, &buf) == 0);
      CHECK(fake.Ioctl(fd, VIDIOC_QBUF, &buf) == -EINVAL);  // already queued
    }
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    REQUIRE(fake.Ioctl(fd, VIDIOC_STREAMON, &type) == 0);
  }
};

int ReqBufs(FakeV4l2Device& fake, int fd, std::uint32_t count) {
  v4l2_requestbuffers req{};
  req.count = count;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  return fake.Ioctl(fd, VIDIOC_REQBUFS, &req);
}

TEST_CASE("fake v4l2: REQBUFS 0 while streaming or mapped is EBUSY, as in videobuf2") {
  Session s;
  s.Start();
  CHECK(ReqBufs(s.fake, s.fd, 0) == -EBUSY);  // streaming
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  REQUIRE(s.fake.Ioctl(s.fd, VIDIOC_STREAMOFF, &type) == 0);
  CHECK(ReqBufs(s.fake, s.fd, 0) == -EBUSY);  // still mapped
  CHECK(s.fake.Munmap(s.address[0], s.length[0] - 1) == -EINVAL);  // must match the mmap
  REQUIRE(s.fake.Munmap(s.address[0], s.length[0]) == 0);
  CHECK(s.fake.Munmap(s.address[0], s.length[0]) == -EINVAL);  // twice
  REQUIRE(s.fake.Munmap(s.address[1], s.length[1]) == 0);
  CHECK(ReqBufs(s.fake, s.fd, 0) == 0);
  REQUIRE(s.fake.Close(s.fd) == 0);
  CHECK(s.fake.Close(s.fd) == -EBADF);
  v4l2_capability cap{};
  CHECK(s.fake.Ioctl(s.fd, VIDIOC_QUERYCAP, &cap) == -EBADF);
  CheckNoLeaks(s.fake);
}

TEST_CASE("fake v4l2: the leak counters see what a careless user leaves behind") {
  Session s;
  s.Start();
  REQUIRE(s.fake.Close(s.fd) == 0);  // closed without munmap: the mappings live on
  CHECK(s.fake.open_fds() == 0);
  CHECK(s.fake.live_mmaps() == 2);
  CHECK(s.fake.allocated_buffers() == 2);
  REQUIRE(s.fake.Munmap(s.address[0], s.length[0]) == 0);
  REQUIRE(s.fake.Munmap(s.address[1], s.length[1]) == 0);
  CheckNoLeaks(s.fake);  // the last unmap frees the buffers (the kernel's refcount)
}

TEST_CASE("fake v4l2: DQBUF serves frames in order, with the kernel's flags") {
  Session s;
  s.Start();
  pollfd p{};
  p.fd = s.fd;
  p.events = POLLIN;
  v4l2_buffer buf{};
  for (std::uint32_t k = 0; k < 5; ++k) {
    REQUIRE(s.fake.Poll(&p, 1, 100) == 1);
    CHECK((p.revents & POLLIN) != 0);
    buf = v4l2_buffer{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    REQUIRE(s.fake.Ioctl(s.fd, VIDIOC_DQBUF, &buf) == 0);
    CHECK(buf.index == k % 2);  // FIFO over the two buffers
    CHECK(buf.sequence == k);
    CHECK(buf.bytesused == 160u * 120u);
    CHECK((buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC);
    CHECK(buf.timestamp.tv_sec == 1000 + static_cast<time_t>(k / 30));
    const auto* pixels = static_cast<const std::uint8_t*>(s.address[buf.index]);
    CHECK(pixels[161] == FakeV4l2Device::DefaultPattern(1, 1, k));
    if (k < 4) REQUIRE(s.fake.Ioctl(s.fd, VIDIOC_QBUF, &buf) == 0);
  }
  // one buffer still queued: take it; then nothing is queued
  v4l2_buffer other{};
  other.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  other.memory = V4L2_MEMORY_MMAP;
  REQUIRE(s.fake.Ioctl(s.fd, VIDIOC_DQBUF, &other) == 0);
  CHECK(other.sequence == 5);
  CHECK(s.fake.Ioctl(s.fd, VIDIOC_DQBUF, &other) == -EAGAIN);  // non-blocking fd
  CHECK(s.fake.Poll(&p, 1, 100) == 0);                        // the wait times out
}

}  // namespace
}  // namespace rbslam::test
