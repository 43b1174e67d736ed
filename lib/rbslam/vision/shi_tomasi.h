// Shi-Tomasi corners (Shi & Tomasi, "Good features to track", CVPR 1994, Sec. 4): a pixel is a
// corner when the smaller eigenvalue of the structure tensor (their Eq. 7's Z matrix)
//   Z = sum_{block} [gx^2  gx gy; gx gy  gy^2] = [a b; b c],
//   lambda_min = (a + c)/2 - sqrt(((a - c)/2)^2 + b^2)
// over a block_size x block_size block is large. gx, gy: 3x3 Sobel ([1 2 1]^T [-1 0 1], raw
// integer sums, i.e. 8 x the grey-level gradient per pixel; the default, as OpenCV) or central
// differences ([-1 0 1], 2 x), so the response is in raw gradient units squared
// (quality_level is relative, so the unit cancels).
// Detection (as OpenCV goodFeaturesToTrack, plus bucketing and exclusion):
//   1. response at every pixel whose block and Sobel stencil fit inside the image (margin
//      block_size / 2 + 1 px, plus `border`), computed in one pass over the rows with a ring of
//      block_size rows of horizontally box-summed products (exact int32 sums, float eigenvalue);
//   2. 3x3 non-maximum suppression (strictly greater than the neighbours before it in raster
//      order, >= the ones after: one pixel per plateau), response > 0;
//   3. the kMaxCandidates best maxima kept (min-heap; maxima below quality_level x the best so
//      far are skipped, they cannot pass), then those >= quality_level x the best;
//   4. greedy in order of decreasing response (ties: smaller y, then smaller x): skipped when
//      the mask is 0 there, within exclusion_radius of an excluded point (live tracks), within
//      min_distance of an accepted corner, or its bucket (grid_cols x grid_rows cells) already
//      holds max_per_cell corners (excluded points inside the image count in their bucket);
//   5. output best first, at most min(max_corners, out.capacity()).
//   IShiTomasiDetector                       : the algorithm (size-erased).
//   ShiTomasiDetector<kMaxWidth, kMaxCand>   : its workspace.
// Size: 112 x kMaxWidth + 8 x kMaxCandidates + 2 x kMaxBuckets + ~64 bytes:
//       ShiTomasiDetector<320, 2048> = 54 KB, <640, 4096> = 106 KB (static_asserts below).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/static_vector.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/types.h"
#include "rbslam/vision/image.h"
#include "rbslam/vision/image_view.h"

namespace rbslam::vision {

/// A detected corner: pixel position (integer, the response maximum) and its response.
struct Corner {
  float x = 0.0f;         ///< column [px]
  float y = 0.0f;         ///< row [px]
  float response = 0.0f;  ///< lambda_min of the Sobel structure tensor [(raw Sobel)^2]
};

/// Image gradient used by the structure tensor.
enum class CornerGradient : std::uint8_t {
  kSobel = 0,  ///< 3x3 Sobel [1 2 1]^T [-1 0 1] (8 x the grey-level gradient; OpenCV's)
  kCentral,    ///< central difference [-1 0 1] (2 x the grey-level gradient), no smoothing
};

struct ShiTomasiParams {
  static constexpr std::int32_t kMaxBlockSize = 7;   ///< largest block_size [px]
  static constexpr std::int32_t kMaxGridSide = 64;   ///< largest grid_cols / grid_rows [-]
  static constexpr std::int32_t kMaxBuckets = 1024;  ///< largest grid_cols x grid_rows [-]

  std::int32_t block_size = 3;      ///< structure-tensor block, odd in [3, 7] [px]
  CornerGradient gradient = CornerGradient::kSobel;  ///< gx, gy operator
  float quality_level = 0.01f;      ///< keep responses >= this x the best, (0, 1] [-]
  float min_distance = 10.0f;       ///< between accepted corners, [0, kMaxImageSide] [px]
  std::int32_t max_corners = 150;   ///< at most this many corners, >= 1 [-]
  std::int32_t border = 0;          ///< extra margin from the image edge, >= 0 [px]
  std::int32_t grid_cols = 0;       ///< bucketing grid columns, 0 = no bucketing [-]
  std::int32_t grid_rows = 0;       ///< bucketing grid rows, 0 = no bucketing [-]
  std::int32_t max_per_cell = 0;    ///< corners per bucket (with a grid), >= 1 [-]
  float exclusion_radius = 0.0f;    ///< no corner this close to an excluded point [px]

  /// InvalidArgument for any value outside the documented ranges (NaN included).
  [[nodiscard]] Status Validate() const;
};

class IShiTomasiDetector {
 public:
  IShiTomasiDetector(const IShiTomasiDetector&) = delete;
  IShiTomasiDetector& operator=(const IShiTomasiDetector&) = delete;

  /// Detects corners in `image` into `out` (cleared first; best first). `exclude`: points
  /// (e.g. live tracks) around which no corner is accepted (exclusion_radius); non-finite
  /// ones are ignored. `mask`: empty, or the size of `image` with 0 = no corner there.
  /// InvalidArgument for bad params, an empty/null image, a mask of another size;
  /// OutOfRange when the image is wider than kMaxWidth. `out` unchanged on error.
  /// An image too small for the block gives Ok and no corners.
  Status Detect(ConstGreyView image, const ShiTomasiParams& params, IVector<Corner>& out,
                Span<const Vec2f> exclude = Span<const Vec2f>(),
                ConstGreyView mask = ConstGreyView());

  /// The response map (step 1) into `response`: width x height floats, row-major, tight
  /// (0 outside the valid area). For tests and visualisation. Same errors as Detect, and
  /// InvalidArgument when response.size() != width x height.
  Status ComputeResponse(ConstGreyView image, std::int32_t block_size, std::int32_t border,
                         Span<float> response,
                         CornerGradient gradient = CornerGradient::kSobel);

  /// Candidates dropped at step 3 by the last Detect because kMaxCandidates was full [-].
  [[nodiscard]] std::size_t dropped_candidates() const { return dropped_; }
  [[nodiscard]] std::int32_t max_width() const { return max_width_; }  ///< [px]

 protected:
  struct Candidate {
    float response;       ///< lambda_min
    std::uint16_t x;      ///< [px]
    std::uint16_t y;      ///< [px]
  };
  static constexpr std::size_t kMaxBuckets = ShiTomasiParams::kMaxBuckets;

  IShiTomasiDetector(std::int32_t max_width, std::int32_t* hsum_ring, std::int32_t* products,
                     float* response_rows, Candidate* candidates, std::size_t max_candidates,
                     std::uint16_t* bucket_counts)
      : max_width_(max_width), hsum_ring_(hsum_ring), products_(products),
        response_rows_(response_rows), candidates_(candidates), max_candidates_(max_candidates),
        bucket_counts_(bucket_counts) {}
  ~IShiTomasiDetector() = default;

 private:
  template <typename Sink>
  void ForEachResponseRow(ConstGreyView image, std::int32_t block_size, CornerGradient gradient,
                          std::int32_t margin, Sink&& sink);
  void PushCandidate(const Candidate& c);

  std::int32_t max_width_;         ///< widest image [px]
  std::int32_t* hsum_ring_;        ///< kMaxBlockSize x 3 x max_width box sums (a, b, c)
  std::int32_t* products_;         ///< 3 x max_width: gx^2, gx gy, gy^2 of one row
  float* response_rows_;           ///< 4 x max_width: NMS ring (3) + a zero row
  Candidate* candidates_;          ///< min-heap (worst at [0]) of NMS maxima
  std::size_t max_candidates_;     ///< capacity of candidates_ [-]
  std::size_t num_candidates_ = 0; ///< [-]
  std::size_t dropped_ = 0;        ///< [-]
  std::uint16_t* bucket_counts_;   ///< kMaxBuckets counters
};

template <std::int32_t kMaxWidth, std::size_t kMaxCandidates = 2048>
class ShiTomasiDetector final : public IShiTomasiDetector {
 public:
  static_assert(kMaxWidth >= 8 && kMaxWidth <= kMaxImageSide, "width in [8, kMaxImageSide]");
  static_assert(kMaxCandidates >= 16 && kMaxCandidates <= (1u << 20), "candidates 16..1M");
  ShiTomasiDetector()
      : IShiTomasiDetector(kMaxWidth, hsum_ring_, products_, response_rows_, candidates_,
                           kMaxCandidates, bucket_counts_) {}

 private:
  static constexpr std::size_t kW = static_cast<std::size_t>(kMaxWidth);
  std::int32_t hsum_ring_[static_cast<std::size_t>(ShiTomasiParams::kMaxBlockSize) * 3 * kW];
  std::int32_t products_[3 * kW];
  float response_rows_[4 * kW];
  Candidate candidates_[kMaxCandidates];
  std::uint16_t bucket_counts_[kMaxBuckets];
};

static_assert(sizeof(ShiTomasiDetector<320, 2048>) <= 112 * 320 + 8 * 2048 + 2048 + 96,
              "ShiTomasiDetector<320, 2048> budget");

}  // namespace rbslam::vision
