#include "rbslam/port_v4l2/v4l2_status.h"

#include <cerrno>

namespace rbslam::port_v4l2 {

Status StatusFromErrno(int error) {
  switch (error) {
    case ENOENT:
    case ENXIO:
      return Status::NotFound();
    case EACCES:
    case EPERM:
    case ENOTTY:
    case EINVAL:
      return Status::FailedPrecondition();
    case EIO:
    case EFAULT:
      return Status::DataLoss();
    case ENOMEM:
    case ENOSPC:
      return Status::ResourceExhausted();
    default:  // EBUSY, ENODEV, EAGAIN, ETIMEDOUT, EINTR, ...
      return Status::Unavailable();
  }
}

const char* ErrnoName(int error) {
  switch (error) {
    case ENOENT: return "ENOENT";
    case ENXIO: return "ENXIO";
    case ENODEV: return "ENODEV";
    case EBUSY: return "EBUSY";
    case EAGAIN: return "EAGAIN";
    case EINTR: return "EINTR";
    case ETIMEDOUT: return "ETIMEDOUT";
    case EACCES: return "EACCES";
    case EPERM: return "EPERM";
    case ENOTTY: return "ENOTTY";
    case EINVAL: return "EINVAL";
    case EIO: return "EIO";
    case EFAULT: return "EFAULT";
    case ENOMEM: return "ENOMEM";
    case ENOSPC: return "ENOSPC";
    case EBADF: return "EBADF";
    case EPIPE: return "EPIPE";
    default: return "E?";
  }
}

void FourCcToString(unsigned int fourcc, char out[5]) {
  for (int i = 0; i < 4; ++i) {
    const unsigned int c = (fourcc >> (8 * i)) & 0xFFu;
    out[i] = (c >= 0x20u && c < 0x7Fu) ? static_cast<char>(c) : '?';
  }
  out[4] = '\0';
}

}  // namespace rbslam::port_v4l2
