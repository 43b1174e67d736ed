// Raw V4L2 frame layouts to tightly packed 8-bit grey:
//   GREY ('GREY', V4L2_PIX_FMT_GREY): one byte per pixel, rows `bytesperline` apart.
//   YUYV ('YUYV', V4L2_PIX_FMT_YUYV, 4:2:2): Y0 U Y1 V per pixel pair; grey is the Y bytes.
// Both check that the source holds (height - 1) * bytesperline + one row and that the
// destination holds width * height bytes (DataLoss / OutOfRange otherwise); odd YUYV widths
// are accepted (the last pair's second Y is dropped).
// Size: functions only.
#pragma once

#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"

namespace rbslam::port_v4l2 {

/// Bytes of one row of `width` pixels of GREY (1) or YUYV (2 per pixel, pairs rounded up).
std::int64_t GreyRowBytes(std::int32_t width);
std::int64_t YuyvRowBytes(std::int32_t width);

/// GREY with stride -> packed grey in dst[0 .. width * height).
Status GreyToGrey(Span<const std::uint8_t> src, std::int32_t width, std::int32_t height,
                  std::int32_t bytes_per_line, Span<std::uint8_t> dst);

/// YUYV with stride -> packed grey (the Y bytes) in dst[0 .. width * height).
Status YuyvToGrey(Span<const std::uint8_t> src, std::int32_t width, std::int32_t height,
                  std::int32_t bytes_per_line, Span<std::uint8_t> dst);

}  // namespace rbslam::port_v4l2
