// ImageView<T>: a non-owning view of a 2-D image of T (8-bit grey: ImageView<std::uint8_t>),
// with a row stride in BYTES (>= width * sizeof(T)), const (ImageView<const T>) or mutable.
// Pixel (x, y): x the column (0 = left), y the row (0 = top); row(y) points at pixel (0, y).
// A default view is empty (0 x 0, null data). Creating a view with a negative size, a stride
// below width * sizeof(T) or null data for a nonempty size is a programmer error
// (RBSLAM_ASSERT); callers that take sizes from outside validate them first (ImageView::Valid).
// Size: a pointer + 3 int32: 16 bytes on 32-bit targets, 24 on 64-bit ones.
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "rbslam/base/assert.h"

namespace rbslam::vision {

template <typename T>
class ImageView {
 public:
  using Pixel = T;
  using Byte = std::conditional_t<std::is_const<T>::value, const std::uint8_t, std::uint8_t>;

  constexpr ImageView() = default;
  /// A view of `width` x `height` pixels at `data`, rows `stride_bytes` apart.
  ImageView(T* data, std::int32_t width, std::int32_t height, std::int32_t stride_bytes)
      : data_(data), width_(width), height_(height), stride_(stride_bytes) {
    RBSLAM_ASSERT(Valid(data, width, height, stride_bytes));
  }
  /// A tightly packed view (stride = width * sizeof(T)).
  ImageView(T* data, std::int32_t width, std::int32_t height)
      : ImageView(data, width, height, width * static_cast<std::int32_t>(sizeof(T))) {}

  /// Mutable to const.
  template <typename U, typename = std::enable_if_t<std::is_same<const U, T>::value &&
                                                    !std::is_same<U, T>::value>>
  ImageView(const ImageView<U>& other)  // NOLINT: implicit by design.
      : data_(other.data()), width_(other.width()), height_(other.height()),
        stride_(other.stride_bytes()) {}

  /// True when (data, width, height, stride) describe a view this class accepts.
  static bool Valid(const T* data, std::int32_t width, std::int32_t height,
                    std::int32_t stride_bytes) {
    if (width < 0 || height < 0) return false;
    if (width == 0 || height == 0) return true;
    if (data == nullptr) return false;
    const std::int64_t min_stride = static_cast<std::int64_t>(width) * std::int64_t{sizeof(T)};
    return stride_bytes >= min_stride && stride_bytes % static_cast<std::int32_t>(alignof(T)) == 0;
  }

  [[nodiscard]] T* data() const { return data_; }
  [[nodiscard]] std::int32_t width() const { return width_; }      ///< [px]
  [[nodiscard]] std::int32_t height() const { return height_; }    ///< [px]
  [[nodiscard]] std::int32_t stride_bytes() const { return stride_; }  ///< [bytes]
  [[nodiscard]] bool empty() const { return width_ == 0 || height_ == 0; }

  /// Pointer to pixel (0, y); y in [0, height).
  T* row(std::int32_t y) const {
    RBSLAM_ASSERT(y >= 0 && y < height_);
    return reinterpret_cast<T*>(reinterpret_cast<Byte*>(data_) +
                                static_cast<std::ptrdiff_t>(y) * stride_);
  }
  /// Pixel (x, y), bounds checked.
  T& at(std::int32_t x, std::int32_t y) const {
    RBSLAM_ASSERT(x >= 0 && x < width_);
    return row(y)[x];
  }
  [[nodiscard]] bool Contains(std::int32_t x, std::int32_t y) const {
    return x >= 0 && y >= 0 && x < width_ && y < height_;
  }
  /// The sub-view [x0, x0 + w) x [y0, y0 + h) (must lie inside).
  ImageView SubView(std::int32_t x0, std::int32_t y0, std::int32_t w, std::int32_t h) const {
    RBSLAM_ASSERT(x0 >= 0 && y0 >= 0 && w >= 0 && h >= 0 && x0 + w <= width_ &&
                  y0 + h <= height_);
    if (w == 0 || h == 0) return ImageView();
    return ImageView(row(y0) + x0, w, h, stride_);
  }

 private:
  T* data_ = nullptr;
  std::int32_t width_ = 0;
  std::int32_t height_ = 0;
  std::int32_t stride_ = 0;
};

using GreyView = ImageView<std::uint8_t>;             ///< mutable 8-bit grey
using ConstGreyView = ImageView<const std::uint8_t>;  ///< read-only 8-bit grey

}  // namespace rbslam::vision
