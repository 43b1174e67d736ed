// FrameSource: the one interface every image input implements (a folder of images, the TUM,
// EuRoC and Tsukuba layouts in port/file; a V4L2 camera in port/v4l2), so every example takes
// any of them. A source writes 8-bit grey frames into caller storage and never allocates per
// frame.
//   Next(): NotFound at the end of the sequence (a camera: never), Unavailable / DataLoss /
//   OutOfRange (frame larger than the storage) otherwise, with error() saying where and why.
// Size: the interface is one vtable pointer; implementations document their own.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/pinhole_camera.h"
#include "rbslam/port_file/read_error.h"
#include "rbslam/vision/image_view.h"

namespace rbslam::port_file {

/// One frame as a source delivers it.
struct Frame {
  vision::ConstGreyView image;  ///< grey pixels in the caller's storage (tightly packed)
  double timestamp_s = 0.0;     ///< capture time [s] (dataset time, or the driver's clock)
  std::int64_t index = 0;       ///< 0-based frame count since Open [-]
};

class FrameSource {
 public:
  FrameSource() = default;
  FrameSource(const FrameSource&) = delete;
  FrameSource& operator=(const FrameSource&) = delete;
  virtual ~FrameSource() = default;

  /// Reads the next frame into `storage` (at least width * height bytes) and fills `out`
  /// (out->image points into `storage`). Errors leave `out` untouched.
  [[nodiscard]] virtual Status Next(Span<std::uint8_t> storage, Frame* out) = 0;
  /// The camera's intrinsics at the delivered resolution; NotFound when the source has none.
  [[nodiscard]] virtual Result<PinholeCamera<float>> Camera() const = 0;
  /// Frames in the sequence (-1: unknown or endless, e.g. a camera).
  [[nodiscard]] virtual std::int64_t frame_count() const = 0;
  /// Why the last failing call failed (file or device, line or frame, reason).
  [[nodiscard]] virtual const ReadError& error() const = 0;
};

}  // namespace rbslam::port_file
