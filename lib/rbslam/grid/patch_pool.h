// PatchPool: a fixed pool of reference-counted map patches shared by every particle's grid
// (copy-on-write), on rbslam/base/shared_pool.h. A patch is kPatchSide x kPatchSide log-odds
// cells (int8, see log_odds.h).
//
//   * Allocate() hands out a zeroed ("unknown") patch with one reference.
//   * Retain()/Release() count the particles' tables that point at a patch; the patch returns
//     to the free list when the count reaches zero.
//   * Clone() copies a shared patch for a particle that is about to write into it.
// Exhaustion is reported as Status::ResourceExhausted (never an assertion).
//
// PatchPoolBase is size-erased (pointers into the storage of PatchPool<N>), so every algorithm
// exists once whatever the capacity.
// Size: PatchPool<N> = N * (1024 + 2 + 2) bytes + ~48 (N = 4096: ~4.1 MB).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/shared_pool.h"
#include "rbslam/base/status.h"

namespace rbslam {

/// Cells along one side of a patch (32 x 32 = 1024 cells = 1 KB per patch).
constexpr int kPatchSide = 32;
constexpr int kPatchShift = 5;  ///< log2(kPatchSide)
constexpr int kPatchCells = kPatchSide * kPatchSide;
/// Patch id meaning "not allocated" (reads as unknown).
constexpr std::uint16_t kNoPatch = kNoSharedItem;
/// Largest pool a 16-bit patch id can address.
constexpr int kMaxPoolPatches = kMaxSharedItems;

/// One patch's cells. Size: 1024 bytes.
struct PatchCells {
  std::int8_t cells[kPatchCells];  ///< log-odds, row-major [-]
};
static_assert(sizeof(PatchCells) == kPatchCells, "PatchCells: 1 byte per cell");

class PatchPoolBase : public SharedPoolOf<PatchCells> {
 public:
  [[nodiscard]] const std::int8_t* cells(std::uint16_t id) const {
    return static_cast<const PatchCells*>(bytes(id))->cells;
  }
  /// Cells of an unshared patch (asserts refcount == 1).
  [[nodiscard]] std::int8_t* mutable_cells(std::uint16_t id) { return mutable_get(id).cells; }

 protected:
  PatchPoolBase(PatchCells* cells, std::uint16_t* refcounts, std::uint16_t* free_list,
                int capacity)
      : SharedPoolOf<PatchCells>(cells, refcounts, free_list, capacity) {}
  ~PatchPoolBase() = default;
};

template <int kPatches>
class PatchPool final : public PatchPoolBase {
  static_assert(kPatches > 0 && kPatches <= kMaxPoolPatches, "PatchPool: 1..65535 patches");

 public:
  PatchPool() : PatchPoolBase(cells_storage_, refcount_storage_, free_storage_, kPatches) {}

 private:
  PatchCells cells_storage_[static_cast<std::size_t>(kPatches)];
  std::uint16_t refcount_storage_[static_cast<std::size_t>(kPatches)];
  std::uint16_t free_storage_[static_cast<std::size_t>(kPatches)];
};
static_assert(sizeof(PatchPool<1>) <= 1024 + 4 + 56, "PatchPool budget: 1028 B per patch + 56");

}  // namespace rbslam
