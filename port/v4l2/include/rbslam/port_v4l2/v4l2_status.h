// How a V4L2 failure becomes a Status (the mapping is documented in port/v4l2/README.md):
//   ENOENT, ENXIO                      -> NotFound           (no such device node)
//   EBUSY, ENODEV, EAGAIN, ETIMEDOUT,
//   EINTR and anything else            -> Unavailable        (busy, unplugged, try again)
//   EACCES, EPERM, ENOTTY, EINVAL      -> FailedPrecondition (permissions, not a V4L2 device
//                                                             or an unsupported request)
//   EIO, EFAULT                        -> DataLoss           (transfer error, frame lost)
//   ENOMEM, ENOSPC                     -> ResourceExhausted  (no memory for the buffers)
// Conditions without an errno (not a capture device, no usable format, poll timeout, ...) are
// mapped where they are detected, in v4l2_camera.cc.
// Size: functions only.
#pragma once

#include "rbslam/base/status.h"

namespace rbslam::port_v4l2 {

/// Status for a positive errno value (`error` as returned negated by V4l2Syscalls).
Status StatusFromErrno(int error);

/// "ENOENT", "EBUSY", ... for the errno values this port meets; "E?" for any other value.
const char* ErrnoName(int error);

/// Writes the four-character code (e.g. "YUYV") of `fourcc` into out[0..4] (NUL-terminated);
/// non-printable bytes become '?'.
void FourCcToString(unsigned int fourcc, char out[5]);

}  // namespace rbslam::port_v4l2
