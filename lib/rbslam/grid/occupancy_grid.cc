#include "rbslam/grid/occupancy_grid.h"

#include <cmath>

namespace rbslam {

Status GridGeometry::Validate(int max_patches) const {
  if (!std::isfinite(resolution) || resolution <= 0.0f) return Status::InvalidArgument();
  if (!std::isfinite(origin_x) || !std::isfinite(origin_y)) return Status::InvalidArgument();
  if (width <= 0 || height <= 0) return Status::InvalidArgument();
  if (resolution < kMinGridResolution || resolution > kMaxGridResolution) {
    return Status::OutOfRange();
  }
  if (std::fabs(origin_x) > kMaxGridOrigin || std::fabs(origin_y) > kMaxGridOrigin) {
    return Status::OutOfRange();
  }
  if (width > kMaxGridCells || height > kMaxGridCells) return Status::OutOfRange();
  constexpr float kMaxBase = static_cast<float>(kMaxCellCoordinate / 2);
  if (!(std::fabs(origin_x / resolution) <= kMaxBase) ||
      !(std::fabs(origin_y / resolution) <= kMaxBase)) {
    return Status::OutOfRange();  // CellFrame's base must stay far inside int
  }
  if (patch_count() > max_patches) return Status::OutOfRange();
  return Status::Ok();
}

namespace {

/// Splits origin [cells] into the nearest integer k and the rest f: *base = -k. f is snapped to 0
/// within 1/1024 cell plus the float rounding of the origin itself (a few ulp of origin_cells:
/// a 1636 m origin at 5 cm is -32718 +- 0.004 cells). Out-of-range or NaN origins give k = 0
/// (Validate rejects them).
void SplitOrigin(float origin_cells, std::int32_t* base, float* frac) {
  constexpr float kMaxBase = static_cast<float>(kMaxCellCoordinate / 2);
  if (!(std::fabs(origin_cells) <= kMaxBase)) {
    *base = 0;
    *frac = 0.0f;
    return;
  }
  const int k = FloorToCell(origin_cells + 0.5f);  // |origin_cells| <= 2^27: exact range
  float f = origin_cells - static_cast<float>(k);
  const float tolerance = 1.0f / 1024.0f + std::fabs(origin_cells) * (1.0f / 2097152.0f);  // 2^-21
  if (std::fabs(f) <= tolerance) f = 0.0f;
  *base = -k;
  *frac = f;
}

}  // namespace

CellFrame GridGeometry::Frame() const {
  CellFrame f;
  f.inv_resolution = 1.0f / resolution;
  SplitOrigin(origin_x * f.inv_resolution, &f.base_x, &f.frac_x);
  SplitOrigin(origin_y * f.inv_resolution, &f.base_y, &f.frac_y);
  return f;
}

namespace {

/// ceil(side_m / resolution_m) as a cell count, checked before conversion.
Status SideCells(float side_m, float resolution_m, std::int32_t* cells) {
  if (!std::isfinite(side_m) || side_m <= 0.0f) return Status::InvalidArgument();
  const float n = std::ceil(side_m / resolution_m);  // resolution already range-checked
  if (!(n >= 1.0f && n <= static_cast<float>(kMaxGridCells))) return Status::OutOfRange();
  *cells = static_cast<std::int32_t>(n);
  return Status::Ok();
}

}  // namespace

Status GridGeometry::MakeCentered(float center_x, float center_y, float width_m, float height_m,
                                  float resolution_m, GridGeometry* out) {
  if (!std::isfinite(center_x) || !std::isfinite(center_y) || !std::isfinite(resolution_m) ||
      resolution_m <= 0.0f) {
    return Status::InvalidArgument();
  }
  if (resolution_m < kMinGridResolution || resolution_m > kMaxGridResolution) {
    return Status::OutOfRange();
  }
  GridGeometry g;
  g.resolution = resolution_m;
  RBSLAM_TRY(SideCells(width_m, resolution_m, &g.width));
  RBSLAM_TRY(SideCells(height_m, resolution_m, &g.height));
  g.origin_x = center_x - 0.5f * static_cast<float>(g.width) * resolution_m;
  g.origin_y = center_y - 0.5f * static_cast<float>(g.height) * resolution_m;
  if (std::fabs(g.origin_x) > kMaxGridOrigin || std::fabs(g.origin_y) > kMaxGridOrigin) {
    return Status::OutOfRange();
  }
  *out = g;
  return Status::Ok();
}

GridGeometry GridGeometry::Centered(float center_x, float center_y, float width_m,
                                    float height_m, float resolution_m) {
  GridGeometry g;
  if (!MakeCentered(center_x, center_y, width_m, height_m, resolution_m, &g).ok()) {
    g.resolution = resolution_m;
    g.width = 0;
    g.height = 0;
    g.origin_x = std::isfinite(center_x) ? center_x : 0.0f;
    g.origin_y = std::isfinite(center_y) ? center_y : 0.0f;
  }
  return g;
}

Vec2f OccupancyGrid::CellCenter(int cx, int cy) const {
  const float r = geometry_->resolution;
  const CellFrame f = geometry_->Frame();
  // Lattice index cx - base (an exact integer below 2^24 for cells of a valid map).
  return Vec2f((static_cast<float>(cx - f.base_x) + f.frac_x + 0.5f) * r,
               (static_cast<float>(cy - f.base_y) + f.frac_y + 0.5f) * r);
}

float OccupancyGrid::Probability(int cx, int cy) const {
  const float l = LogOdds(cx, cy);
  return 1.0f / (1.0f + std::exp(-l));
}

std::ptrdiff_t OccupancyGrid::FindSlot(PatchKey key) const {
  const std::size_t n = directory_.size();
  std::size_t s = HomeSlot(key);
  for (std::size_t probe = 0; probe < n; ++probe) {
    const std::uint16_t id = directory_[s];
    if (id == kNoPatch || pool_->key(id) == key) return static_cast<std::ptrdiff_t>(s);
    if (++s == n) s = 0;
  }
  return -1;
}

Status OccupancyGrid::MakeWritable(int cx, int cy) {
  if (!Contains(cx, cy)) return Status::OutOfRange();
  const PatchKey key = MakePatchKey(cx >> kPatchShift, cy >> kPatchShift);
  const std::ptrdiff_t found = FindSlot(key);
  RBSLAM_ASSERT(found >= 0);  // count_ < slots always leaves an empty slot
  const auto slot = static_cast<std::size_t>(found);
  const std::uint16_t id = directory_[slot];
  last_key_ = kNoKey;  // the directory may change below
  if (id == kNoPatch) {
    if (directory_full()) return Status::ResourceExhausted();
    const Result<std::uint16_t> fresh = pool_->Allocate();
    if (!fresh.ok()) return fresh.status();
    pool_->set_key(fresh.value(), key);
    directory_[slot] = fresh.value();
    ++count_;
    return Status::Ok();
  }
  if (pool_->refcount(id) == 1) return Status::Ok();
  const Result<std::uint16_t> copy = pool_->Clone(id);
  if (!copy.ok()) return copy.status();
  pool_->set_key(copy.value(), key);
  pool_->Release(id);
  directory_[slot] = copy.value();
  return Status::Ok();
}

void OccupancyGrid::AddLogOddsQ(int cx, int cy, int delta_q, int clamp_q) {
  RBSLAM_ASSERT(Contains(cx, cy));
  std::int8_t* cells = pool_->mutable_cells(PatchId(cx >> kPatchShift, cy >> kPatchShift));
  std::int8_t& cell = cells[((cy & (kPatchSide - 1)) << kPatchShift) | (cx & (kPatchSide - 1))];
  int v = static_cast<int>(cell) + delta_q;
  if (v > clamp_q) v = clamp_q;
  if (v < -clamp_q) v = -clamp_q;
  cell = static_cast<std::int8_t>(v);
}

Status OccupancyGrid::UpdateCell(int cx, int cy, int delta_q, int clamp_q) {
  RBSLAM_TRY(MakeWritable(cx, cy));
  AddLogOddsQ(cx, cy, delta_q, clamp_q);
  return Status::Ok();
}

void OccupancyGrid::ShareFrom(const OccupancyGrid& other) {
  RBSLAM_ASSERT(other.pool_ == pool_);
  RBSLAM_ASSERT(other.directory_.size() == directory_.size());  // same hash positions
  if (other.directory_.data() == directory_.data()) return;
  last_key_ = kNoKey;
  const std::size_t n = directory_.size();
  // Retain first, then release (correct even when both directories hold the same patch).
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t id = other.directory_[i];
    if (id != kNoPatch) pool_->Retain(id);
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t id = directory_[i];
    if (id != kNoPatch) pool_->Release(id);
    directory_[i] = other.directory_[i];
  }
  count_ = other.count_;
}

void OccupancyGrid::Clear() {
  last_key_ = kNoKey;
  for (std::uint16_t& id : directory_) {
    if (id != kNoPatch) pool_->Release(id);
    id = kNoPatch;
  }
  count_ = 0;
}

int OccupancyGrid::SharedPatches() const {
  int count = 0;
  for (const std::uint16_t id : directory_) {
    if (id != kNoPatch && pool_->refcount(id) > 1) ++count;
  }
  return count;
}

std::uint16_t OccupancyGrid::SlotPatch(int slot, int* px, int* py) const {
  RBSLAM_ASSERT(slot >= 0 && slot < directory_slots());
  const std::uint16_t id = directory_[static_cast<std::size_t>(slot)];
  if (id != kNoPatch) {
    const PatchKey key = pool_->key(id);
    *px = static_cast<int>(key & 0xFFFFu);
    *py = static_cast<int>(key >> 16);
  }
  return id;
}

bool OccupancyGrid::PatchBounds(int* min_px, int* min_py, int* max_px, int* max_py) const {
  int x0 = kMaxGridCells, y0 = kMaxGridCells, x1 = -1, y1 = -1;
  for (int s = 0; s < directory_slots(); ++s) {
    int px = 0;
    int py = 0;
    if (SlotPatch(s, &px, &py) == kNoPatch) continue;
    x0 = px < x0 ? px : x0;
    y0 = py < y0 ? py : y0;
    x1 = px > x1 ? px : x1;
    y1 = py > y1 ? py : y1;
  }
  if (x1 < 0) return false;
  *min_px = x0;
  *min_py = y0;
  *max_px = x1;
  *max_py = y1;
  return true;
}

}  // namespace rbslam
