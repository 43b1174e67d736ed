// FakeV4l2Device: an in-memory V4L2 capture node behind the V4l2Syscalls seam, for the tests
// and the probe's hidden --fake mode. It implements what V4l2Camera and the probe use:
// open/close, QUERYCAP, ENUM_FMT, ENUM_FRAMESIZES, S_FMT/G_FMT, REQBUFS, QUERYBUF, QBUF,
// DQBUF, STREAMON/STREAMOFF, mmap/munmap and poll, with videobuf2's rules that catch misuse:
// REQBUFS while streaming is EBUSY, QBUF of a queued buffer is EINVAL, munmap must match an
// mmap exactly, a closed fd is EBADF, buffers live until their last unmap. REQBUFS 0 while
// buffers are mapped is EBUSY too (older kernels; current ones orphan the buffers): the fake
// insists on the order that works on every kernel.
//
// Frames: frame k (k = 0, 1, ... over the device's life, so time never goes back across
// STREAMOFF/STREAMON) is the pattern (or image k mod n of a list, sampled nearest-neighbour to
// the negotiated size) written at DQBUF time in the negotiated format: GREY (rows of
// bytesperline = width + stride_padding, padding bytes 0xEE), YUYV (Y from the image,
// U = 0x5A, V = 0xC8, same padding) or MJPEG (libjpeg, YCbCr 4:2:2 like UVC cameras, quality
// Config::jpeg_quality). Timestamps first_timestamp_s + k * frame_period_s, flagged
// V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC (or _UNKNOWN, Config::monotonic_timestamps); the buffer's
// sequence counts from 0 at each STREAMON.
//
// Faults (Faults, all off by default) are injected on demand; "at frame k" ones fire once,
// when frame k is next. open_fds() and live_mmaps() let tests assert nothing leaked.
// Not thread-safe. Heap: yes (a test double; buffers are std::vector).
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <set>
#include <string>
#include <vector>

#include "rbslam/port_v4l2/v4l2_device_info.h"
#include "rbslam/port_v4l2/v4l2_syscalls.h"

namespace rbslam::port_v4l2::testing {

struct FakeConfig {
  std::string path = "/dev/video-fake";  ///< the only path Open accepts
  std::string driver = "fake_v4l2";      ///< QUERYCAP driver
  std::string card = "rbslam fake camera";  ///< QUERYCAP card
  std::uint32_t capabilities = 0;  ///< QUERYCAP capabilities (0: capture|streaming|device_caps)
  std::uint32_t device_caps = 0;   ///< QUERYCAP device_caps (0: capture|streaming)
  std::vector<std::uint32_t> formats;  ///< ENUM_FMT order (empty: GREY, YUYV, MJPEG)
  std::vector<V4l2FrameSize> sizes;    ///< discrete sizes (empty: 160x120, 320x240, 640x480)
  /// ENUM_FRAMESIZES reports one stepwise range sizes.front() .. sizes.back() in steps of
  /// 16 x 8 px, and S_FMT clamps the request into it (rounded down to a step).
  bool stepwise_sizes = false;
  bool enum_framesizes = true;         ///< false: ENUM_FRAMESIZES is not implemented (ENOTTY)
  std::uint32_t stride_padding = 0;    ///< extra bytes at the end of each GREY/YUYV row
  double first_timestamp_s = 1000.0;   ///< timestamp of frame 0 [s]
  double frame_period_s = 1.0 / 30.0;  ///< [s]
  bool monotonic_timestamps = true;    ///< flag V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC (else UNKNOWN)
  int jpeg_quality = 95;               ///< MJPEG encoder quality [1, 100]
  std::uint32_t max_buffers = 8;       ///< REQBUFS grants at most this many [-]
};

struct FakeFaults {
  int open_errno = 0;            ///< Open fails with this errno (ENOENT, EBUSY, EACCES)
  int querycap_errno = 0;        ///< QUERYCAP fails with this errno (ENOTTY: not V4L2)
  bool refuse_all_formats = false;  ///< S_FMT substitutes a format nobody asked for ('RGB3')
  std::uint32_t refuse_format = 0;  ///< S_FMT substitutes the next listed format for this one
  V4l2FrameSize force_size{0, 0};   ///< nonzero: S_FMT returns this size whatever is asked
  bool bad_bytesperline = false;    ///< S_FMT returns bytesperline < the row size
  int s_fmt_errno = 0;              ///< S_FMT fails with this errno (EBUSY)
  int reqbufs_grant = -1;           ///< >= 0: REQBUFS grants this many buffers (e.g. 1)
  int reqbufs_errno = 0;            ///< REQBUFS (count > 0) fails with this errno (ENOMEM)
  int querybuf_errno = 0;           ///< QUERYBUF fails with this errno
  int mmap_fail_at = -1;            ///< the n-th mmap call (0-based) fails with ENOMEM
  int streamon_errno = 0;           ///< STREAMON fails with this errno (ENOSPC: bandwidth)
  std::int64_t poll_timeout_at = -1;  ///< poll returns 0 (timeout) once when frame k is next
  std::int64_t poll_eintr_at = -1;    ///< poll returns EINTR once when frame k is next
  std::int64_t dqbuf_eintr_at = -1;   ///< DQBUF returns EINTR once when frame k is next
  std::int64_t dqbuf_eagain_at = -1;  ///< DQBUF returns EAGAIN once (spurious wake-up)
  std::int64_t dqbuf_eio_at = -1;     ///< frame k is lost and DQBUF says EIO until STREAMOFF
  std::int64_t unplug_at = -1;        ///< device gone (ENODEV) when frame k is next
  std::set<std::int64_t> error_frames;  ///< frames delivered with V4L2_BUF_FLAG_ERROR
  std::int64_t short_frame_at = -1;   ///< frame k has bytesused = half of it
  std::int64_t corrupt_jpeg_at = -1;  ///< MJPEG frame k is garbage
  std::int64_t small_jpeg_at = -1;    ///< MJPEG frame k is a valid JPEG 16 px narrower
};

class FakeV4l2Device final : public V4l2Syscalls {
 public:
  using Pattern = std::function<std::uint8_t(std::int32_t x, std::int32_t y, std::int64_t frame)>;

  FakeV4l2Device();
  ~FakeV4l2Device() override;

  FakeConfig& config() { return config_; }
  const FakeConfig& config() const { return config_; }
  FakeFaults& faults() { return faults_; }

  /// The default pattern: a moving diagonal ramp, (x + 2y + 3k) mod 251.
  static std::uint8_t DefaultPattern(std::int32_t x, std::int32_t y, std::int64_t frame);
  void SetPattern(Pattern pattern);
  /// Frames cycle through these packed grey images (sampled to the negotiated size).
  void SetImages(std::vector<std::vector<std::uint8_t>> images, std::int32_t width,
                 std::int32_t height);
  /// Grey value of frame k at (x, y) of the negotiated size (what GREY/YUYV deliver exactly).
  std::uint8_t ExpectedPixel(std::int64_t frame, std::int32_t x, std::int32_t y) const;

  // Introspection.
  int open_fds() const { return static_cast<int>(fds_.size()); }
  int live_mmaps() const { return static_cast<int>(mappings_.size()); }
  bool streaming() const { return streaming_; }
  std::uint32_t allocated_buffers() const { return static_cast<std::uint32_t>(buffers_.size()); }
  std::int64_t next_frame() const { return next_frame_; }  ///< over the device's life
  std::uint32_t width() const { return width_; }
  std::uint32_t height() const { return height_; }
  std::uint32_t bytes_per_line() const { return bytes_per_line_; }
  std::uint32_t pixel_format() const { return pixel_format_; }
  /// Pixel formats asked for in S_FMT, in call order.
  const std::vector<std::uint32_t>& s_fmt_requests() const { return s_fmt_requests_; }
  /// Total ioctl calls, and the ones made on fds that were already closed.
  int ioctl_calls() const { return ioctl_calls_; }

  // V4l2Syscalls.
  int Open(const char* path, int flags) override;
  int Close(int fd) override;
  int Ioctl(int fd, unsigned long request, void* arg) override;
  int Mmap(std::size_t length, int prot, int flags, int fd, off_t offset, void** out) override;
  int Munmap(void* address, std::size_t length) override;
  int Poll(struct pollfd* fds, nfds_t count, int timeout_ms) override;
  double MonotonicNow() override { return now_s_; }

 private:
  struct FdState {
    int fd;
    bool nonblocking;
  };
  struct Mapping {
    void* address;
    std::size_t length;
  };
  struct Buffer {
    std::vector<std::uint8_t> memory;
    bool queued = false;
  };

  const FdState* Find(int fd) const;
  std::uint32_t Caps() const;
  std::uint32_t DeviceCaps() const;
  const std::vector<std::uint32_t>& Formats() const;
  const std::vector<V4l2FrameSize>& Sizes() const;
  int SetFormat(void* arg);
  int RequestBuffers(int fd, void* arg);
  int Dequeue(const FdState& fd, void* arg);
  std::size_t RenderFrame(std::int64_t frame, std::vector<std::uint8_t>* memory);

  FakeConfig config_;
  FakeFaults faults_;
  Pattern pattern_;
  std::vector<std::vector<std::uint8_t>> images_;
  std::int32_t image_width_ = 0;
  std::int32_t image_height_ = 0;

  std::vector<FdState> fds_;
  int next_fd_ = 100;
  int owner_fd_ = -1;  ///< fd that allocated the buffers (-1: none)
  std::vector<Buffer> buffers_;
  std::deque<std::uint32_t> queue_;
  std::vector<Mapping> mappings_;
  int mmap_calls_ = 0;
  bool streaming_ = false;
  bool gone_ = false;
  std::uint32_t width_ = 0;
  std::uint32_t height_ = 0;
  std::uint32_t bytes_per_line_ = 0;
  std::uint32_t size_image_ = 0;
  std::uint32_t pixel_format_ = 0;
  std::int64_t next_frame_ = 0;     ///< frames captured since the device was created
  std::int64_t sequence_base_ = 0;  ///< next_frame_ at the last STREAMON
  bool queue_error_ = false;        ///< after an EIO fault: DQBUF says EIO until STREAMOFF
  double now_s_ = 0.0;
  std::vector<std::uint32_t> s_fmt_requests_;
  int ioctl_calls_ = 0;
};

}  // namespace rbslam::port_v4l2::testing
