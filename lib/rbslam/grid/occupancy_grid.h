// OccupancyGrid: one particle's log-odds occupancy map, stored copy-on-write as a directory of
// patch ids into a shared PatchPool (patch_pool.h).
//
// Cells: int8 quantised log-odds, value q means log-odds q * kLogOddsUnit (0.1 nat); 0 = unknown
// (p = 0.5). Updates clamp to +-LogOddsClampQ (runtime, <= 127). Unallocated patches and cells
// outside the map read as 0 (unknown).
// Geometry (runtime, GridGeometry): resolution [m/cell], origin = world position [m] of the lower-
// left corner of cell (0, 0); cell (cx, cy) covers [origin + c * res, origin + (c + 1) * res).
// The geometry only bounds the addressable cells (up to kMaxGridCells = 2^20 a side: 52 km at
// 5 cm); it costs no memory, so it can be made far larger than any building.
// Patch directory (the caller's span of `slots` uint16 ids, any size >= 2): an open-addressing
// hash table keyed by the patch coordinates (px, py), linear probing, Fibonacci hash; the key
// of each id is stored once in the pool (PatchPoolBase::key). A map holds up to
// MaxDirectoryPatches(slots) ~ 3/4 * slots patches anywhere in the geometry (load <= 3/4:
// a lookup probes ~2.5 slots at worst on average); one more is ResourceExhausted like a full
// pool (directory_full() tells which). Patches are never removed one by one (only Clear /
// ShareFrom), so there are no tombstones.
//
// OccupancyGrid is a small object (pool pointer + directory span + geometry pointer + patch
// count + a one-entry lookup cache: 48 B on 64-bit targets, 28 B on 32-bit). The count lives in
// the object: use one OccupancyGrid per directory (GridSlam keeps them in an array); ShareFrom()
// shares another map (retains its patches).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/geometry/types.h"
#include "rbslam/grid/patch_pool.h"

namespace rbslam {

/// One quantisation step of the stored log-odds [nat].
constexpr float kLogOddsUnit = 0.1f;

/// Largest |cell coordinate| [cells] any world-to-cell conversion yields (2^28): points farther
/// out (or NaN) are clamped there, outside every map (width, height <= kMaxGridCells), so the
/// difference or sum of two cell coordinates plus a search window stays far inside int.
constexpr int kMaxCellCoordinate = 1 << 28;
/// Largest map side [cells] GridGeometry::Validate accepts (2^20).
constexpr std::int32_t kMaxGridCells = 1 << 20;
/// Accepted cell sizes [m]: 1 mm to 100 m. With ranges <= kMaxBeamRange a beam spans at most
/// 10^6 cells.
constexpr float kMinGridResolution = 1e-3f;
constexpr float kMaxGridResolution = 100.0f;
/// Largest |origin| [m] of a map (1e7 m: float still resolves ~1 m there).
constexpr float kMaxGridOrigin = 1e7f;
/// Longest beam [m] a range parameter (usable_range, max_free_range) may ask for.
constexpr float kMaxBeamRange = 1000.0f;

/// floor(u) [cells] as an int, clamped to [-kMaxCellCoordinate, kMaxCellCoordinate]; NaN gives
/// -kMaxCellCoordinate (outside every map). No libm call; never an out-of-range float->int cast.
inline int FloorToCell(float u) {
  constexpr auto kLimit = static_cast<float>(kMaxCellCoordinate);
  if (!(u > -kLimit)) return -kMaxCellCoordinate;  // also NaN
  if (!(u < kLimit)) return kMaxCellCoordinate;
  const int i = static_cast<int>(u);  // |u| < 2^28: in range
  return static_cast<float>(i) > u ? i - 1 : i;
}

/// World-to-cell arithmetic of a geometry, anchored on the cell lattice rather than on the map's
/// corner: with k = round(origin / resolution) and f = origin / resolution - k (0 when the origin
/// lies on the lattice up to 1/1024 cell and its own float rounding, as for every MakeCentered
/// map around a lattice point),
/// a world x [m] lies in cell floor(x / resolution - f) - k. The float part depends on x and f
/// only, never on the map's extent: the same point falls at the same place in its cell for any
/// map size (the integer k only renumbers the cells). Made by GridGeometry::Frame().
struct CellFrame {
  float inv_resolution = 20.0f;  ///< [cells/m] 1 / resolution.
  float frac_x = 0.0f;           ///< [cells] f along x, in (-0.5, 0.5].
  float frac_y = 0.0f;           ///< [cells] f along y.
  std::int32_t base_x = 0;       ///< [cells] -k along x: cell index of the cell at lattice 0.
  std::int32_t base_y = 0;       ///< [cells] -k along y.

  /// Continuous lattice coordinate [cells] of world x / y [m] (add base_x / base_y to the floor).
  [[nodiscard]] float U(float x) const { return x * inv_resolution - frac_x; }
  [[nodiscard]] float V(float y) const { return y * inv_resolution - frac_y; }
  /// Cell index of a lattice coordinate (FloorToCell, then the integer renumbering). Far points
  /// stay outside every map: |base| <= 2^27 (GridGeometry::Validate).
  [[nodiscard]] int CellX(float u) const { return FloorToCell(u) + base_x; }
  [[nodiscard]] int CellY(float v) const { return FloorToCell(v) + base_y; }
};

/// Map extent and resolution, chosen at run time (no memory: patches are allocated on write).
struct GridGeometry {
  float resolution = 0.05f;  ///< [m] side of a cell.
  float origin_x = 0.0f;     ///< [m] world x of the lower-left corner of cell (0, 0).
  float origin_y = 0.0f;     ///< [m] world y of the lower-left corner of cell (0, 0).
  std::int32_t width = 0;    ///< [cells] along x.
  std::int32_t height = 0;   ///< [cells] along y.

  [[nodiscard]] int patches_x() const { return (width + kPatchSide - 1) >> kPatchShift; }
  [[nodiscard]] int patches_y() const { return (height + kPatchSide - 1) >> kPatchShift; }
  [[nodiscard]] int patch_count() const { return patches_x() * patches_y(); }

  /// Ok, or InvalidArgument (non-finite/non-positive resolution, non-finite origin,
  /// width/height <= 0) or OutOfRange (resolution outside [kMinGridResolution,
  /// kMaxGridResolution], |origin| > kMaxGridOrigin or |origin / resolution| > 2^27 cells, a side
  /// over kMaxGridCells, more patches than `max_patches`).
  [[nodiscard]] Status Validate(int max_patches) const;

  /// A geometry of `width_m` x `height_m` metres centred on (center_x, center_y), into *out.
  /// InvalidArgument for a non-finite or non-positive number, OutOfRange for a resolution outside
  /// [kMinGridResolution, kMaxGridResolution], a side over kMaxGridCells cells or a centre
  /// beyond kMaxGridOrigin; *out is unchanged then. Every number is checked before conversion.
  /// The world-to-cell arithmetic (CellFrame). Defined for any geometry; exact as documented
  /// for a valid one (an origin beyond 2^27 cells gives k = 0).
  [[nodiscard]] CellFrame Frame() const;

  [[nodiscard]] static Status MakeCentered(float center_x, float center_y, float width_m,
                                           float height_m, float resolution, GridGeometry* out);
  /// MakeCentered() for callers that validate later: on bad input, a geometry with width =
  /// height = 0 (which Validate() rejects), never an out-of-range conversion.
  static GridGeometry Centered(float center_x, float center_y, float width_m, float height_m,
                               float resolution);
};

/// Patches a directory of `slots` (>= 2) ids may hold: load factor <= 3/4, one slot always empty.
constexpr int MaxDirectoryPatches(int slots) { return slots - (slots / 4 > 1 ? slots / 4 : 1); }
/// Directory slots for `patches` (>= 1) patches: MaxDirectoryPatches(DirectorySlotsFor(p)) >= p.
constexpr int DirectorySlotsFor(int patches) { return patches + (patches + 2) / 3; }
/// Patches of the largest geometry (kMaxGridCells / 32 a side): the extent bound of a map.
constexpr int kMaxGeometryPatches = (kMaxGridCells >> kPatchShift) * (kMaxGridCells >> kPatchShift);

class OccupancyGrid {
 public:
  OccupancyGrid() = default;
  /// `directory` must hold >= 2 ids, all kNoPatch (see Clear()); its size fixes the capacity
  /// (DirectorySlotsFor(n) slots hold n patches).
  OccupancyGrid(PatchPoolBase* pool, Span<std::uint16_t> directory, const GridGeometry* geometry)
      : pool_(pool), directory_(directory), geometry_(geometry) {
    RBSLAM_ASSERT(directory.size() >= 2 && directory.size() <= (std::size_t{1} << 30));
  }

  [[nodiscard]] const GridGeometry& geometry() const { return *geometry_; }
  [[nodiscard]] int width() const { return geometry_->width; }
  [[nodiscard]] int height() const { return geometry_->height; }
  [[nodiscard]] float resolution() const { return geometry_->resolution; }
  [[nodiscard]] bool valid() const { return pool_ != nullptr && geometry_ != nullptr; }

  [[nodiscard]] bool Contains(int cx, int cy) const {
    return static_cast<unsigned>(cx) < static_cast<unsigned>(geometry_->width) &&
           static_cast<unsigned>(cy) < static_cast<unsigned>(geometry_->height);
  }
  /// Cell holding world point (x, y) [m] (may lie outside the map; check Contains()). Far or
  /// NaN points clamp to +-kMaxCellCoordinate (FloorToCell).
  void WorldToCell(float x, float y, int* cx, int* cy) const {
    const CellFrame f = geometry_->Frame();
    *cx = f.CellX(f.U(x));
    *cy = f.CellY(f.V(y));
  }
  /// World position [m] of the centre of cell (cx, cy) (CellFrame's lattice).
  [[nodiscard]] Vec2f CellCenter(int cx, int cy) const;

  /// Quantised log-odds of a cell (0 = unknown or outside).
  [[nodiscard]] std::int8_t LogOddsQ(int cx, int cy) const {
    if (!Contains(cx, cy)) return 0;
    const std::uint16_t id = PatchId(cx >> kPatchShift, cy >> kPatchShift);
    if (id == kNoPatch) return 0;
    return pool_->cells(id)[((cy & (kPatchSide - 1)) << kPatchShift) | (cx & (kPatchSide - 1))];
  }
  /// Log-odds [nat].
  [[nodiscard]] float LogOdds(int cx, int cy) const {
    return static_cast<float>(LogOddsQ(cx, cy)) * kLogOddsUnit;
  }
  /// Occupancy probability in (0, 1); 0.5 for unknown.
  [[nodiscard]] float Probability(int cx, int cy) const;

  /// Makes the patch holding (cx, cy) private to this grid (allocating or cloning it).
  /// Ok (also when already private), OutOfRange (cell outside), ResourceExhausted (pool full,
  /// or a new patch and the directory full: directory_full(); the grid is unchanged).
  [[nodiscard]] Status MakeWritable(int cx, int cy);
  /// Adds `delta_q` to a cell, clamped to [-clamp_q, clamp_q]. The cell's patch must be
  /// writable (MakeWritable() returned Ok since the last ShareFrom()).
  void AddLogOddsQ(int cx, int cy, int delta_q, int clamp_q);
  /// Convenience: MakeWritable() + AddLogOddsQ().
  [[nodiscard]] Status UpdateCell(int cx, int cy, int delta_q, int clamp_q);

  /// Drops this grid's own patches and shares `other`'s (same pool, geometry and directory
  /// size): a directory copy, O(slots) plus one Retain per patch.
  void ShareFrom(const OccupancyGrid& other);
  /// Releases every patch: the whole map becomes unknown.
  void Clear();
  /// Patches referenced by this grid.
  [[nodiscard]] int AllocatedPatches() const { return count_; }
  /// Patches this grid shares with at least one other grid.
  [[nodiscard]] int SharedPatches() const;
  /// Directory slots, and the patches the directory may hold (MaxDirectoryPatches).
  [[nodiscard]] int directory_slots() const { return static_cast<int>(directory_.size()); }
  [[nodiscard]] int max_patches() const { return MaxDirectoryPatches(directory_slots()); }
  /// True when no further patch can be added (the directory is at its load limit).
  [[nodiscard]] bool directory_full() const { return count_ >= max_patches(); }
  /// The patch in directory slot `slot` (0 <= slot < directory_slots()): its id (kNoPatch when
  /// the slot is empty) and, when allocated, its patch coordinates. To visit every patch.
  [[nodiscard]] std::uint16_t SlotPatch(int slot, int* px, int* py) const;
  /// Bounding box [patches] of the allocated patches; false when there are none.
  [[nodiscard]] bool PatchBounds(int* min_px, int* min_py, int* max_px, int* max_py) const;
  /// Cells of the patch at patch coordinates (px, py), nullptr when unallocated. Readers that
  /// visit neighbouring cells cache this (see CellReader).
  [[nodiscard]] const std::int8_t* PatchCells(int px, int py) const {
    const std::uint16_t id = PatchId(px, py);
    return id == kNoPatch ? nullptr : pool_->cells(id);
  }
  /// Writable cells of patch (px, py); the patch must have been made writable (MakeWritable).
  [[nodiscard]] std::int8_t* MutablePatchCells(int px, int py) {
    return pool_->mutable_cells(PatchId(px, py));
  }
  /// Patch id at patch coordinates (px, py) inside the geometry (kNoPatch when unallocated).
  [[nodiscard]] std::uint16_t PatchId(int px, int py) const {
    const PatchKey key = MakePatchKey(px, py);
    if (key == last_key_) return last_id_;  // consecutive beams mostly end in one patch
    const std::size_t n = directory_.size();
    std::size_t s = HomeSlot(key);
    for (std::size_t probe = 0; probe < n; ++probe) {  // ends at the first empty slot
      const std::uint16_t id = directory_[s];
      if (id == kNoPatch || pool_->key(id) == key) {
        last_key_ = key;
        last_id_ = id;
        return id;
      }
      if (++s == n) s = 0;
    }
    return kNoPatch;
  }

 private:
  /// Fibonacci hash of the key mapped onto [0, slots) (multiply-shift range reduction).
  [[nodiscard]] std::size_t HomeSlot(PatchKey key) const {
    const std::uint32_t h = key * 0x9E3779B1u;
    return static_cast<std::size_t>((static_cast<std::uint64_t>(h) * directory_.size()) >> 32);
  }
  /// The slot holding `key`, or the empty slot where it would go; -1 when the directory has no
  /// empty slot (cannot happen below the load limit).
  [[nodiscard]] std::ptrdiff_t FindSlot(PatchKey key) const;

  PatchPoolBase* pool_ = nullptr;
  Span<std::uint16_t> directory_;
  const GridGeometry* geometry_ = nullptr;
  std::int32_t count_ = 0;  ///< Allocated patches in the directory.
  /// The last lookup (key, id); reset by every change of the directory. kNoKey: none.
  static constexpr PatchKey kNoKey = 0xFFFFFFFFu;  // px, py < 2^15: never a real key
  mutable PatchKey last_key_ = kNoKey;
  mutable std::uint16_t last_id_ = kNoPatch;
};

static_assert(sizeof(OccupancyGrid) <= 4 * sizeof(void*) + 16,
              "OccupancyGrid budget: 4 words + count and cache (48 B on 64-bit, 28 B on 32-bit)");
static_assert(sizeof(GridGeometry) == 20, "GridGeometry budget: 20 bytes");

/// Reads cells of one grid, caching the last patch looked up (neighbourhood searches).
class CellReader {
 public:
  explicit CellReader(const OccupancyGrid& grid) : grid_(grid) {}
  std::int8_t LogOddsQ(int cx, int cy) {
    if (!grid_.Contains(cx, cy)) return 0;
    const int px = cx >> kPatchShift;
    const int py = cy >> kPatchShift;
    if (px != px_ || py != py_) {
      px_ = px;
      py_ = py;
      cells_ = grid_.PatchCells(px, py);
    }
    if (cells_ == nullptr) return 0;
    return cells_[((cy & (kPatchSide - 1)) << kPatchShift) | (cx & (kPatchSide - 1))];
  }

 private:
  const OccupancyGrid& grid_;
  const std::int8_t* cells_ = nullptr;
  int px_ = -1;
  int py_ = -1;
};

}  // namespace rbslam
