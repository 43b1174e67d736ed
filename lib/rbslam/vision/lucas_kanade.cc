#include "rbslam/vision/lucas_kanade.h"

#include <cfloat>
#include <cmath>
#include <cstring>

namespace rbslam::vision {
namespace {

constexpr std::int32_t kLanes = 8;

// 4 floats as a GCC/Clang generic vector: element-wise IEEE operations (SSE on x86-64, NEON on
// aarch64/armhf, scalar code on Cortex-M), so the sums have the same order and bits
// everywhere (no FMA contraction: -ffp-contract=off).
typedef float V4 __attribute__((vector_size(16)));
inline V4 Load4(const float* p) {
  V4 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

inline std::int32_t Clamp(std::int32_t v, std::int32_t lo, std::int32_t hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

/// out[x] = (1 - ax) I(ix + x, y) + ax I(ix + x + 1, y) for x in [0, count), pixels clamped to
/// the image (replicated border) when the run or the row lies outside.
inline void InterpolateRow(ConstGreyView im, std::int32_t y, std::int32_t ix, float ax,
                           std::int32_t count, float* out) {
  const std::uint8_t* r = im.row(Clamp(y, 0, im.height() - 1));
  const float bx = 1.0f - ax;
  if (ix >= 0 && ix + count <= im.width() - 1) {
    r += ix;
    for (std::int32_t x = 0; x < count; ++x) {
      out[x] = bx * static_cast<float>(r[x]) + ax * static_cast<float>(r[x + 1]);
    }
    return;
  }
  // Partly outside: clamped ends, the interior run as above.
  const std::int32_t last = im.width() - 1;
  std::int32_t x_lo = -ix;             // first x with ix + x >= 0
  std::int32_t x_hi = last - ix;       // first x with ix + x + 1 > last
  x_lo = x_lo < 0 ? 0 : (x_lo > count ? count : x_lo);
  x_hi = x_hi < x_lo ? x_lo : (x_hi > count ? count : x_hi);
  for (std::int32_t x = 0; x < x_lo; ++x) {
    out[x] = bx * static_cast<float>(r[Clamp(ix + x, 0, last)]) +
             ax * static_cast<float>(r[Clamp(ix + x + 1, 0, last)]);
  }
  for (std::int32_t x = x_lo; x < x_hi; ++x) {
    out[x] = bx * static_cast<float>(r[ix + x]) + ax * static_cast<float>(r[ix + x + 1]);
  }
  for (std::int32_t x = x_hi; x < count; ++x) {
    out[x] = bx * static_cast<float>(r[Clamp(ix + x, 0, last)]) +
             ax * static_cast<float>(r[Clamp(ix + x + 1, 0, last)]);
  }
}

inline std::int32_t PaddedWidth(std::int32_t win) { return (win + kLanes - 1) / kLanes * kLanes; }

/// True when a window at top-left (fx, fy) is within OpenCV's accepted range for a w x h
/// level: floor(top-left) in [-win, w) x [-win, h). Also rejects NaN.
inline bool WindowInRange(float fx, float fy, std::int32_t win, std::int32_t w, std::int32_t h) {
  const float fwin = static_cast<float>(win);
  return fx >= -fwin && fy >= -fwin && fx < static_cast<float>(w) && fy < static_cast<float>(h);
}

}  // namespace

const char* TrackStatusName(TrackStatus status) {
  switch (status) {
    case TrackStatus::kTracked: return "tracked";
    case TrackStatus::kLostOutOfImage: return "lost_out_of_image";
    case TrackStatus::kLostSmallEigenvalue: return "lost_small_eigenvalue";
    case TrackStatus::kLostNotConverged: return "lost_not_converged";
    case TrackStatus::kLostForwardBackward: return "lost_forward_backward";
    case TrackStatus::kLostLargeError: return "lost_large_error";
    case TrackStatus::kLostInvalidInput: return "lost_invalid_input";
  }
  return "unknown";
}

Status LucasKanadeParams::Validate() const {
  if (window < kMinWindow || window > kMaxWindow || window % 2 == 0) {
    return Status::InvalidArgument();
  }
  if (max_level < 0 || max_level >= kMaxPyramidLevels) return Status::InvalidArgument();
  if (max_iterations < 1 || max_iterations > 100) return Status::InvalidArgument();
  if (!(epsilon > 0.0f && epsilon <= 10.0f)) return Status::InvalidArgument();
  if (!(min_eigen_threshold >= 0.0f && min_eigen_threshold <= 1e6f)) {
    return Status::InvalidArgument();
  }
  if (!(forward_backward_threshold >= 0.0f && forward_backward_threshold <= 1e4f)) {
    return Status::InvalidArgument();
  }
  if (!(max_error >= 0.0f && max_error <= 1e4f)) return Status::InvalidArgument();
  return Status::Ok();
}

void LucasKanade::SampleTemplate(ConstGreyView image, float fx, float fy, std::int32_t win) {
  const std::int32_t side = win + 2;
  const float flx = std::floor(fx - 1.0f);
  const float fly = std::floor(fy - 1.0f);
  const std::int32_t ix = static_cast<std::int32_t>(flx);
  const std::int32_t iy = static_cast<std::int32_t>(fly);
  const float ax = fx - 1.0f - flx;
  const float ay = fy - 1.0f - fly;
  const float by = 1.0f - ay;
  float rows[2][kExtSide];
  InterpolateRow(image, iy, ix, ax, side, rows[0]);
  for (std::int32_t y = 0; y < side; ++y) {
    const float* h0 = rows[y & 1];
    float* h1 = rows[(y + 1) & 1];
    InterpolateRow(image, iy + y + 1, ix, ax, side, h1);
    float* e = ext_ + y * kExtSide;
    for (std::int32_t x = 0; x < side; ++x) e[x] = by * h0[x] + ay * h1[x];
  }
  constexpr float kScharrScale = 1.0f / 32.0f;
  for (std::int32_t y = 0; y < win; ++y) {
    const float* e0 = ext_ + y * kExtSide;
    const float* e1 = e0 + kExtSide;
    const float* e2 = e1 + kExtSide;
    float* t = tmpl_ + y * kStride;
    float* dx = gx_ + y * kStride;
    float* dy = gy_ + y * kStride;
    for (std::int32_t x = 0; x < win; ++x) {
      t[x] = e1[x + 1];
      dx[x] = (3.0f * (e0[x + 2] - e0[x]) + 10.0f * (e1[x + 2] - e1[x]) +
               3.0f * (e2[x + 2] - e2[x])) * kScharrScale;
      dy[x] = (3.0f * (e2[x] - e0[x]) + 10.0f * (e2[x + 1] - e0[x + 1]) +
               3.0f * (e2[x + 2] - e0[x + 2])) * kScharrScale;
    }
    for (std::int32_t x = win; x < kStride; ++x) {
      t[x] = 0.0f;
      dx[x] = 0.0f;
      dy[x] = 0.0f;
    }
  }
}

void LucasKanade::Mismatch(ConstGreyView image, float fx, float fy, std::int32_t win, float* b1,
                           float* b2) const {
  // Separable bilinear: each image row is interpolated horizontally once (it serves window
  // rows y - 1 and y), then rows are blended vertically. Padding columns have zero gradients.
  const float flx = std::floor(fx);
  const float fly = std::floor(fy);
  const std::int32_t ix = static_cast<std::int32_t>(flx);
  const std::int32_t iy = static_cast<std::int32_t>(fly);
  const float ax = fx - flx;
  const float ay = fy - fly;
  const float by = 1.0f - ay;
  const std::int32_t padded = PaddedWidth(win);
  const V4 vay = {ay, ay, ay, ay};
  const V4 vby = {by, by, by, by};
  V4 acc1a = {0.0f, 0.0f, 0.0f, 0.0f}, acc1b = acc1a, acc2a = acc1a, acc2b = acc1a;
  float rows[2][kStride];
  InterpolateRow(image, iy, ix, ax, padded, rows[0]);
  for (std::int32_t y = 0; y < win; ++y) {
    const float* h0 = rows[y & 1];
    float* h1 = rows[(y + 1) & 1];
    InterpolateRow(image, iy + y + 1, ix, ax, padded, h1);
    const float* t = tmpl_ + y * kStride;
    const float* dx = gx_ + y * kStride;
    const float* dy = gy_ + y * kStride;
    for (std::int32_t x = 0; x < padded; x += kLanes) {
      const V4 da = vby * Load4(h0 + x) + vay * Load4(h1 + x) - Load4(t + x);
      const V4 db = vby * Load4(h0 + x + 4) + vay * Load4(h1 + x + 4) - Load4(t + x + 4);
      acc1a += da * Load4(dx + x);
      acc1b += db * Load4(dx + x + 4);
      acc2a += da * Load4(dy + x);
      acc2b += db * Load4(dy + x + 4);
    }
  }
  const V4 s1 = acc1a + acc1b;
  const V4 s2 = acc2a + acc2b;
  *b1 = (s1[0] + s1[1]) + (s1[2] + s1[3]);
  *b2 = (s2[0] + s2[1]) + (s2[2] + s2[3]);
}

float LucasKanade::MeanAbsResidual(ConstGreyView image, float fx, float fy,
                                   std::int32_t win) const {
  const float flx = std::floor(fx);
  const float fly = std::floor(fy);
  const std::int32_t ix = static_cast<std::int32_t>(flx);
  const std::int32_t iy = static_cast<std::int32_t>(fly);
  const float ax = fx - flx;
  const float ay = fy - fly;
  const float by = 1.0f - ay;
  float rows[2][kStride];
  InterpolateRow(image, iy, ix, ax, win, rows[0]);
  float sum = 0.0f;
  for (std::int32_t y = 0; y < win; ++y) {
    const float* h0 = rows[y & 1];
    float* h1 = rows[(y + 1) & 1];
    InterpolateRow(image, iy + y + 1, ix, ax, win, h1);
    const float* t = tmpl_ + y * kStride;
    for (std::int32_t x = 0; x < win; ++x) sum += std::fabs(by * h0[x] + ay * h1[x] - t[x]);
  }
  return sum / static_cast<float>(win * win);
}

TrackStatus LucasKanade::TrackPoint(const IPyramid& from, const IPyramid& to, const Vec2f& p0,
                                    const Vec2f& guess, std::int32_t levels,
                                    const LucasKanadeParams& params, Vec2f* result,
                                    float* error) {
  const std::int32_t win = params.window;
  const float half = static_cast<float>((win - 1) / 2);
  const float n_pixels = static_cast<float>(win * win);
  const float eps2 = params.epsilon * params.epsilon;
  Vec2f v = guess * (1.0f / static_cast<float>(1 << levels));  // position at level `levels`
  bool converged = false;
  for (std::int32_t level = levels; level >= 0; --level) {
    const float scale = 1.0f / static_cast<float>(1 << level);
    if (level < levels) v *= 2.0f;  // Eq. 7 (v is absolute: g + d)
    const ConstGreyView I = from.level(level);
    const ConstGreyView J = to.level(level);
    const float tx = p0.x() * scale - half;
    const float ty = p0.y() * scale - half;
    if (!WindowInRange(tx, ty, win, I.width(), I.height())) {
      if (level == 0) return TrackStatus::kLostOutOfImage;
      continue;
    }
    SampleTemplate(I, tx, ty, win);
    // G (Eq. 24) on 4-float vectors over the padded rows (padding gradients are zero).
    V4 s11 = {0.0f, 0.0f, 0.0f, 0.0f}, s12 = s11, s22 = s11;
    const std::int32_t padded = PaddedWidth(win);
    for (std::int32_t y = 0; y < win; ++y) {
      const float* dx = gx_ + y * kStride;
      const float* dy = gy_ + y * kStride;
      for (std::int32_t x = 0; x < padded; x += 4) {
        const V4 u = Load4(dx + x);
        const V4 w = Load4(dy + x);
        s11 += u * u;
        s12 += u * w;
        s22 += w * w;
      }
    }
    const float a11 = (s11[0] + s11[1]) + (s11[2] + s11[3]);
    const float a12 = (s12[0] + s12[1]) + (s12[2] + s12[3]);
    const float a22 = (s22[0] + s22[1]) + (s22[2] + s22[3]);
    // OpenCV's normalisation (see the header): G / 1024 and lambda_min / N.
    const float c11 = a11 * (1.0f / 1024.0f);
    const float c12 = a12 * (1.0f / 1024.0f);
    const float c22 = a22 * (1.0f / 1024.0f);
    const float min_eig =
        (c11 + c22 - std::sqrt((c11 - c22) * (c11 - c22) + 4.0f * c12 * c12)) /
        (2.0f * n_pixels);
    const float det = c11 * c22 - c12 * c12;
    if (!(min_eig >= params.min_eigen_threshold) || !(det >= FLT_EPSILON)) {
      if (level == 0) return TrackStatus::kLostSmallEigenvalue;
      continue;
    }
    const float inv_det = 1.0f / (a11 * a22 - a12 * a12);
    Vec2f prev_delta(0.0f, 0.0f);
    converged = false;
    for (std::int32_t k = 0; k < params.max_iterations; ++k) {
      const float nx = v.x() - half;
      const float ny = v.y() - half;
      if (!WindowInRange(nx, ny, win, J.width(), J.height())) {
        if (level == 0) return TrackStatus::kLostOutOfImage;
        break;
      }
      float b1 = 0.0f, b2 = 0.0f;
      Mismatch(J, nx, ny, win, &b1, &b2);
      const Vec2f delta((a12 * b2 - a22 * b1) * inv_det, (a12 * b1 - a11 * b2) * inv_det);
      v += delta;
      if (delta.squaredNorm() <= eps2) {
        converged = true;
        break;
      }
      if (k > 0 && std::fabs(delta.x() + prev_delta.x()) < 0.01f &&
          std::fabs(delta.y() + prev_delta.y()) < 0.01f) {
        v -= 0.5f * delta;  // oscillating: settle in the middle
        converged = true;
        break;
      }
      prev_delta = delta;
    }
  }
  const ConstGreyView J0 = to.level(0);
  if (!(v.x() >= 0.0f && v.y() >= 0.0f && v.x() <= static_cast<float>(J0.width() - 1) &&
        v.y() <= static_cast<float>(J0.height() - 1))) {
    return TrackStatus::kLostOutOfImage;  // NaN included
  }
  *result = v;
  *error = MeanAbsResidual(J0, v.x() - half, v.y() - half, win);
  if (!converged && params.reject_not_converged) return TrackStatus::kLostNotConverged;
  return TrackStatus::kTracked;
}

Status LucasKanade::Track(const IPyramid& prev, const IPyramid& next,
                          Span<const Vec2f> prev_points, Span<Vec2f> next_points,
                          Span<TrackStatus> status, Span<float> error,
                          const LucasKanadeParams& params) {
  RBSLAM_TRY(params.Validate());
  if (prev.empty() || next.empty()) return Status::InvalidArgument();
  if (prev.level(0).width() != next.level(0).width() ||
      prev.level(0).height() != next.level(0).height()) {
    return Status::InvalidArgument();
  }
  const std::size_t n = prev_points.size();
  if (next_points.size() != n || status.size() != n || (!error.empty() && error.size() != n)) {
    return Status::InvalidArgument();
  }
  std::int32_t levels = params.max_level;
  if (levels > prev.levels() - 1) levels = prev.levels() - 1;
  if (levels > next.levels() - 1) levels = next.levels() - 1;
  // Any input coordinate beyond this is absurd (and keeps every float -> int cast defined).
  const float kLimit = 4.0f * static_cast<float>(kMaxImageSide);
  auto sane = [&](const Vec2f& p) {
    return std::fabs(p.x()) <= kLimit && std::fabs(p.y()) <= kLimit;  // false for NaN
  };
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2f p0 = prev_points[i];
    const Vec2f guess = params.use_initial_guess ? next_points[i] : p0;
    float err = 0.0f;
    Vec2f result = p0;
    TrackStatus s = TrackStatus::kLostInvalidInput;
    if (sane(p0) && sane(guess)) {
      s = TrackPoint(prev, next, p0, guess, levels, params, &result, &err);
    }
    if (s == TrackStatus::kTracked && params.max_error > 0.0f && err > params.max_error) {
      s = TrackStatus::kLostLargeError;
    }
    if (s == TrackStatus::kTracked && params.forward_backward_threshold > 0.0f) {
      Vec2f back = result;
      float back_err = 0.0f;
      const TrackStatus sb = TrackPoint(next, prev, result, result, levels, params, &back,
                                        &back_err);
      if (sb != TrackStatus::kTracked ||
          (back - p0).squaredNorm() >
              params.forward_backward_threshold * params.forward_backward_threshold) {
        s = TrackStatus::kLostForwardBackward;
      }
    }
    next_points[i] = result;
    status[i] = s;
    if (!error.empty()) error[i] = err;
  }
  return Status::Ok();
}

}  // namespace rbslam::vision
