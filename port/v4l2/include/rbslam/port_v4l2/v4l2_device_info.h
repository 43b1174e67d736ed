// What a V4L2 node says about itself: VIDIOC_QUERYCAP (driver, card, bus, capabilities), the
// capture formats of VIDIOC_ENUM_FMT and, per format, the frame sizes of
// VIDIOC_ENUM_FRAMESIZES. QueryV4l2Device opens the node, asks, and closes it again; the
// building blocks take an open fd (V4l2Camera::Open uses them).
// Capabilities: when the driver sets V4L2_CAP_DEVICE_CAPS, `effective_caps` is device_caps
// (this node), else capabilities (the whole device), as the V4L2 spec asks.
// Sizes: V4l2Capabilities 100 B, V4l2FrameSizes 164 B, V4l2FormatInfo 208 B, V4l2DeviceInfo
// 6760 B (32 formats; keep it out of small stacks).
#pragma once

#include <cstdint>

#include "rbslam/base/status.h"
#include "rbslam/port_file/read_error.h"
#include "rbslam/port_v4l2/v4l2_syscalls.h"

namespace rbslam::port_v4l2 {

struct V4l2Capabilities {
  char driver[17] = {};         ///< driver name, NUL-terminated (e.g. "uvcvideo")
  char card[33] = {};           ///< device name (e.g. "HD Webcam")
  char bus_info[33] = {};       ///< bus location (e.g. "usb-0000:00:14.0-1")
  std::uint32_t version = 0;    ///< kernel/driver version (KERNEL_VERSION(a, b, c)) [-]
  std::uint32_t capabilities = 0;   ///< V4L2_CAP_* of the whole device [bit set]
  std::uint32_t device_caps = 0;    ///< V4L2_CAP_* of this node (0 without V4L2_CAP_DEVICE_CAPS)
  std::uint32_t effective_caps = 0; ///< the set that applies to this node [bit set]

  [[nodiscard]] bool can_capture() const;  ///< V4L2_CAP_VIDEO_CAPTURE in effective_caps
  [[nodiscard]] bool can_stream() const;   ///< V4L2_CAP_STREAMING in effective_caps
};

struct V4l2FrameSize {
  std::uint32_t width = 0;   ///< [px]
  std::uint32_t height = 0;  ///< [px]
};

/// VIDIOC_ENUM_FRAMESIZES for one format.
struct V4l2FrameSizes {
  static constexpr std::uint32_t kMaxDiscrete = 16;
  enum class Kind : std::uint8_t { kNotOffered, kDiscrete, kStepwise, kContinuous };
  Kind kind = Kind::kNotOffered;   ///< what the driver reported
  std::uint32_t count = 0;         ///< discrete sizes stored (<= kMaxDiscrete) [-]
  bool truncated = false;          ///< the driver offered more than kMaxDiscrete sizes
  V4l2FrameSize discrete[kMaxDiscrete];  ///< kDiscrete: the sizes
  V4l2FrameSize min;               ///< kStepwise/kContinuous: smallest [px]
  V4l2FrameSize max;               ///< kStepwise/kContinuous: largest [px]
  V4l2FrameSize step;              ///< kStepwise/kContinuous: increments [px]
};

struct V4l2FormatInfo {
  std::uint32_t fourcc = 0;     ///< V4L2_PIX_FMT_* (e.g. V4L2_PIX_FMT_YUYV)
  std::uint32_t flags = 0;      ///< V4L2_FMT_FLAG_* (compressed, emulated, ...)
  char description[33] = {};    ///< the driver's name for it, NUL-terminated
  V4l2FrameSizes sizes;         ///< frame sizes (filled by QueryV4l2Device only)
};

struct V4l2DeviceInfo {
  static constexpr std::uint32_t kMaxFormats = 32;
  V4l2Capabilities caps;                ///< VIDIOC_QUERYCAP
  std::uint32_t format_count = 0;       ///< formats stored [-]
  V4l2FormatInfo formats[kMaxFormats];  ///< VIDIOC_ENUM_FMT, in the driver's order
};
static_assert(sizeof(V4l2FormatInfo) <= 208, "V4l2FormatInfo budget");
static_assert(sizeof(V4l2DeviceInfo) <= 6760, "V4l2DeviceInfo budget");

/// VIDIOC_QUERYCAP on `fd`. A failing ioctl (ENOTTY, EINVAL: not a V4L2 node) is
/// FailedPrecondition; the capture/streaming checks are left to the caller.
Status QueryCapabilities(V4l2Syscalls& sys, int fd, V4l2Capabilities* out,
                         port_file::ReadError* error);

/// VIDIOC_ENUM_FMT (V4L2_BUF_TYPE_VIDEO_CAPTURE) until the driver says EINVAL (or kMaxFormats);
/// with `with_sizes` also VIDIOC_ENUM_FRAMESIZES per format.
Status EnumerateFormats(V4l2Syscalls& sys, int fd, bool with_sizes, V4l2DeviceInfo* out,
                        port_file::ReadError* error);

/// Opens `path`, queries capabilities, formats and frame sizes, closes it. Does not require a
/// capture device (the probe prints whatever it finds). Errors per v4l2_status.h.
Status QueryV4l2Device(V4l2Syscalls& sys, const char* path, V4l2DeviceInfo* out,
                       port_file::ReadError* error);

}  // namespace rbslam::port_v4l2
