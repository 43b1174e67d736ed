#include "rbslam/vision/lucas_kanade.h"

#include <cfloat>
#include <cmath>

namespace rbslam::vision {
namespace {

constexpr std::int32_t kLanes = 8;

/// Integer top-left pixel and bilinear weights of a sub-pixel position (range-checked by the
/// caller: |fx|, |fy| well inside int32).
struct Bilinear {
  std::int32_t ix;
  std::int32_t iy;
  float w00, w01, w10, w11;  ///< (ix, iy), (ix + 1, iy), (ix, iy + 1), (ix + 1, iy + 1)
};

inline Bilinear MakeBilinear(float fx, float fy) {
  const float flx = std::floor(fx);
  const float fly = std::floor(fy);
  Bilinear b;
  b.ix = static_cast<std::int32_t>(flx);
  b.iy = static_cast<std::int32_t>(fly);
  const float ax = fx - flx;
  const float ay = fy - fly;
  b.w00 = (1.0f - ax) * (1.0f - ay);
  b.w01 = ax * (1.0f - ay);
  b.w10 = (1.0f - ax) * ay;
  b.w11 = ax * ay;
  return b;
}

inline std::int32_t Clamp(std::int32_t v, std::int32_t lo, std::int32_t hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

/// Bilinear sample at (x + a_x, y + a_y) with the pixels clamped to the image (replicated
/// border).
inline float SampleClamped(ConstGreyView im, std::int32_t x, std::int32_t y, const Bilinear& b) {
  const std::int32_t x0 = Clamp(x, 0, im.width() - 1);
  const std::int32_t x1 = Clamp(x + 1, 0, im.width() - 1);
  const std::uint8_t* r0 = im.row(Clamp(y, 0, im.height() - 1));
  const std::uint8_t* r1 = im.row(Clamp(y + 1, 0, im.height() - 1));
  return b.w00 * static_cast<float>(r0[x0]) + b.w01 * static_cast<float>(r0[x1]) +
         b.w10 * static_cast<float>(r1[x0]) + b.w11 * static_cast<float>(r1[x1]);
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
  const Bilinear b = MakeBilinear(fx - 1.0f, fy - 1.0f);
  const bool inside = b.ix >= 0 && b.iy >= 0 && b.ix + side <= image.width() - 1 &&
                      b.iy + side <= image.height() - 1;
  for (std::int32_t y = 0; y < side; ++y) {
    float* e = ext_ + y * kExtSide;
    if (inside) {
      const std::uint8_t* r0 = image.row(b.iy + y) + b.ix;
      const std::uint8_t* r1 = image.row(b.iy + y + 1) + b.ix;
      for (std::int32_t x = 0; x < side; ++x) {
        e[x] = b.w00 * static_cast<float>(r0[x]) + b.w01 * static_cast<float>(r0[x + 1]) +
               b.w10 * static_cast<float>(r1[x]) + b.w11 * static_cast<float>(r1[x + 1]);
      }
    } else {
      for (std::int32_t x = 0; x < side; ++x) e[x] = SampleClamped(image, b.ix + x, b.iy + y, b);
    }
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
  const Bilinear b = MakeBilinear(fx, fy);
  const std::int32_t padded = PaddedWidth(win);
  const bool inside = b.ix >= 0 && b.iy >= 0 && b.ix + padded <= image.width() - 1 &&
                      b.iy + win <= image.height() - 1;
  float acc1[kLanes] = {};
  float acc2[kLanes] = {};
  if (inside) {
    // Separable bilinear: each image row is interpolated horizontally once (it serves window
    // rows y - 1 and y), then rows are blended vertically.
    const float ax = b.w01 + b.w11;  // horizontal fraction
    const float ay = b.w10 + b.w11;  // vertical fraction
    const float bx = 1.0f - ax;
    const float by = 1.0f - ay;
    float rows[2][kStride];
    auto horizontal = [&](std::int32_t image_row, float* out) {
      const std::uint8_t* r = image.row(image_row) + b.ix;
      for (std::int32_t x = 0; x < padded; ++x) {
        out[x] = bx * static_cast<float>(r[x]) + ax * static_cast<float>(r[x + 1]);
      }
    };
    horizontal(b.iy, rows[0]);
    for (std::int32_t y = 0; y < win; ++y) {
      const float* h0 = rows[y & 1];
      float* h1 = rows[(y + 1) & 1];
      horizontal(b.iy + y + 1, h1);
      const float* t = tmpl_ + y * kStride;
      const float* dx = gx_ + y * kStride;
      const float* dy = gy_ + y * kStride;
      for (std::int32_t x0 = 0; x0 < padded; x0 += kLanes) {
        for (std::int32_t k = 0; k < kLanes; ++k) {
          const std::int32_t x = x0 + k;
          const float d = by * h0[x] + ay * h1[x] - t[x];
          acc1[k] += d * dx[x];
          acc2[k] += d * dy[x];
        }
      }
    }
  } else {
    for (std::int32_t y = 0; y < win; ++y) {
      const float* t = tmpl_ + y * kStride;
      const float* dx = gx_ + y * kStride;
      const float* dy = gy_ + y * kStride;
      for (std::int32_t x = 0; x < win; ++x) {
        const float d = SampleClamped(image, b.ix + x, b.iy + y, b) - t[x];
        acc1[x % kLanes] += d * dx[x];
        acc2[x % kLanes] += d * dy[x];
      }
    }
  }
  float s1 = 0.0f, s2 = 0.0f;
  for (std::int32_t k = 0; k < kLanes; ++k) {
    s1 += acc1[k];
    s2 += acc2[k];
  }
  *b1 = s1;
  *b2 = s2;
}

float LucasKanade::MeanAbsResidual(ConstGreyView image, float fx, float fy,
                                   std::int32_t win) const {
  const Bilinear b = MakeBilinear(fx, fy);
  float sum = 0.0f;
  for (std::int32_t y = 0; y < win; ++y) {
    const float* t = tmpl_ + y * kStride;
    for (std::int32_t x = 0; x < win; ++x) {
      sum += std::fabs(SampleClamped(image, b.ix + x, b.iy + y, b) - t[x]);
    }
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
    float a11 = 0.0f, a12 = 0.0f, a22 = 0.0f;
    for (std::int32_t y = 0; y < win; ++y) {
      const float* dx = gx_ + y * kStride;
      const float* dy = gy_ + y * kStride;
      for (std::int32_t x = 0; x < win; ++x) {
        a11 += dx[x] * dx[x];
        a12 += dx[x] * dy[x];
        a22 += dy[x] * dy[x];
      }
    }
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
