#include "rbslam/port_v4l2/pixel_convert.h"

#include <cstring>

namespace rbslam::port_v4l2 {
namespace {

// Checks sizes for a frame whose rows need `row_bytes` of a `bytes_per_line` stride.
Status CheckSizes(std::size_t src_size, std::int32_t width, std::int32_t height,
                  std::int32_t bytes_per_line, std::int64_t row_bytes, std::size_t dst_size) {
  if (width <= 0 || height <= 0 || bytes_per_line < row_bytes) return Status::InvalidArgument();
  const std::int64_t needed_src =
      static_cast<std::int64_t>(height - 1) * bytes_per_line + row_bytes;
  if (static_cast<std::int64_t>(src_size) < needed_src) return Status::DataLoss();
  const std::int64_t needed_dst = static_cast<std::int64_t>(width) * height;
  if (static_cast<std::int64_t>(dst_size) < needed_dst) return Status::OutOfRange();
  return Status::Ok();
}

}  // namespace

std::int64_t GreyRowBytes(std::int32_t width) { return width; }
std::int64_t YuyvRowBytes(std::int32_t width) {
  return 2 * ((static_cast<std::int64_t>(width) + 1) / 2) * 2;
}

Status GreyToGrey(Span<const std::uint8_t> src, std::int32_t width, std::int32_t height,
                  std::int32_t bytes_per_line, Span<std::uint8_t> dst) {
  RBSLAM_TRY(CheckSizes(src.size(), width, height, bytes_per_line, GreyRowBytes(width),
                        dst.size()));
  const std::size_t w = static_cast<std::size_t>(width);
  for (std::int32_t y = 0; y < height; ++y) {
    const std::size_t s = static_cast<std::size_t>(y) * static_cast<std::size_t>(bytes_per_line);
    std::memcpy(dst.data() + static_cast<std::size_t>(y) * w, src.data() + s, w);
  }
  return Status::Ok();
}

Status YuyvToGrey(Span<const std::uint8_t> src, std::int32_t width, std::int32_t height,
                  std::int32_t bytes_per_line, Span<std::uint8_t> dst) {
  RBSLAM_TRY(CheckSizes(src.size(), width, height, bytes_per_line, YuyvRowBytes(width),
                        dst.size()));
  const std::size_t w = static_cast<std::size_t>(width);
  for (std::int32_t y = 0; y < height; ++y) {
    const std::uint8_t* in =
        src.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(bytes_per_line);
    std::uint8_t* out = dst.data() + static_cast<std::size_t>(y) * w;
    for (std::size_t x = 0; x < w; ++x) out[x] = in[2 * x];  // Y0 U Y1 V: Y at even bytes
  }
  return Status::Ok();
}

}  // namespace rbslam::port_v4l2
