#include "rbslam/port_file/image_resize.h"

#include <algorithm>
#include <functional>
#include <cstring>
#include <vector>

#include "rbslam/port_file/image_reader.h"

namespace rbslam::port_file {
namespace {

/// Overlap weights of input pixels with output pixel `o` along one axis: output pixel o covers
/// [o * n_in, (o + 1) * n_in) and input pixel i covers [i * n_out, (i + 1) * n_out), both in
/// units of 1 / n_out input pixels. Calls fn(i, weight) for each overlapping i.
template <typename Fn>
void ForOverlaps(std::int64_t o, std::int64_t n_in, std::int64_t n_out, Fn fn) {
  const std::int64_t begin = o * n_in, end = (o + 1) * n_in;
  for (std::int64_t i = begin / n_out; i < n_in && i * n_out < end; ++i) {
    const std::int64_t w = std::min(end, (i + 1) * n_out) - std::max(begin, i * n_out);
    if (w > 0) fn(static_cast<std::int32_t>(i), w);
  }
}

void ResizeArea(const vision::ConstGreyView& src, const vision::GreyView& dst) {
  const std::int64_t sw = src.width(), sh = src.height(), dw = dst.width(), dh = dst.height();
  const std::int64_t total = sw * sh;  // the sum of the weights of one output pixel
  for (std::int32_t y = 0; y < dst.height(); ++y) {
    std::uint8_t* out = dst.row(y);
    for (std::int32_t x = 0; x < dst.width(); ++x) {
      std::int64_t sum = 0;
      ForOverlaps(y, sh, dh, [&](std::int32_t iy, std::int64_t wy) {
        const std::uint8_t* in = src.row(iy);
        std::int64_t row_sum = 0;
        ForOverlaps(x, sw, dw, [&](std::int32_t ix, std::int64_t wx) { row_sum += wx * in[ix]; });
        sum += wy * row_sum;
      });
      out[x] = static_cast<std::uint8_t>((sum + total / 2) / total);
    }
  }
}

/// Position of output pixel `o`'s centre in input pixels, times 256, clamped to [0, (n_in-1)*256].
std::int64_t Position256(std::int64_t o, std::int64_t n_in, std::int64_t n_out) {
  // ((o + 0.5) * n_in / n_out - 0.5) * 256 = ((2o + 1) n_in - n_out) * 128 / n_out
  const std::int64_t num = ((2 * o + 1) * n_in - n_out) * 128;
  std::int64_t p = num >= 0 ? num / n_out : -((-num + n_out - 1) / n_out);
  return std::clamp<std::int64_t>(p, 0, (n_in - 1) * 256);
}

void ResizeBilinear(const vision::ConstGreyView& src, const vision::GreyView& dst) {
  const std::int64_t sw = src.width(), sh = src.height(), dw = dst.width(), dh = dst.height();
  for (std::int32_t y = 0; y < dst.height(); ++y) {
    const std::int64_t py = Position256(y, sh, dh);
    const auto y0 = static_cast<std::int32_t>(py >> 8);
    const auto y1 = static_cast<std::int32_t>(std::min<std::int64_t>(y0 + 1, sh - 1));
    const auto fy = static_cast<std::uint32_t>(py & 255);
    const std::uint8_t* r0 = src.row(y0);
    const std::uint8_t* r1 = src.row(y1);
    std::uint8_t* out = dst.row(y);
    for (std::int32_t x = 0; x < dst.width(); ++x) {
      const std::int64_t px = Position256(x, sw, dw);
      const auto x0 = static_cast<std::int32_t>(px >> 8);
      const auto x1 = static_cast<std::int32_t>(std::min<std::int64_t>(x0 + 1, sw - 1));
      const auto fx = static_cast<std::uint32_t>(px & 255);
      const std::uint32_t top = r0[x0] * (256U - fx) + r0[x1] * fx;
      const std::uint32_t bottom = r1[x0] * (256U - fx) + r1[x1] * fx;
      out[x] = static_cast<std::uint8_t>((top * (256U - fy) + bottom * fy + 32768U) >> 16);
    }
  }
}

bool Overlap(const vision::ConstGreyView& a, const vision::GreyView& b) {
  const auto* a0 = a.data();
  const auto* a1 = a.row(a.height() - 1) + a.width();
  const auto* b0 = b.data();
  const auto* b1 = b.row(b.height() - 1) + b.width();
  return std::less<const std::uint8_t*>()(a0, b1) && std::less<const std::uint8_t*>()(b0, a1);
}

}  // namespace

Status ResizeGrey(vision::ConstGreyView src, vision::GreyView dst, ResizeMethod method) {
  if (src.empty() || dst.empty() || Overlap(src, dst)) return Status::InvalidArgument();
  if (src.width() == dst.width() && src.height() == dst.height()) {
    for (std::int32_t y = 0; y < src.height(); ++y) {
      std::memcpy(dst.row(y), src.row(y), static_cast<std::size_t>(src.width()));
    }
    return Status::Ok();
  }
  if (method == ResizeMethod::kBilinear) {
    ResizeBilinear(src, dst);
  } else {
    ResizeArea(src, dst);
  }
  return Status::Ok();
}

Status ReadImageGreyResized(const char* path, std::int32_t width, std::int32_t height,
                            Span<std::uint8_t> storage, vision::GreyView* out, ReadError* error,
                            ResizeMethod method) {
  ReadError local;
  if (error == nullptr) error = &local;
  if (width <= 0 || height <= 0 || width > kMaxImageSide || height > kMaxImageSide) {
    error->Clear();
    error->file = path != nullptr ? path : "";
    return error->Set(Status::InvalidArgument(), 0, "resize to %dx%d", static_cast<int>(width),
                      static_cast<int>(height));
  }
  const std::size_t needed = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  if (needed > storage.size()) {
    error->Clear();
    error->file = path != nullptr ? path : "";
    return error->Set(Status::OutOfRange(), 0, "image %dx%d needs %zu bytes, storage has %zu",
                      static_cast<int>(width), static_cast<int>(height), needed, storage.size());
  }
  ImageDecoder decoder;
  ImageSize size;
  RBSLAM_TRY(decoder.ReadSize(path, &size, error));
  std::vector<std::uint8_t> full(static_cast<std::size_t>(size.width) *
                                 static_cast<std::size_t>(size.height));
  vision::GreyView image;
  RBSLAM_TRY(decoder.Read(path, Span<std::uint8_t>(full.data(), full.size()), &image, error));
  const vision::GreyView dst(storage.data(), width, height);
  RBSLAM_TRY(ResizeGrey(image, dst, method));
  *out = dst;
  return Status::Ok();
}

}  // namespace rbslam::port_file
