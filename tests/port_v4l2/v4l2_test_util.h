// Helpers for the port_v4l2 tests: leak checks and frame checks against the fake device.
#pragma once

#include <doctest/doctest.h>
#include <linux/videodev2.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "fake_v4l2_device.h"
#include "rbslam/port_v4l2/v4l2_camera.h"

namespace rbslam::test {

using port_v4l2::testing::FakeV4l2Device;

/// Nothing of a camera survives on the fake: no fd, no mapping, no buffers, not streaming.
inline void CheckNoLeaks(const FakeV4l2Device& fake) {
  CHECK(fake.open_fds() == 0);
  CHECK(fake.live_mmaps() == 0);
  CHECK(fake.allocated_buffers() == 0);
  CHECK_FALSE(fake.streaming());
}

/// The fake frame number a delivered frame came from (from its timestamp).
inline std::int64_t FakeFrameOf(const FakeV4l2Device& fake, double timestamp_s) {
  const double k =
      (timestamp_s - fake.config().first_timestamp_s) / fake.config().frame_period_s;
  return static_cast<std::int64_t>(std::llround(k));
}

/// Number of pixels of `frame` that differ from the fake's frame `k`.
inline int CountWrongPixels(const FakeV4l2Device& fake, const port_file::Frame& frame,
                            std::int64_t k) {
  int wrong = 0;
  for (std::int32_t y = 0; y < frame.image.height(); ++y) {
    for (std::int32_t x = 0; x < frame.image.width(); ++x) {
      if (frame.image.at(x, y) != fake.ExpectedPixel(k, x, y)) ++wrong;
    }
  }
  return wrong;
}

/// Mean and largest |frame - fake frame k| (for MJPEG, which is lossy).
inline void PixelError(const FakeV4l2Device& fake, const port_file::Frame& frame, std::int64_t k,
                       double* mean, int* max) {
  double sum = 0.0;
  *max = 0;
  for (std::int32_t y = 0; y < frame.image.height(); ++y) {
    for (std::int32_t x = 0; x < frame.image.width(); ++x) {
      const int d = std::abs(int{frame.image.at(x, y)} - int{fake.ExpectedPixel(k, x, y)});
      sum += d;
      if (d > *max) *max = d;
    }
  }
  *mean = sum / (static_cast<double>(frame.image.width()) * frame.image.height());
}

}  // namespace rbslam::test
