#include "rbslam/port_v4l2/v4l2_syscalls.h"

#include <fcntl.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>

namespace rbslam::port_v4l2 {
namespace {

int ResultOrErrno(int r) { return r < 0 ? -errno : r; }

class KernelSyscalls final : public V4l2Syscalls {
 public:
  int Open(const char* path, int flags) override {
    return ResultOrErrno(::open(path, flags | O_CLOEXEC));
  }
  int Close(int fd) override { return ResultOrErrno(::close(fd)); }
  int Ioctl(int fd, unsigned long request, void* arg) override {
    return ResultOrErrno(::ioctl(fd, request, arg));
  }
  int Mmap(std::size_t length, int prot, int flags, int fd, off_t offset, void** out) override {
    void* address = ::mmap(nullptr, length, prot, flags, fd, offset);
    if (address == MAP_FAILED) return -errno;
    *out = address;
    return 0;
  }
  int Munmap(void* address, std::size_t length) override {
    return ResultOrErrno(::munmap(address, length));
  }
  int Poll(struct pollfd* fds, nfds_t count, int timeout_ms) override {
    return ResultOrErrno(::poll(fds, count, timeout_ms));
  }
  double MonotonicNow() override {
    struct timespec ts {};
    ::clock_gettime(CLOCK_MONOTONIC, &ts);
    return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
  }
};

}  // namespace

V4l2Syscalls& KernelV4l2Syscalls() {
  static KernelSyscalls kernel;
  return kernel;
}

}  // namespace rbslam::port_v4l2
