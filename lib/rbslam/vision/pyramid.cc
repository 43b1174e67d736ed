#include "rbslam/vision/pyramid.h"

#include <cstring>

namespace rbslam::vision {
namespace {

/// Mirror index i (|i - clamp| <= 2) into [0, n) without repeating the edge (REFLECT_101),
/// then clamp (for n < 3, where a mirror can still fall outside).
inline std::int32_t Reflect101(std::int32_t i, std::int32_t n) {
  if (n == 1) return 0;
  if (i < 0) i = -i;
  if (i >= n) i = 2 * n - 2 - i;
  if (i < 0) i = 0;
  if (i >= n) i = n - 1;
  return i;
}

}  // namespace

void IPyramid::Downsample(ConstGreyView src, GreyView dst, std::uint16_t* row_buffer) {
  const std::int32_t sw = src.width();
  const std::int32_t sh = src.height();
  RBSLAM_ASSERT(dst.width() == (sw + 1) / 2 && dst.height() == (sh + 1) / 2);
  const std::int32_t dw = dst.width();
  std::uint16_t* v = row_buffer;
  for (std::int32_t oy = 0; oy < dst.height(); ++oy) {
    const std::uint8_t* r0 = src.row(Reflect101(2 * oy - 2, sh));
    const std::uint8_t* r1 = src.row(Reflect101(2 * oy - 1, sh));
    const std::uint8_t* r2 = src.row(Reflect101(2 * oy, sh));
    const std::uint8_t* r3 = src.row(Reflect101(2 * oy + 1, sh));
    const std::uint8_t* r4 = src.row(Reflect101(2 * oy + 2, sh));
    // Vertical pass: max 16 * 255 = 4080 fits uint16.
    for (std::int32_t x = 0; x < sw; ++x) {
      v[x] = static_cast<std::uint16_t>(r0[x] + r4[x] + 4 * (r1[x] + r3[x]) + 6 * r2[x]);
    }
    std::uint8_t* out = dst.row(oy);
    // Horizontal pass at even columns. Interior: 2 ox - 2 >= 0 and 2 ox + 2 <= sw - 1.
    const std::int32_t lo = dw < 1 ? dw : 1;
    std::int32_t hi = sw >= 3 ? (sw - 3) / 2 + 1 : 0;
    if (hi > dw) hi = dw;
    if (hi < lo) hi = lo;
    auto edge = [&](std::int32_t ox) {
      const std::int32_t c = 2 * ox;
      const std::uint32_t s = static_cast<std::uint32_t>(
          v[Reflect101(c - 2, sw)] + v[Reflect101(c + 2, sw)] +
          4 * (v[Reflect101(c - 1, sw)] + v[Reflect101(c + 1, sw)]) + 6 * v[Reflect101(c, sw)]);
      out[ox] = static_cast<std::uint8_t>((s + 128u) >> 8);
    };
    for (std::int32_t ox = 0; ox < lo; ++ox) edge(ox);
    for (std::int32_t ox = lo; ox < hi; ++ox) {
      const std::uint16_t* c = v + 2 * ox;
      const std::uint32_t s =
          static_cast<std::uint32_t>(c[-2] + c[2] + 4 * (c[-1] + c[1]) + 6 * c[0]);
      out[ox] = static_cast<std::uint8_t>((s + 128u) >> 8);
    }
    for (std::int32_t ox = hi; ox < dw; ++ox) edge(ox);
  }
}

Status IPyramid::Build(ConstGreyView image, std::int32_t levels) {
  if (image.empty() || image.data() == nullptr) return Status::InvalidArgument();
  if (levels < 0 || levels > max_levels_) return Status::InvalidArgument();
  if (image.width() > capacity_width_ || image.height() > capacity_height_) {
    return Status::OutOfRange();
  }
  if (levels == 0) levels = max_levels_;
  std::uint8_t* p = storage_;
  for (std::int32_t l = 0; l < levels; ++l) {
    const std::int32_t w = PyramidLevelSide(image.width(), l);
    const std::int32_t h = PyramidLevelSide(image.height(), l);
    GreyView dst(p, w, h);
    if (l == 0) {
      for (std::int32_t y = 0; y < h; ++y) {
        std::memcpy(dst.row(y), image.row(y), static_cast<std::size_t>(w));
      }
    } else {
      Downsample(views_[l - 1], dst, row_buffer_);
    }
    views_[l] = dst;
    p += static_cast<std::size_t>(w) * static_cast<std::size_t>(h);
  }
  levels_ = levels;
  return Status::Ok();
}

}  // namespace rbslam::vision
