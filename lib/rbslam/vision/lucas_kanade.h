// Pyramidal Lucas-Kanade feature tracking in Bouguet's formulation ("Pyramidal implementation
// of the Lucas Kanade feature tracker", Intel 2000, Sec. 2.4 "summary of the algorithm").
// For every point u (level-0 pixel) and level L = L_m .. 0 (u^L = u / 2^L, Eq. 5):
//   - template: the (w x w) window of I^L around u^L, sampled bilinearly at sub-pixel
//     positions; its gradients Ix, Iy are the 3x3 Scharr derivative ([3 10 3]^T [-1 0 1] / 32,
//     grey levels per px) of the bilinearly sampled (w + 2)^2 patch. Sampling then
//     differentiating equals OpenCV's differentiating then sampling (both linear), but no
//     gradient images are stored.
//   - spatial gradient matrix G = sum [Ix^2 IxIy; IxIy Iy^2] (Eq. 24); the point is lost
//     (kLostSmallEigenvalue) when lambda_min(G) / (1024 N) < min_eigen_threshold, N = w^2,
//     or det(G) / 1024^2 < FLT_EPSILON. This is OpenCV's normalised minimum eigenvalue (its
//     derivatives are raw Scharr = 32 x ours and it scales by 2^-20 and divides by N), so
//     OpenCV thresholds (default 1e-4) carry over; 1e-4 means lambda_min / N > 0.10 (grey/px)^2.
//   - iterations k = 1..max_iterations (Eq. 29-33): image mismatch b = sum (J(x + v) - I(x)) *
//     [Ix Iy], step eta = -G^-1 b, v += eta; stop when |eta| <= epsilon [px] or when the step
//     undoes the previous one (|eta + eta_prev| < 0.01 px per axis: v -= eta / 2, OpenCV).
//   - guess for the next level g^{L-1} = 2 (g^L + d^L) (Eq. 7).
// The window may reach out of the image by up to its size (samples clamped to the border;
// OpenCV accepts the same range and reads its padded pyramid border); a point whose window
// leaves that range or whose result is outside the image is kLostOutOfImage.
// Error: mean |J - I| over the window at the final position [grey levels] (OpenCV's err with
// OPTFLOW_LK_GET_MIN_EIGENVALS unset).
// Forward-backward check (Kalal et al. 2010): track the result back from J to I (starting at
// the forward result, no guess); lost (kLostForwardBackward) when it lands more than
// forward_backward_threshold px from the start.
// Arithmetic: float. J is sampled separably (each image row interpolated horizontally once per
// iteration, then rows blended vertically), the mismatch sums run on two 4-float generic
// vectors (GCC/Clang vector_size: SSE, NEON, or scalar code on Cortex-M) with a fixed
// summation order, so there is no -ffast-math and no dependence on auto-vectorisation.
// next_points of a point lost before the end (out of image, small eigenvalue, invalid) is its
// start; not-converged, large-error and forward-backward-rejected points get the result.
// Size: LucasKanade = 4 (33^2 + 3 x 31 x 32) floats of workspace = 16.3 KB.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/types.h"
#include "rbslam/vision/pyramid.h"

namespace rbslam::vision {

enum class TrackStatus : std::uint8_t {
  kTracked = 0,
  kLostOutOfImage,        ///< window left the image, or the result lies outside it
  kLostSmallEigenvalue,   ///< G too weak / singular (no texture, aperture problem)
  kLostNotConverged,      ///< max_iterations at level 0 without |eta| <= epsilon (if rejected)
  kLostForwardBackward,   ///< the backward track does not return to the start
  kLostLargeError,        ///< mean |J - I| above max_error (if set)
  kLostInvalidInput,      ///< NaN/inf or absurd input point or guess
};

/// Name of a TrackStatus (static string).
const char* TrackStatusName(TrackStatus status);

struct LucasKanadeParams {
  static constexpr std::int32_t kMinWindow = 7;   ///< [px]
  static constexpr std::int32_t kMaxWindow = 31;  ///< [px]

  std::int32_t window = 21;               ///< odd, [7, 31] [px] (OpenCV winSize 21 x 21)
  std::int32_t max_level = 3;             ///< coarsest level used L_m, [0, 4] [-]
  std::int32_t max_iterations = 30;       ///< per level, [1, 100] [-]
  float epsilon = 0.01f;                  ///< stop when |eta| <= epsilon, (0, 10] [px]
  float min_eigen_threshold = 1e-4f;      ///< OpenCV-normalised lambda_min, [0, 1e6] [-]
  float forward_backward_threshold = 0;   ///< > 0: enable the check, [0, 1e4] [px]
  float max_error = 0;                    ///< > 0: lose points with a larger error [grey]
  bool use_initial_guess = false;         ///< start level L_m from next_points (as OpenCV)
  bool reject_not_converged = false;      ///< kLostNotConverged instead of accepting

  /// InvalidArgument for any value outside the documented ranges (NaN included).
  [[nodiscard]] Status Validate() const;
};

class LucasKanade {
 public:
  LucasKanade() = default;
  LucasKanade(const LucasKanade&) = delete;
  LucasKanade& operator=(const LucasKanade&) = delete;

  /// Tracks prev_points (level-0 pixels of prev's image) into next. next_points: output, and
  /// with use_initial_guess the input guess. status: one per point. error: one per point or
  /// empty. Levels used: min(max_level, prev.levels() - 1, next.levels() - 1).
  /// InvalidArgument for bad params, empty pyramids, pyramids of different level-0 sizes or
  /// spans of the wrong sizes; outputs unchanged on error. A bad point is a per-point status.
  Status Track(const IPyramid& prev, const IPyramid& next, Span<const Vec2f> prev_points,
               Span<Vec2f> next_points, Span<TrackStatus> status, Span<float> error,
               const LucasKanadeParams& params);

 private:
  static constexpr std::int32_t kExtSide = LucasKanadeParams::kMaxWindow + 2;
  static constexpr std::int32_t kStride = 32;  ///< padded template row (multiple of 8 >= 31)

  TrackStatus TrackPoint(const IPyramid& from, const IPyramid& to, const Vec2f& p0,
                         const Vec2f& guess, std::int32_t levels,
                         const LucasKanadeParams& params, Vec2f* result, float* error);
  /// Samples the template window (+1 px border) of `image` at top-left (fx, fy) and computes
  /// its Scharr gradients into tmpl_ / gx_ / gy_ (padding columns zero).
  void SampleTemplate(ConstGreyView image, float fx, float fy, std::int32_t win);
  /// b = sum (J - I) [Ix Iy] over the window at top-left (fx, fy) of `image`.
  void Mismatch(ConstGreyView image, float fx, float fy, std::int32_t win, float* b1,
                float* b2) const;
  /// Mean |J - I| over the window.
  float MeanAbsResidual(ConstGreyView image, float fx, float fy, std::int32_t win) const;

  float ext_[kExtSide * kExtSide];                               ///< sampled patch [grey]
  float tmpl_[LucasKanadeParams::kMaxWindow * kStride];          ///< I window [grey]
  float gx_[LucasKanadeParams::kMaxWindow * kStride];            ///< Ix [grey/px]
  float gy_[LucasKanadeParams::kMaxWindow * kStride];            ///< Iy [grey/px]
};

static_assert(sizeof(LucasKanade) == 4 * (33 * 33 + 3 * 31 * 32), "LucasKanade workspace");

}  // namespace rbslam::vision
