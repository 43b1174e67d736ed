#include "rbslam/port_v4l2/v4l2_device_info.h"

#include <fcntl.h>
#include <linux/videodev2.h>

#include <cerrno>
#include <cstring>

#include "rbslam/port_v4l2/v4l2_status.h"
#include "xioctl.h"

namespace rbslam::port_v4l2 {
namespace {

template <std::size_t N, std::size_t M>
void CopyName(char (&dst)[N], const std::uint8_t (&src)[M]) {
  static_assert(N == M + 1, "one byte for the NUL");
  std::memcpy(dst, src, M);
  dst[M] = '\0';
}

void EnumerateFrameSizes(V4l2Syscalls& sys, int fd, std::uint32_t fourcc, V4l2FrameSizes* out) {
  *out = V4l2FrameSizes{};
  // Discrete lists are bounded by kMaxDiscrete + 1 queries (the +1 tells "truncated").
  for (std::uint32_t index = 0; index <= V4l2FrameSizes::kMaxDiscrete; ++index) {
    struct v4l2_frmsizeenum size {};
    size.index = index;
    size.pixel_format = fourcc;
    if (internal::XIoctl(sys, fd, VIDIOC_ENUM_FRAMESIZES, &size) < 0) return;  // end or none
    if (size.type == V4L2_FRMSIZE_TYPE_DISCRETE) {
      out->kind = V4l2FrameSizes::Kind::kDiscrete;
      if (index == V4l2FrameSizes::kMaxDiscrete) {
        out->truncated = true;
        return;
      }
      out->discrete[out->count++] = {size.discrete.width, size.discrete.height};
      continue;
    }
    out->kind = size.type == V4L2_FRMSIZE_TYPE_STEPWISE ? V4l2FrameSizes::Kind::kStepwise
                                                         : V4l2FrameSizes::Kind::kContinuous;
    out->min = {size.stepwise.min_width, size.stepwise.min_height};
    out->max = {size.stepwise.max_width, size.stepwise.max_height};
    out->step = {size.stepwise.step_width, size.stepwise.step_height};
    return;  // stepwise/continuous: index 0 is the only entry
  }
}

}  // namespace

bool V4l2Capabilities::can_capture() const {
  return (effective_caps & V4L2_CAP_VIDEO_CAPTURE) != 0;
}
bool V4l2Capabilities::can_stream() const { return (effective_caps & V4L2_CAP_STREAMING) != 0; }

Status QueryCapabilities(V4l2Syscalls& sys, int fd, V4l2Capabilities* out,
                         port_file::ReadError* error) {
  struct v4l2_capability cap {};
  const int r = internal::XIoctl(sys, fd, VIDIOC_QUERYCAP, &cap);
  if (r < 0) {
    const int e = -r;
    // ENOTTY/EINVAL: the node does not speak V4L2 at all.
    const Status status = (e == ENOTTY || e == EINVAL) ? Status::FailedPrecondition()
                                                        : StatusFromErrno(e);
    return error->Set(status, 0, "VIDIOC_QUERYCAP failed: %s (%s)%s", std::strerror(e),
                      ErrnoName(e), status == Status::FailedPrecondition() ? ": not a V4L2 device" : "");
  }
  V4l2Capabilities caps;
  CopyName(caps.driver, cap.driver);
  CopyName(caps.card, cap.card);
  CopyName(caps.bus_info, cap.bus_info);
  caps.version = cap.version;
  caps.capabilities = cap.capabilities;
  caps.device_caps = (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : 0;
  caps.effective_caps =
      (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0 ? cap.device_caps : cap.capabilities;
  *out = caps;
  return Status::Ok();
}

Status EnumerateFormats(V4l2Syscalls& sys, int fd, bool with_sizes, V4l2DeviceInfo* out,
                        port_file::ReadError* error) {
  out->format_count = 0;
  for (std::uint32_t index = 0; index < V4l2DeviceInfo::kMaxFormats; ++index) {
    struct v4l2_fmtdesc desc {};
    desc.index = index;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    const int r = internal::XIoctl(sys, fd, VIDIOC_ENUM_FMT, &desc);
    if (r == -EINVAL) break;  // the end of the list
    if (r < 0) {
      return error->Set(StatusFromErrno(-r), 0, "VIDIOC_ENUM_FMT #%u failed: %s (%s)", index,
                        std::strerror(-r), ErrnoName(-r));
    }
    V4l2FormatInfo& format = out->formats[out->format_count++];
    format = V4l2FormatInfo{};
    format.fourcc = desc.pixelformat;
    format.flags = desc.flags;
    CopyName(format.description, desc.description);
    if (with_sizes) EnumerateFrameSizes(sys, fd, desc.pixelformat, &format.sizes);
  }
  return Status::Ok();
}

Status QueryV4l2Device(V4l2Syscalls& sys, const char* path, V4l2DeviceInfo* out,
                       port_file::ReadError* error) {
  error->Clear();
  error->file = path;
  const int fd = sys.Open(path, O_RDWR | O_NONBLOCK);
  if (fd < 0) {
    return error->Set(StatusFromErrno(-fd), 0, "cannot open: %s (%s)", std::strerror(-fd),
                      ErrnoName(-fd));
  }
  Status status = QueryCapabilities(sys, fd, &out->caps, error);
  if (status.ok()) status = EnumerateFormats(sys, fd, /*with_sizes=*/true, out, error);
  (void)sys.Close(fd);
  return status;
}

}  // namespace rbslam::port_v4l2
