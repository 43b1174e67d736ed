// Image<kW, kH>: a fixed-capacity 8-bit grey image that owns its pixels, with a runtime size
// up to the capacity (rows tightly packed: stride = runtime width).
//   IImage         : the size-erased base (pointer to the storage, capacity, runtime size); the
//                    algorithms take IImage& / views whatever the capacity (Pigweed/ETL style).
//   Image<kW, kH>  : the storage, kW * kH bytes inside the object.
// A new Image has its full capacity size (kW x kH; static ones are zeroed, others hold
// indeterminate bytes until written). Resize / CopyFrom validate their input and leave the
// image unchanged on error.
// Size: IImage = pointer + 4 int32 (24 bytes on 64-bit, 20 on 32-bit);
//       Image<kW, kH> = sizeof(IImage) + kW * kH (+ padding): Image<320, 240> = 76 824 bytes
//       on x86-64.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/status.h"
#include "rbslam/vision/image_view.h"

namespace rbslam::vision {

class IImage {
 public:
  IImage(const IImage&) = delete;
  IImage& operator=(const IImage&) = delete;

  /// Sets the runtime size (contents unspecified). OutOfRange over the capacity,
  /// InvalidArgument for a negative size; unchanged on error. 0 x 0 is allowed (empty).
  Status Resize(std::int32_t width, std::int32_t height);
  /// Copies `source` (any stride) and takes its size. InvalidArgument for an empty view or
  /// a view with null data; OutOfRange when larger than the capacity; unchanged on error.
  Status CopyFrom(ConstGreyView source);

  [[nodiscard]] GreyView view() { return GreyView(data_ptr(), width_, height_); }
  [[nodiscard]] ConstGreyView view() const {
    return ConstGreyView(data_ptr(), width_, height_);
  }
  [[nodiscard]] std::int32_t width() const { return width_; }    ///< [px]
  [[nodiscard]] std::int32_t height() const { return height_; }  ///< [px]
  [[nodiscard]] std::int32_t capacity_width() const { return capacity_width_; }    ///< [px]
  [[nodiscard]] std::int32_t capacity_height() const { return capacity_height_; }  ///< [px]
  [[nodiscard]] bool empty() const { return width_ == 0 || height_ == 0; }

 protected:
  IImage(std::uint8_t* storage, std::int32_t capacity_width, std::int32_t capacity_height)
      : storage_(storage), capacity_width_(capacity_width), capacity_height_(capacity_height),
        width_(capacity_width), height_(capacity_height) {}
  ~IImage() = default;

 private:
  std::uint8_t* data_ptr() const { return width_ == 0 || height_ == 0 ? nullptr : storage_; }

  std::uint8_t* storage_;          ///< capacity_width * capacity_height bytes
  std::int32_t capacity_width_;    ///< [px]
  std::int32_t capacity_height_;   ///< [px]
  std::int32_t width_;             ///< runtime width [px]
  std::int32_t height_;            ///< runtime height [px]
};

/// Largest image side accepted by the module [px] (keeps every index product in int32 and
/// pixel coordinates exact in float).
inline constexpr std::int32_t kMaxImageSide = 8192;

template <std::int32_t kW, std::int32_t kH>
class Image final : public IImage {
 public:
  static_assert(kW > 0 && kH > 0, "Image needs a positive capacity");
  static_assert(kW <= kMaxImageSide && kH <= kMaxImageSide, "Image side over kMaxImageSide");
  static constexpr std::int32_t kCapacityWidth = kW;
  static constexpr std::int32_t kCapacityHeight = kH;
  static constexpr std::size_t kStorageBytes = static_cast<std::size_t>(kW) * kH;

  Image() : IImage(storage_, kW, kH) {}

 private:
  std::uint8_t storage_[kStorageBytes];  ///< pixels, row-major, tight rows
};

static_assert(sizeof(Image<320, 240>) <= 320 * 240 + 32, "Image<320, 240>: pixels + 32 bytes");

}  // namespace rbslam::vision
