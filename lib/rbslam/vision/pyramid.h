// Image pyramid for the pyramidal Lucas-Kanade tracker (Bouguet 2000, Sec. 2.1).
// Level 0 is a copy of the input image; level L+1 is level L low-pass filtered with the
// separable 5-tap binomial kernel [1 4 6 4 1] / 16 (a Gaussian of sigma ~ 1 px; Bouguet's
// Eq. 2 uses [1/4 1/2 1/4], the 5-tap is OpenCV's pyrDown and alias-suppresses better) and
// subsampled by 2: out(x, y) = (sum_ij k_i k_j in(2x + i - 2, 2y + j - 2) + 128) >> 8,
// borders mirrored without repeating the edge pixel (OpenCV BORDER_REFLECT_101); integer,
// exact. Level sizes: w_{L+1} = (w_L + 1) / 2, h likewise (OpenCV's pyrDown default).
// No gradient images are stored: the tracker differentiates its template window (see
// lucas_kanade.h), which saves 4 bytes per pixel per level.
//   IPyramid                   : the size-erased base (the algorithm exists once).
//   Pyramid<kW, kH, kLevels>   : the storage, PyramidStorageBytes(kW, kH, kLevels) bytes of
//                                pixels + a kW uint16 row buffer inside the object.
// Size: Pyramid<320, 240, 3> = 100 800 pixel bytes + 640 row-buffer bytes + ~100 bytes of
//       views and sizes (static_assert below).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/status.h"
#include "rbslam/vision/image.h"
#include "rbslam/vision/image_view.h"

namespace rbslam::vision {

/// Most levels a pyramid may hold (level 0 + 4 halvings: the tracker's max_level 0..4).
inline constexpr std::int32_t kMaxPyramidLevels = 5;

/// Side of level `level` for a level-0 side `side` [px].
constexpr std::int32_t PyramidLevelSide(std::int32_t side, std::int32_t level) {
  for (std::int32_t l = 0; l < level; ++l) side = (side + 1) / 2;
  return side;
}

/// Pixel bytes of levels 0..levels-1 for a level-0 size w x h.
constexpr std::size_t PyramidStorageBytes(std::int32_t w, std::int32_t h, std::int32_t levels) {
  std::size_t bytes = 0;
  for (std::int32_t l = 0; l < levels; ++l) {
    bytes += static_cast<std::size_t>(PyramidLevelSide(w, l)) *
             static_cast<std::size_t>(PyramidLevelSide(h, l));
  }
  return bytes;
}

class IPyramid {
 public:
  IPyramid(const IPyramid&) = delete;
  IPyramid& operator=(const IPyramid&) = delete;

  /// Copies `image` into level 0 and builds levels 1..levels-1 (levels = 0: all the capacity
  /// holds). InvalidArgument for an empty/null image or levels outside [0, max_levels()];
  /// OutOfRange when the image is larger than the capacity. Unchanged on error.
  Status Build(ConstGreyView image, std::int32_t levels = 0);

  /// Level `level` in [0, levels()).
  [[nodiscard]] ConstGreyView level(std::int32_t level) const {
    RBSLAM_ASSERT(level >= 0 && level < levels_);
    return views_[level];
  }
  [[nodiscard]] std::int32_t levels() const { return levels_; }          ///< built levels
  [[nodiscard]] std::int32_t max_levels() const { return max_levels_; }  ///< capacity
  [[nodiscard]] std::int32_t capacity_width() const { return capacity_width_; }    ///< [px]
  [[nodiscard]] std::int32_t capacity_height() const { return capacity_height_; }  ///< [px]
  [[nodiscard]] bool empty() const { return levels_ == 0; }
  /// Forgets the content (levels() = 0).
  void Clear() { levels_ = 0; }

  /// One pyrDown step: dst = (src * [1 4 6 4 1]^T [1 4 6 4 1] / 256) subsampled by 2, with
  /// dst of size ((w + 1) / 2, (h + 1) / 2). `row_buffer` holds >= src.width() entries.
  static void Downsample(ConstGreyView src, GreyView dst, std::uint16_t* row_buffer);

 protected:
  IPyramid(std::uint8_t* storage, std::uint16_t* row_buffer, std::int32_t capacity_width,
           std::int32_t capacity_height, std::int32_t max_levels)
      : storage_(storage), row_buffer_(row_buffer), capacity_width_(capacity_width),
        capacity_height_(capacity_height), max_levels_(max_levels) {}
  ~IPyramid() = default;

 private:
  std::uint8_t* storage_;                  ///< PyramidStorageBytes(capacity) bytes
  std::uint16_t* row_buffer_;              ///< capacity_width entries (vertical pass sums)
  std::int32_t capacity_width_;            ///< level-0 capacity [px]
  std::int32_t capacity_height_;           ///< level-0 capacity [px]
  std::int32_t max_levels_;                ///< levels the storage holds [-]
  std::int32_t levels_ = 0;                ///< levels built [-]
  ConstGreyView views_[kMaxPyramidLevels];  ///< built levels, tight rows in storage_
};

template <std::int32_t kW, std::int32_t kH, std::int32_t kLevels>
class Pyramid final : public IPyramid {
 public:
  static_assert(kW > 0 && kH > 0 && kW <= kMaxImageSide && kH <= kMaxImageSide,
                "Pyramid: capacity in (0, kMaxImageSide]");
  static_assert(kLevels >= 1 && kLevels <= kMaxPyramidLevels, "Pyramid: 1..5 levels");
  static constexpr std::size_t kStorageBytes = PyramidStorageBytes(kW, kH, kLevels);

  Pyramid() : IPyramid(storage_, row_buffer_, kW, kH, kLevels) {}

 private:
  std::uint8_t storage_[kStorageBytes];  ///< all levels, level 0 first
  std::uint16_t row_buffer_[static_cast<std::size_t>(kW)];  ///< vertical 5-tap sums, one row
};

static_assert(PyramidStorageBytes(320, 240, 3) == 76800 + 19200 + 4800, "320x240x3 levels");
static_assert(sizeof(Pyramid<320, 240, 3>) <= 100800 + 640 + 160,
              "Pyramid<320, 240, 3> budget: pixels + row buffer + 160 bytes");

}  // namespace rbslam::vision
