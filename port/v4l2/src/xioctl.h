// Internal: an ioctl through the seam, retried while the kernel says EINTR (a signal arrived
// before the driver did anything), at most kMaxEintrRetries times.
#pragma once

#include <cerrno>

#include "rbslam/port_v4l2/v4l2_syscalls.h"

namespace rbslam::port_v4l2::internal {

inline constexpr int kMaxEintrRetries = 16;

inline int XIoctl(V4l2Syscalls& sys, int fd, unsigned long request, void* arg) {
  int r = sys.Ioctl(fd, request, arg);
  for (int i = 0; i < kMaxEintrRetries && r == -EINTR; ++i) r = sys.Ioctl(fd, request, arg);
  return r;
}

}  // namespace rbslam::port_v4l2::internal
