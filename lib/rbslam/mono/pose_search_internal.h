// Internals shared by the PoseSearchCore translation units (pose_search_core.cc,
// pose_search_coarse_to_fine.cc, pose_search_finish.cc). Not part of the API.
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/mono/bearing_set.h"
#include "rbslam/mono/pose_search_core.h"

namespace rbslam::mono::internal {

// SoA lanes of PoseSearchBuffers::floats.
enum Lane : std::size_t { kQ1x, kQ1y, kQ1z, kQ2x, kQ2y, kQ2z, kNx, kNy, kNz, kNsq };

inline float* LanePtr(const PoseSearchBuffers& b, Lane lane) {
  return b.floats + static_cast<std::size_t>(lane) * b.lane_stride;
}

/// The loaded (unit) bearings as a BearingSet.
BearingSet Bearings(const PoseSearchBuffers& b, std::int32_t n);

/// Inserts `s` into best[0, *count) sorted by score (descending; stable), keeping `cap`.
void InsertTopK(const PoseSearchCore::Scored& s, PoseSearchCore::Scored* best, std::size_t* count,
                std::size_t cap);

/// Local maxima over a sparse list with Chebyshev radius `radius` [fine steps] and score
/// > threshold: a cell survives if no other cell in range has a higher score (ties: the
/// earlier one wins); the survivors go through InsertTopK. The cells' offsets must be distinct
/// (every list of a search is: each level scores a cell once).
void SparseNms(const PoseSearchCore::Scored* cells, std::size_t n, std::int32_t radius,
               float threshold, PoseSearchCore::Scored* best, std::size_t* count,
               std::size_t cap);
/// SparseNms for a list that is a whole box lattice of dims[0] × dims[1] × dims[2] cells in
/// lexicographic order (the coarse-to-fine level 0), with the radius one lattice spacing: the
/// 26 index neighbours are exactly the cells in range, so this is SparseNms in O(26·n).
void LatticeNms(const PoseSearchCore::Scored* cells, const std::int32_t dims[3], float threshold,
                PoseSearchCore::Scored* best, std::size_t* count, std::size_t cap);

/// Step 3's list: `best[0, n)` holds local maxima sorted by score (descending), found with a
/// zero threshold when config.refine_local_maxima > 0. Returns how many go to steps 4-5: those
/// above `threshold` (at most `cap`), and at least the first refine_local_maxima.
std::size_t StepThreeCount(const PoseSearchCore::Scored* best, std::size_t n, float threshold,
                           std::size_t cap, std::size_t refine_local_maxima);

/// Median angle between q1 and R q2 over the masked points [rad] (0 if none).
float MedianParallax(const BearingSet& bearings, std::uint64_t mask, const Mat3f& R);

}  // namespace rbslam::mono::internal
