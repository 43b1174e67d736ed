// LandmarkTable: one particle's map as a table of references into the shared landmark pool,
// sorted by track id (binary search; at most kMaxLandmarksPerParticle entries). Resampling
// copies tables (and retains the landmarks they name), never landmarks. The per-particle
// bookkeeping (when the track was last seen, outlier streak) lives in the entry, not in the
// shared landmark, so it never forces a copy-on-write clone.
// Size: LandmarkRef 12 bytes; a table is a Span of them plus a count.
#pragma once

#include <cstdint>

#include "rbslam/base/span.h"

namespace rbslam::mono_slam {

/// One entry. Size: 12 bytes.
struct LandmarkRef {
  std::uint32_t track_id = 0;       ///< the landmark's track [-]
  std::uint32_t last_seen = 0;      ///< key-frame index of its last observation by this particle [-]
  std::uint16_t id = 0;             ///< landmark id in the shared pool [-]
  std::uint8_t outlier_streak = 0;  ///< consecutive key frames it was gated out [-]
  std::uint8_t reserved = 0;        ///< padding [-]
};
static_assert(sizeof(LandmarkRef) == 12, "LandmarkRef budget: 12 bytes");

/// Index of `track_id` in the sorted entries[0..count), or -1.
int FindLandmark(Span<const LandmarkRef> entries, std::int32_t count, std::uint32_t track_id);

/// Inserts `ref` in order (count grows by one). False when full or the track is present.
bool InsertLandmark(Span<LandmarkRef> entries, std::int32_t* count, const LandmarkRef& ref);

/// Removes entry `index` (count shrinks by one), keeping the order.
void RemoveLandmarkAt(Span<LandmarkRef> entries, std::int32_t* count, std::int32_t index);

}  // namespace rbslam::mono_slam
