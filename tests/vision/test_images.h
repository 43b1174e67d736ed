// Synthetic images for the vision tests.
//   Texture: a sum of random plane waves, 128 + sum_k a_k sin(u_k x + v_k y + phi_k) (wavelengths
//   7..160 px log-uniform, amplitude ~ sqrt(wavelength), random directions). Any affine warp of it is again a sum of plane waves, so warped
//   frames are rendered exactly (no resampling): RenderWarped(next) with
//   next(x) = tex(M^-1 (x - c - t) + c), i.e. a point p of the unwarped texture moves to
//   c + M (p - c) + t.
//   Checkerboard: squares of `square` px, corners between pixels square*k - 1 and square*k.
#pragma once

#include <cmath>
#include <cstdint>

#include "rbslam/base/random.h"
#include "rbslam/geometry/types.h"
#include "rbslam/vision/image.h"

namespace rbslam::vision::test {

struct Wave {
  double u = 0, v = 0, phase = 0, amp = 0;  ///< [rad/px], [rad/px], [rad], [grey]
};

constexpr int kWaves = 20;
constexpr int kMaxSide = 640;

struct Texture {
  Wave waves[kWaves];
};

inline Texture MakeTexture(std::uint64_t seed) {
  Pcg32 rng;
  rng.Seed(seed);
  Texture t;
  const double kPi = 3.14159265358979323846;
  for (Wave& w : t.waves) {
    // Log-uniform wavelengths in [7, 160] px, amplitude rising with the wavelength (a rough
    // 1/f spectrum, like natural images: the coarse pyramid levels keep texture).
    const double wavelength = 7.0 * std::exp(std::log(160.0 / 7.0) * static_cast<double>(rng.Uniform01()));
    const double dir = 2.0 * kPi * static_cast<double>(rng.Uniform01());
    w.u = 2.0 * kPi / wavelength * std::cos(dir);
    w.v = 2.0 * kPi / wavelength * std::sin(dir);
    w.phase = 2.0 * kPi * static_cast<double>(rng.Uniform01());
    w.amp = (2.0 + 4.0 * static_cast<double>(rng.Uniform01())) * std::sqrt(wavelength / 7.0);
  }
  return t;
}

/// 2-D affine warp x -> c + M (x - c) + t.
struct Warp {
  double m00 = 1, m01 = 0, m10 = 0, m11 = 1;
  double cx = 0, cy = 0, tx = 0, ty = 0;
  static Warp Translation(double tx, double ty) {
    Warp w;
    w.tx = tx;
    w.ty = ty;
    return w;
  }
  /// Rotation by `angle` [rad] and scale `s` about (cx, cy), then translation.
  static Warp Similarity(double s, double angle, double cx, double cy, double tx, double ty) {
    Warp w;
    w.m00 = s * std::cos(angle);
    w.m01 = -s * std::sin(angle);
    w.m10 = s * std::sin(angle);
    w.m11 = s * std::cos(angle);
    w.cx = cx;
    w.cy = cy;
    w.tx = tx;
    w.ty = ty;
    return w;
  }
  Vec2f Apply(const Vec2f& p) const {
    const double dx = p.x() - cx, dy = p.y() - cy;
    return Vec2f(static_cast<float>(cx + m00 * dx + m01 * dy + tx),
                 static_cast<float>(cy + m10 * dx + m11 * dy + ty));
  }
};

/// Renders tex warped by `warp` into `out` (separable: sin(a + b) = sin a cos b + cos a sin b).
inline void RenderWarped(const Texture& tex, const Warp& warp, GreyView out) {
  static float sx[kWaves][kMaxSide], cx[kWaves][kMaxSide];
  static float sy[kWaves][kMaxSide], cy[kWaves][kMaxSide];
  static float acc[kMaxSide];
  // q = Minv (x - c - t) + c = Minv x + off.
  const double det = warp.m00 * warp.m11 - warp.m01 * warp.m10;
  const double i00 = warp.m11 / det, i01 = -warp.m01 / det;
  const double i10 = -warp.m10 / det, i11 = warp.m00 / det;
  const double bx = warp.cx + warp.tx, by = warp.cy + warp.ty;
  const double offx = warp.cx - (i00 * bx + i01 * by);
  const double offy = warp.cy - (i10 * bx + i11 * by);
  for (int k = 0; k < kWaves; ++k) {
    const Wave& w = tex.waves[k];
    // u q_x + v q_y + phi = (u i00 + v i10) x + (u i01 + v i11) y + (u offx + v offy + phi)
    const double ux = w.u * i00 + w.v * i10;
    const double uy = w.u * i01 + w.v * i11;
    const double ph = w.u * offx + w.v * offy + w.phase;
    for (int x = 0; x < out.width(); ++x) {
      sx[k][x] = static_cast<float>(w.amp * std::sin(ux * x));
      cx[k][x] = static_cast<float>(w.amp * std::cos(ux * x));
    }
    for (int y = 0; y < out.height(); ++y) {
      sy[k][y] = static_cast<float>(std::sin(uy * y + ph));
      cy[k][y] = static_cast<float>(std::cos(uy * y + ph));
    }
  }
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) acc[x] = 128.0f;
    for (int k = 0; k < kWaves; ++k) {
      const float a = cy[k][y], b = sy[k][y];
      for (int x = 0; x < out.width(); ++x) acc[x] += sx[k][x] * a + cx[k][x] * b;
    }
    std::uint8_t* row = out.row(y);
    for (int x = 0; x < out.width(); ++x) {
      float v = acc[x] + 0.5f;
      v = v < 0.0f ? 0.0f : (v > 255.0f ? 255.0f : v);
      row[x] = static_cast<std::uint8_t>(v);
    }
  }
}

inline void RenderTexture(const Texture& tex, GreyView out) { RenderWarped(tex, Warp(), out); }

inline void Fill(GreyView out, std::uint8_t value) {
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) out.row(y)[x] = value;
  }
}

/// Checkerboard: 40 / 215 squares of `square` px, starting dark at (0, 0).
inline void RenderCheckerboard(GreyView out, int square) {
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) {
      out.row(y)[x] = (((x / square) + (y / square)) % 2 == 0) ? 40 : 215;
    }
  }
}

/// Uniform random pixels.
inline void RenderNoise(GreyView out, std::uint64_t seed) {
  Pcg32 rng;
  rng.Seed(seed);
  for (int y = 0; y < out.height(); ++y) {
    for (int x = 0; x < out.width(); ++x) out.row(y)[x] = static_cast<std::uint8_t>(rng.NextU32() >> 24);
  }
}

}  // namespace rbslam::vision::test
