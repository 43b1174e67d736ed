#include "rbslam/vision/shi_tomasi.h"

#include <cmath>
#include <cstring>

namespace rbslam::vision {
namespace {

/// Total order used everywhere: larger response first, then smaller y, then smaller x.
template <typename C>
inline bool Better(const C& a, const C& b) {
  if (a.response != b.response) return a.response > b.response;
  if (a.y != b.y) return a.y < b.y;
  return a.x < b.x;
}

template <typename C>
inline void Swap(C& a, C& b) {
  const C t = a;
  a = b;
  b = t;
}

/// Restores the "worst at the root" heap below index i (iterative).
template <typename C>
void SiftDown(C* heap, std::size_t n, std::size_t i) {
  for (;;) {
    const std::size_t l = 2 * i + 1;
    if (l >= n) return;
    std::size_t worst = l;
    const std::size_t r = l + 1;
    if (r < n && Better(heap[l], heap[r])) worst = r;
    if (!Better(heap[i], heap[worst])) return;  // heap[i] already the worst of the three
    Swap(heap[i], heap[worst]);
    i = worst;
  }
}

// Row kernels with restrict pointers (the rows never overlap), so they vectorise.
void SobelProducts(const std::uint8_t* __restrict a, const std::uint8_t* __restrict m,
                   const std::uint8_t* __restrict b, std::int32_t* __restrict pxx,
                   std::int32_t* __restrict pxy, std::int32_t* __restrict pyy, std::int32_t w) {
  for (std::int32_t x = 1; x < w - 1; ++x) {
    const std::int32_t gx =
        (a[x + 1] - a[x - 1]) + 2 * (m[x + 1] - m[x - 1]) + (b[x + 1] - b[x - 1]);
    const std::int32_t gy = (b[x - 1] - a[x - 1]) + 2 * (b[x] - a[x]) + (b[x + 1] - a[x + 1]);
    pxx[x] = gx * gx;
    pxy[x] = gx * gy;
    pyy[x] = gy * gy;
  }
}

void CentralProducts(const std::uint8_t* __restrict a, const std::uint8_t* __restrict m,
                     const std::uint8_t* __restrict b, std::int32_t* __restrict pxx,
                     std::int32_t* __restrict pxy, std::int32_t* __restrict pyy, std::int32_t w) {
  for (std::int32_t x = 1; x < w - 1; ++x) {
    const std::int32_t gx = m[x + 1] - m[x - 1];
    const std::int32_t gy = b[x] - a[x];
    pxx[x] = gx * gx;
    pxy[x] = gx * gy;
    pyy[x] = gy * gy;
  }
}

void CopyRow(const std::int32_t* __restrict src, std::int32_t* __restrict dst, std::int32_t n) {
  for (std::int32_t x = 0; x < n; ++x) dst[x] = src[x];
}

void AddRow(const std::int32_t* __restrict src, std::int32_t* __restrict dst, std::int32_t n) {
  for (std::int32_t x = 0; x < n; ++x) dst[x] += src[x];
}

void MinEigenvalueRow(const std::int32_t* __restrict a, const std::int32_t* __restrict b,
                      const std::int32_t* __restrict c, float* __restrict out, std::int32_t n) {
  for (std::int32_t x = 0; x < n; ++x) {
    const float fa = static_cast<float>(a[x]);
    const float fb = static_cast<float>(b[x]);
    const float fc = static_cast<float>(c[x]);
    const float half_diff = 0.5f * (fa - fc);
    out[x] = 0.5f * (fa + fc) - std::sqrt(half_diff * half_diff + fb * fb);
  }
}

/// flags[x] = 1 when row[x] > 0, >= bound, strictly greater than the neighbours before it in
/// raster order (the row above, the left one) and >= the ones after; else 0. x in [x0, x1).
void NmsFlags(const float* __restrict up, const float* __restrict row,
              const float* __restrict down, float bound, float* __restrict flags,
              std::int32_t x0, std::int32_t x1) {
  for (std::int32_t x = x0; x < x1; ++x) {
    const float v = row[x];
    const bool keep = (v > 0.0f) & (v >= bound) & (v > up[x - 1]) & (v > up[x]) &
                      (v > up[x + 1]) & (v > row[x - 1]) & (v >= row[x + 1]) &
                      (v >= down[x - 1]) & (v >= down[x]) & (v >= down[x + 1]);
    flags[x] = keep ? 1.0f : 0.0f;
  }
}

}  // namespace

Status ShiTomasiParams::Validate() const {
  if (block_size < 3 || block_size > kMaxBlockSize || block_size % 2 == 0) {
    return Status::InvalidArgument();
  }
  if (gradient != CornerGradient::kSobel && gradient != CornerGradient::kCentral) {
    return Status::InvalidArgument();
  }
  if (!(quality_level > 0.0f && quality_level <= 1.0f)) return Status::InvalidArgument();
  const float max_side = static_cast<float>(kMaxImageSide);
  if (!(min_distance >= 0.0f && min_distance <= max_side)) return Status::InvalidArgument();
  if (!(exclusion_radius >= 0.0f && exclusion_radius <= max_side)) {
    return Status::InvalidArgument();
  }
  if (max_corners < 1 || border < 0 || border > kMaxImageSide) return Status::InvalidArgument();
  const bool grid = grid_cols != 0 || grid_rows != 0;
  if (grid) {
    if (grid_cols < 1 || grid_rows < 1 || grid_cols > kMaxGridSide || grid_rows > kMaxGridSide ||
        grid_cols * grid_rows > kMaxBuckets || max_per_cell < 1) {
      return Status::InvalidArgument();
    }
  }
  return Status::Ok();
}

template <typename Sink>
void IShiTomasiDetector::ForEachResponseRow(ConstGreyView image, std::int32_t block_size,
                                            CornerGradient gradient, std::int32_t margin,
                                            Sink&& sink) {
  const std::int32_t w = image.width();
  const std::int32_t h = image.height();
  const std::int32_t hb = block_size / 2;
  const std::int32_t r = hb + 1;  // valid response margin without `border`
  const std::size_t stride = static_cast<std::size_t>(max_width_);
  std::int32_t* pxx = products_;
  std::int32_t* pxy = products_ + stride;
  std::int32_t* pyy = products_ + 2 * stride;
  float* row_out = response_rows_;  // the sink copies what it keeps
  for (std::int32_t gy = 1; gy <= h - 2; ++gy) {
    if (gradient == CornerGradient::kSobel) {
      SobelProducts(image.row(gy - 1), image.row(gy), image.row(gy + 1), pxx, pxy, pyy, w);
    } else {
      CentralProducts(image.row(gy - 1), image.row(gy), image.row(gy + 1), pxx, pxy, pyy, w);
    }
    // Horizontal box sums centred on x in [r, w - r), stored in ring slot (gy - 1) % block.
    const std::size_t slot = static_cast<std::size_t>((gy - 1) % block_size);
    std::int32_t* hxx = hsum_ring_ + slot * 3 * stride;
    std::int32_t* hxy = hxx + stride;
    std::int32_t* hyy = hxy + stride;
    const std::int32_t n = w - 2 * r;  // centres r .. w - r - 1
    if (n > 0) {
      CopyRow(pxx + r - hb, hxx + r, n);
      CopyRow(pxy + r - hb, hxy + r, n);
      CopyRow(pyy + r - hb, hyy + r, n);
      for (std::int32_t k = 1 - hb; k <= hb; ++k) {
        AddRow(pxx + r + k, hxx + r, n);
        AddRow(pxy + r + k, hxy + r, n);
        AddRow(pyy + r + k, hyy + r, n);
      }
    }
    if (gy - 1 < block_size - 1) continue;  // fewer than block_size rows so far
    const std::int32_t yc = gy - hb;
    if (yc < margin || yc >= h - margin) continue;
    // Vertical sum of the block_size ring rows (into the products rows, free now), then
    // lambda_min.
    const std::int32_t x0 = margin;
    const std::int32_t nv = w - 2 * margin;
    for (std::int32_t x = 0; x < w; ++x) row_out[x] = 0.0f;
    if (nv > 0) {
      CopyRow(hsum_ring_ + x0, pxx + x0, nv);
      CopyRow(hsum_ring_ + stride + x0, pxy + x0, nv);
      CopyRow(hsum_ring_ + 2 * stride + x0, pyy + x0, nv);
      for (std::int32_t k = 1; k < block_size; ++k) {
        const std::int32_t* rk = hsum_ring_ + static_cast<std::size_t>(k) * 3 * stride;
        AddRow(rk + x0, pxx + x0, nv);
        AddRow(rk + stride + x0, pxy + x0, nv);
        AddRow(rk + 2 * stride + x0, pyy + x0, nv);
      }
      MinEigenvalueRow(pxx + x0, pxy + x0, pyy + x0, row_out + x0, nv);
    }
    sink(yc, static_cast<const float*>(row_out));
  }
}

void IShiTomasiDetector::PushCandidate(const Candidate& c) {
  if (num_candidates_ < max_candidates_) {
    std::size_t i = num_candidates_++;
    candidates_[i] = c;
    while (i > 0) {  // sift up: the worst rises to the root
      const std::size_t parent = (i - 1) / 2;
      if (!Better(candidates_[parent], candidates_[i])) break;
      Swap(candidates_[parent], candidates_[i]);
      i = parent;
    }
    return;
  }
  ++dropped_;
  if (!Better(c, candidates_[0])) return;
  candidates_[0] = c;
  SiftDown(candidates_, num_candidates_, 0);
}

Status IShiTomasiDetector::ComputeResponse(ConstGreyView image, std::int32_t block_size,
                                           std::int32_t border, Span<float> response,
                                           CornerGradient gradient) {
  ShiTomasiParams p;
  p.block_size = block_size;
  p.border = border;
  p.gradient = gradient;
  RBSLAM_TRY(p.Validate());
  if (image.empty() || image.data() == nullptr) return Status::InvalidArgument();
  if (image.width() > max_width_) return Status::OutOfRange();
  const std::size_t w = static_cast<std::size_t>(image.width());
  if (response.size() != w * static_cast<std::size_t>(image.height())) {
    return Status::InvalidArgument();
  }
  for (float& v : response) v = 0.0f;
  const std::int32_t margin = block_size / 2 + 1 + border;
  ForEachResponseRow(image, block_size, gradient, margin, [&](std::int32_t y, const float* row) {
    std::memcpy(response.data() + static_cast<std::size_t>(y) * w, row, w * sizeof(float));
  });
  return Status::Ok();
}

Status IShiTomasiDetector::Detect(ConstGreyView image, const ShiTomasiParams& params,
                                  IVector<Corner>& out, Span<const Vec2f> exclude,
                                  ConstGreyView mask) {
  RBSLAM_TRY(params.Validate());
  if (image.empty() || image.data() == nullptr) return Status::InvalidArgument();
  if (image.width() > max_width_) return Status::OutOfRange();
  if (!mask.empty() && (mask.width() != image.width() || mask.height() != image.height())) {
    return Status::InvalidArgument();
  }
  out.clear();
  num_candidates_ = 0;
  dropped_ = 0;
  const std::int32_t w = image.width();
  const std::int32_t h = image.height();
  const std::int32_t margin = params.block_size / 2 + 1 + params.border;
  if (w - 2 * margin < 1 || h - 2 * margin < 1) return Status::Ok();

  // Step 2: 3x3 NMS on a ring of response rows; rows outside [margin, h - margin) are zero.
  const std::size_t stride = static_cast<std::size_t>(max_width_);
  float* ring[3] = {response_rows_ + stride, response_rows_ + 2 * stride,
                    response_rows_ + 3 * stride};
  for (std::int32_t x = 0; x < w; ++x) ring[0][x] = 0.0f;  // the row above the first
  std::int32_t rows_seen = 0;                             // rows in ring[1], ring[2]
  float* above = ring[0];
  float* mid = ring[1];
  float* below = ring[2];
  std::int32_t mid_y = -1;
  // The final threshold is quality x the best maximum, and the best so far is a lower bound of
  // it: maxima below quality x best-so-far can never pass and are not stored.
  float best_so_far = 0.0f;
  float* flags = response_rows_;  // free while a row is suppressed (the sink copied it)
  auto nms_row = [&](const float* up, const float* row, const float* down, std::int32_t y) {
    // Branch-free pass (vectorises): 1 where row[x] is a maximum above the current bound.
    const float bound = params.quality_level * best_so_far;
    NmsFlags(up, row, down, bound, flags, margin, w - margin);
    for (std::int32_t x = margin; x < w - margin; ++x) {
      if (flags[x] == 0.0f) continue;
      const float v = row[x];
      if (v < params.quality_level * best_so_far) continue;  // the bound rose in this row
      if (v > best_so_far) best_so_far = v;
      PushCandidate(Candidate{v, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y)});
    }
  };
  ForEachResponseRow(image, params.block_size, params.gradient, margin,
                     [&](std::int32_t y, const float* row) {
    if (rows_seen == 0) {
      std::memcpy(mid, row, static_cast<std::size_t>(w) * sizeof(float));
      mid_y = y;
      rows_seen = 1;
      return;
    }
    std::memcpy(below, row, static_cast<std::size_t>(w) * sizeof(float));
    nms_row(above, mid, below, mid_y);
    float* t = above;  // rotate: above <- mid <- below <- (old above)
    above = mid;
    mid = below;
    below = t;
    mid_y = y;
  });
  if (rows_seen == 1) {
    for (std::int32_t x = 0; x < w; ++x) below[x] = 0.0f;
    nms_row(above, mid, below, mid_y);
  }
  if (num_candidates_ == 0) return Status::Ok();

  // Step 3: heap sort, best first (extracting the worst root to the back).
  std::size_t n = num_candidates_;
  for (std::size_t end = n; end > 1; --end) {
    Swap(candidates_[0], candidates_[end - 1]);
    SiftDown(candidates_, end - 1, 0);
  }
  const float threshold = params.quality_level * candidates_[0].response;

  // Step 4: greedy selection.
  const bool grid = params.grid_cols > 0;
  const std::int32_t gc = grid ? params.grid_cols : 1;
  const std::int32_t gr = grid ? params.grid_rows : 1;
  auto bucket_of = [&](float fx, float fy) -> std::size_t {
    // fx in [0, w), fy in [0, h): the products stay below gc, gr (no overflow in the cast).
    std::int32_t bx =
        static_cast<std::int32_t>(fx * static_cast<float>(gc) / static_cast<float>(w));
    std::int32_t by =
        static_cast<std::int32_t>(fy * static_cast<float>(gr) / static_cast<float>(h));
    bx = bx < 0 ? 0 : (bx >= gc ? gc - 1 : bx);
    by = by < 0 ? 0 : (by >= gr ? gr - 1 : by);
    return static_cast<std::size_t>(by * gc + bx);
  };
  if (grid) {
    for (std::size_t i = 0; i < static_cast<std::size_t>(gc * gr); ++i) bucket_counts_[i] = 0;
    for (const Vec2f& p : exclude) {
      const float fw = static_cast<float>(w);
      const float fh = static_cast<float>(h);
      if (!(p.x() >= 0.0f && p.y() >= 0.0f && p.x() < fw && p.y() < fh)) continue;  // NaN too
      std::uint16_t& count = bucket_counts_[bucket_of(p.x(), p.y())];
      if (count < 0xFFFFu) ++count;
    }
  }
  const float r2_excl = params.exclusion_radius * params.exclusion_radius;
  const float r2_min = params.min_distance * params.min_distance;
  std::size_t max_out = out.capacity();
  if (static_cast<std::size_t>(params.max_corners) < max_out) {
    max_out = static_cast<std::size_t>(params.max_corners);
  }
  for (std::size_t i = 0; i < n && out.size() < max_out; ++i) {
    const Candidate& c = candidates_[i];
    if (c.response < threshold) break;  // sorted: the rest are weaker
    const float fx = static_cast<float>(c.x);
    const float fy = static_cast<float>(c.y);
    if (!mask.empty() && mask.at(c.x, c.y) == 0) continue;
    bool rejected = false;
    if (r2_excl > 0.0f) {
      for (const Vec2f& p : exclude) {
        const float dx = p.x() - fx;
        const float dy = p.y() - fy;
        if (dx * dx + dy * dy < r2_excl) {
          rejected = true;
          break;
        }
      }
    }
    if (rejected) continue;
    if (r2_min > 0.0f) {
      for (const Corner& a : out) {
        const float dx = a.x - fx;
        const float dy = a.y - fy;
        if (dx * dx + dy * dy < r2_min) {
          rejected = true;
          break;
        }
      }
    }
    if (rejected) continue;
    if (grid) {
      std::uint16_t& count = bucket_counts_[bucket_of(fx, fy)];
      if (count >= params.max_per_cell) continue;
      ++count;
    }
    out.push_back(Corner{fx, fy, c.response}).IgnoreError();  // size < max_out <= capacity
  }
  return Status::Ok();
}

}  // namespace rbslam::vision
