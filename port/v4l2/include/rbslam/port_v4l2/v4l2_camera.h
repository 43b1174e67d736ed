// V4l2Camera: a Linux V4L2 video-capture node as a port_file::FrameSource (8-bit grey frames
// in caller storage, the driver's timestamps), streaming through mmap'ed buffers.
//
//   V4l2Camera camera;                       // the real kernel; tests pass a FakeV4l2Device
//   V4l2Options options;  options.width = 640;  options.height = 480;
//   if (!camera.Open("/dev/video0", options).ok()) puts(camera.error().reason);
//   std::vector<std::uint8_t> storage(camera.frame_bytes());
//   port_file::Frame frame;
//   while (camera.Next(storage, &frame).ok()) { ... frame.image, frame.timestamp_s ... }
//
// Open: VIDIOC_QUERYCAP (V4L2_CAP_VIDEO_CAPTURE and V4L2_CAP_STREAMING needed, from device_caps
// when V4L2_CAP_DEVICE_CAPS is set), VIDIOC_ENUM_FMT, VIDIOC_S_FMT with the first format that
// the driver offers and accepts in the order [options.format,] GREY, YUYV, MJPEG; the size,
// stride (bytesperline) and image size the driver returns are the ones used. Then
// VIDIOC_REQBUFS (V4L2_MEMORY_MMAP, options.buffer_count, at least 2 granted), QUERYBUF + mmap
// per buffer, QBUF all, STREAMON.
// Next: poll (options.timeout_ms), DQBUF, convert (GREY copy, YUYV's Y bytes, MJPEG decoded),
// re-QBUF; after a DQBUF EIO (videobuf2's queue error) the next call restarts the stream.
// Frames flagged V4L2_BUF_FLAG_ERROR are skipped and counted (error_frames()); EINTR
// is retried, EAGAIN polls again. Timestamp: the buffer's timeval when the driver flags it
// V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC (CLOCK_MONOTONIC), else MonotonicNow() at dequeue.
// Close: STREAMOFF, munmap all, REQBUFS 0, close; idempotent; the destructor calls it. Every
// failing Open undoes what it did before returning (no fd or mapping survives an error).
// Errors: see v4l2_status.h and port/v4l2/README.md; error() has the reason.
// Not thread-safe. Size: 7464 B on x86-64 (V4l2DeviceInfo 6760 B, 16 buffer slots, the
// 128-byte device path, ReadError, intrinsics, port_file::ImageDecoder whose row buffer for
// MJPEG lives on the heap, allocated at the first MJPEG frame and reused).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/geometry/pinhole_camera.h"
#include "rbslam/port_file/frame_source.h"
#include "rbslam/port_file/image_reader.h"
#include "rbslam/port_v4l2/v4l2_device_info.h"
#include "rbslam/port_v4l2/v4l2_syscalls.h"

namespace rbslam::port_v4l2 {

enum class PixelFormat : std::uint8_t {
  kAuto = 0,  ///< the first of GREY, YUYV, MJPEG the driver offers
  kGrey,      ///< V4L2_PIX_FMT_GREY
  kYuyv,      ///< V4L2_PIX_FMT_YUYV (grey = Y)
  kMjpeg,     ///< V4L2_PIX_FMT_MJPEG (decoded to grey)
};

/// "auto", "GREY", "YUYV", "MJPEG".
const char* PixelFormatName(PixelFormat format);
/// V4L2_PIX_FMT_* of a format (0 for kAuto).
std::uint32_t PixelFormatFourCc(PixelFormat format);
/// The format of a fourcc (kAuto when it is none of the three).
PixelFormat PixelFormatFromFourCc(std::uint32_t fourcc);

struct V4l2Options {
  std::int32_t width = 640;                ///< requested width [px] (driver may change it)
  std::int32_t height = 480;               ///< requested height [px] (driver may change it)
  PixelFormat format = PixelFormat::kAuto; ///< tried first when the driver offers it
  std::uint32_t buffer_count = 4;          ///< mmap buffers requested [-], 2..kMaxBuffers
  std::int32_t timeout_ms = 2000;          ///< Next(): longest wait for a frame [ms], >= 0
};

class V4l2Camera final : public port_file::FrameSource {
 public:
  static constexpr std::uint32_t kMaxBuffers = 16;       ///< buffer slots [-]
  static constexpr std::uint32_t kMinBuffers = 2;        ///< fewer granted: ResourceExhausted
  static constexpr std::int32_t kMaxDimension = 16384;   ///< largest accepted width/height [px]
  static constexpr std::uint32_t kMaxSkippedFrames = 16; ///< error frames in a row per Next

  explicit V4l2Camera(V4l2Syscalls& sys = KernelV4l2Syscalls());
  ~V4l2Camera() override;

  /// Opens and starts streaming `device_path` (copied). FailedPrecondition when already open;
  /// InvalidArgument for bad options; otherwise the errno mapping (README).
  [[nodiscard]] Status Open(const char* device_path, const V4l2Options& options = V4l2Options{});
  /// Stops streaming and releases buffers, mappings and the fd. Safe to call at any time.
  void Close();
  [[nodiscard]] bool is_open() const { return fd_ >= 0; }

  // FrameSource.
  /// OutOfRange when storage < frame_bytes() (nothing dequeued); FailedPrecondition when not
  /// open; Unavailable on timeout or a lost device (ENODEV: every later call fails too);
  /// DataLoss on EIO (the next call restarts the stream: STREAMOFF, requeue, STREAMON), a
  /// short or undecodable frame (the stream stays usable).
  [[nodiscard]] Status Next(Span<std::uint8_t> storage, port_file::Frame* out) override;
  /// The intrinsics given to SetCamera; NotFound before.
  [[nodiscard]] Result<PinholeCamera<float>> Camera() const override;
  [[nodiscard]] std::int64_t frame_count() const override { return -1; }
  [[nodiscard]] const port_file::ReadError& error() const override { return error_; }

  /// Intrinsics at the delivered resolution (a V4L2 driver does not know them).
  void SetCamera(const PinholeCamera<float>& camera);

  // Negotiated stream (valid while open).
  [[nodiscard]] std::int32_t width() const { return width_; }              ///< [px]
  [[nodiscard]] std::int32_t height() const { return height_; }            ///< [px]
  [[nodiscard]] std::int32_t bytes_per_line() const { return stride_; }    ///< [bytes] (0 MJPEG)
  [[nodiscard]] std::uint32_t image_bytes() const { return size_image_; }  ///< sizeimage [bytes]
  [[nodiscard]] PixelFormat pixel_format() const { return format_; }
  [[nodiscard]] std::uint32_t buffer_count() const { return buffer_count_; }  ///< granted [-]
  /// Storage Next() needs: width * height [bytes].
  [[nodiscard]] std::size_t frame_bytes() const;
  [[nodiscard]] const V4l2Capabilities& capabilities() const { return info_.caps; }
  /// The formats VIDIOC_ENUM_FMT listed at Open (without frame sizes).
  [[nodiscard]] const V4l2DeviceInfo& device_info() const { return info_; }

  // Counters since Open.
  [[nodiscard]] std::uint64_t error_frames() const { return error_frames_; }   ///< skipped [-]
  /// Frames lost: gaps in the driver's sequence numbers, plus one per DQBUF EIO [-].
  [[nodiscard]] std::uint64_t dropped_frames() const { return dropped_frames_; }
  /// Stream restarts after a DQBUF EIO [-].
  [[nodiscard]] std::uint64_t stream_restarts() const { return restarts_; }
  /// True when the last delivered frame had a driver CLOCK_MONOTONIC timestamp.
  [[nodiscard]] bool driver_timestamps() const { return driver_timestamps_; }

 private:
  struct Buffer {
    void* address = nullptr;  ///< mmap'ed start (nullptr: not mapped)
    std::size_t length = 0;   ///< mapped length [bytes]
  };

  Status Fail(Status status, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
  Status FailErrno(int error, const char* what);
  Status NegotiateFormat(const V4l2Options& options);
  Status TrySetFormat(PixelFormat format, const V4l2Options& options, bool* accepted);
  Status SetUpBuffers(std::uint32_t requested);
  Status Convert(const Buffer& buffer, std::uint32_t bytes_used, Span<std::uint8_t> storage);
  Status Requeue(std::uint32_t index);
  Status RestartStream();
  void ReleaseAll();

  V4l2Syscalls* sys_;
  port_file::ReadError error_;
  char path_[128] = {};
  int fd_ = -1;
  bool streaming_ = false;
  bool buffers_requested_ = false;
  bool lost_ = false;
  bool restart_ = false;  ///< DQBUF said EIO: STREAMOFF, requeue, STREAMON before the next wait
  std::int32_t width_ = 0;
  std::int32_t height_ = 0;
  std::int32_t stride_ = 0;
  std::uint32_t size_image_ = 0;
  PixelFormat format_ = PixelFormat::kAuto;
  std::uint32_t buffer_count_ = 0;
  std::int32_t timeout_ms_ = 0;
  Buffer buffers_[kMaxBuffers];
  std::int64_t delivered_ = 0;
  std::uint64_t error_frames_ = 0;
  std::uint64_t dropped_frames_ = 0;
  std::uint64_t restarts_ = 0;
  std::int64_t last_sequence_ = -1;
  bool driver_timestamps_ = false;
  bool has_camera_ = false;
  PinholeCamera<float> camera_;
  V4l2DeviceInfo info_;
  port_file::ImageDecoder decoder_;  ///< MJPEG: row buffers reused from frame to frame
};
static_assert(sizeof(V4l2Camera) <= 7464, "V4l2Camera budget");

}  // namespace rbslam::port_v4l2
