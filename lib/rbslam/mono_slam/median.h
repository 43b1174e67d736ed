// Median of a small array in place (insertion sort: n ≤ kMaxFeatures, bounded, no recursion).
#pragma once

#include <cstdint>

namespace rbslam::mono_slam {

/// Sorts v[0..n) ascending and returns its median (mean of the two middle values for even n);
/// n ≥ 1.
inline float MedianInPlace(float* v, std::int32_t n) {
  for (std::int32_t i = 1; i < n; ++i) {
    const float x = v[i];
    std::int32_t j = i;
    while (j > 0 && v[j - 1] > x) {
      v[j] = v[j - 1];
      --j;
    }
    v[j] = x;
  }
  return n % 2 == 1 ? v[n / 2] : 0.5f * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace rbslam::mono_slam
