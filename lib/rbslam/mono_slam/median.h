// Median of a small array in place: iterative quickselect (Hoare partition around the middle
// element, the side holding the rank kept), O(n) on average, O(n²) at worst, bounded loops, no
// recursion. n ≤ kMaxFeatures in the filter (scale start per candidate, key-frame parallax).
#pragma once

#include <cstdint>

namespace rbslam::mono_slam {
namespace internal {

/// Rearranges v[0..n) so that v[k] holds the value of rank k (ascending), every element
/// before it is ≤ v[k] and every element after it ≥ v[k]; returns v[k]. 0 ≤ k < n.
inline float SelectInPlace(float* v, std::int32_t n, std::int32_t k) {
  std::int32_t lo = 0;
  std::int32_t hi = n - 1;
  while (lo < hi) {
    const float pivot = v[lo + (hi - lo) / 2];
    std::int32_t i = lo;
    std::int32_t j = hi;
    while (i <= j) {  // each pass moves i up or j down: at most hi - lo + 1 steps
      while (v[i] < pivot) ++i;
      while (v[j] > pivot) --j;
      if (i <= j) {
        const float t = v[i];
        v[i] = v[j];
        v[j] = t;
        ++i;
        --j;
      }
    }
    // [lo, j] ≤ pivot ≤ [i, hi]; between them (j < m < i) the elements equal the pivot.
    if (k <= j) {
      hi = j;
    } else if (k >= i) {
      lo = i;
    } else {
      break;
    }
  }
  return v[k];
}

}  // namespace internal

/// The median of v[0..n) (mean of the two middle values for even n), reordering v; n ≥ 1.
/// The same value as sorting and taking the middle.
inline float MedianInPlace(float* v, std::int32_t n) {
  const float upper = internal::SelectInPlace(v, n, n / 2);
  if (n % 2 == 1) return upper;
  // The lower middle: the largest of v[0..n/2), all ≤ upper after the selection.
  float lower = v[0];
  for (std::int32_t i = 1; i < n / 2; ++i) lower = v[i] > lower ? v[i] : lower;
  return 0.5f * (lower + upper);
}

}  // namespace rbslam::mono_slam
