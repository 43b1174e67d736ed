#include "rbslam/mono_slam/landmark_table.h"

namespace rbslam::mono_slam {
namespace {

/// First index in [0, count) whose track id is >= track_id.
std::int32_t LowerBound(Span<const LandmarkRef> entries, std::int32_t count,
                        std::uint32_t track_id) {
  std::int32_t lo = 0;
  std::int32_t hi = count;
  while (lo < hi) {  // halves each pass: at most 32 passes
    const std::int32_t mid = lo + (hi - lo) / 2;
    if (entries[static_cast<std::size_t>(mid)].track_id < track_id) {
      lo = mid + 1;
    } else {
      hi = mid;
    }
  }
  return lo;
}

}  // namespace

int FindLandmark(Span<const LandmarkRef> entries, std::int32_t count, std::uint32_t track_id) {
  const std::int32_t i = LowerBound(entries, count, track_id);
  return i < count && entries[static_cast<std::size_t>(i)].track_id == track_id ? i : -1;
}

bool InsertLandmark(Span<LandmarkRef> entries, std::int32_t* count, const LandmarkRef& ref) {
  if (*count >= static_cast<std::int32_t>(entries.size())) return false;
  const std::int32_t i = LowerBound(entries, *count, ref.track_id);
  if (i < *count && entries[static_cast<std::size_t>(i)].track_id == ref.track_id) return false;
  for (std::int32_t k = *count; k > i; --k) {
    entries[static_cast<std::size_t>(k)] = entries[static_cast<std::size_t>(k - 1)];
  }
  entries[static_cast<std::size_t>(i)] = ref;
  ++*count;
  return true;
}

void RemoveLandmarkAt(Span<LandmarkRef> entries, std::int32_t* count, std::int32_t index) {
  RBSLAM_ASSERT(index >= 0 && index < *count);
  for (std::int32_t k = index; k + 1 < *count; ++k) {
    entries[static_cast<std::size_t>(k)] = entries[static_cast<std::size_t>(k + 1)];
  }
  --*count;
}

}  // namespace rbslam::mono_slam
