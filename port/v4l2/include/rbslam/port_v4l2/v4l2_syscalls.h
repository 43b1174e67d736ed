// V4l2Syscalls: the thin seam between the capture code and the kernel. V4l2Camera reaches the
// device only through these six calls (and a monotonic clock), so tests and the probe's hidden
// --fake mode can put an in-memory device (port/v4l2/testing/fake_v4l2_device.h) behind it.
//
// Convention: every call returns its libc result on success and -errno on failure (never reads
// or leaves `errno`): Open returns the fd (>= 0), Ioctl/Close/Munmap return 0 (or the ioctl's
// non-negative result), Poll returns the number of ready fds (0 = timeout), Mmap writes the
// address to *out and returns 0.
// Size: one vtable pointer (the real implementation has no state).
#pragma once

#include <poll.h>
#include <sys/types.h>

#include <cstddef>

namespace rbslam::port_v4l2 {

class V4l2Syscalls {
 public:
  V4l2Syscalls() = default;
  V4l2Syscalls(const V4l2Syscalls&) = delete;
  V4l2Syscalls& operator=(const V4l2Syscalls&) = delete;
  virtual ~V4l2Syscalls() = default;

  /// open(2): fd >= 0 or -errno.
  virtual int Open(const char* path, int flags) = 0;
  /// close(2): 0 or -errno.
  virtual int Close(int fd) = 0;
  /// ioctl(2) with a pointer argument: >= 0 or -errno.
  virtual int Ioctl(int fd, unsigned long request, void* arg) = 0;
  /// mmap(2) of `length` bytes at `offset` of `fd`: 0 and *out set, or -errno (*out untouched).
  virtual int Mmap(std::size_t length, int prot, int flags, int fd, off_t offset, void** out) = 0;
  /// munmap(2): 0 or -errno.
  virtual int Munmap(void* address, std::size_t length) = 0;
  /// poll(2): ready count (0 = timeout) or -errno.
  virtual int Poll(struct pollfd* fds, nfds_t count, int timeout_ms) = 0;
  /// CLOCK_MONOTONIC now [s] (the clock V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC refers to).
  virtual double MonotonicNow() = 0;
};

/// The real kernel: forwards to the libc functions. One static instance, stateless.
V4l2Syscalls& KernelV4l2Syscalls();

}  // namespace rbslam::port_v4l2
