#include "rbslam/grid/observation_model.h"

#include <algorithm>
#include <cmath>

namespace rbslam {
namespace {

/// Quantised occupancy threshold; |log_odds| <= 127 units is checked by Validate().
int ThresholdQ(float log_odds) {
  const float q = std::floor(log_odds / kLogOddsUnit);
  return q > 127.0f ? 127 : (q < -128.0f ? -128 : static_cast<int>(q));
}


/// The laser pose in lattice cell units (CellFrame: independent of the map's extent): rotation
/// evaluated once per scan, translation divided by the resolution, so endpoints map to cells
/// with a multiply-add; cell indices add the frame's base to the floor.
struct CellPose {
  float c, s, x, y, inv_res;
  int base_x, base_y;
  CellPose(const Se2f& p, const CellFrame& f)
      : c(std::cos(p.theta())),
        s(std::sin(p.theta())),
        x(f.U(p.x())),
        y(f.V(p.y())),
        inv_res(f.inv_resolution),
        base_x(f.base_x),
        base_y(f.base_y) {}
  void Act(const Vec2f& q, float* u, float* v) const {
    *u = (c * q.x() - s * q.y()) * inv_res + x;
    *v = (s * q.x() + c * q.y()) * inv_res + y;
  }
};

/// Squared distance [cells^2] from the endpoint of `beam` to the nearest occupied cell centre
/// whose cell on the sensor side (free point offset) is not occupied, within the window;
/// cap_sq [cells^2] when there is none.
float NearestHitDistanceSq(const OccupancyGrid& grid, const CellPose& pose,
                           const BeamEndpoint& beam, int w, int occupied_q, bool check_free,
                           float cap_sq) {
  float eu = 0.0f;
  float ev = 0.0f;
  pose.Act(beam.hit, &eu, &ev);
  // FloorToCell clamps: an endpoint far outside the map (a particle that drifted away, a huge
  // range) reads as unknown instead of overflowing int.
  const int lx = FloorToCell(eu);
  const int ly = FloorToCell(ev);
  // Endpoint relative to the centre of its cell [cells].
  const float rx = eu - (static_cast<float>(lx) + 0.5f);
  const float ry = ev - (static_cast<float>(ly) + 0.5f);
  const int ex = lx + pose.base_x;
  const int ey = ly + pose.base_y;
  int ox = 0;
  int oy = 0;
  bool have_offset = !check_free;
  float best = cap_sq;
  // The window's cells as rows of `stride` int8 from `base`. Fast path: the window lies inside
  // one patch (most beams): its cells in place. Otherwise it straddles patch borders and covers
  // at most 2 x 2 patches (2w + 1 <= 9 cells < kPatchSide): each is looked up once and the
  // window copied into `local` (cells outside the map or in unallocated patches read 0).
  const int x0 = ex - w;
  const int y0 = ey - w;
  const int x1 = ex + w;
  const int y1 = ey + w;
  const int px0 = x0 >> kPatchShift;
  const int py0 = y0 >> kPatchShift;
  const int px1 = x1 >> kPatchShift;
  const int py1 = y1 >> kPatchShift;
  const std::int8_t* base = nullptr;
  int stride = kPatchSide;
  constexpr int kMaxSide = 9;  // 2 * 4 + 1: window_cells <= 4 (Validate)
  std::int8_t local[kMaxSide * kMaxSide];
  if (grid.Contains(x0, y0) && grid.Contains(x1, y1) && px0 == px1 && py0 == py1) {
    const std::int8_t* cells = grid.PatchCells(px0, py0);
    if (cells == nullptr) return cap_sq;  // unknown patch: nothing occupied
    base = cells + (((y0 & (kPatchSide - 1)) << kPatchShift) | (x0 & (kPatchSide - 1)));
  } else {
    const int side = 2 * w + 1;
    RBSLAM_ASSERT(side <= kMaxSide);
    for (int k = 0; k < side * side; ++k) local[k] = 0;
    bool any = false;
    for (int py = py0; py <= py1; ++py) {
      for (int px = px0; px <= px1; ++px) {
        // The part of the window in patch (px, py), clipped to the map.
        const int first_x = px * kPatchSide;  // px may be negative: no shift
        const int first_y = py * kPatchSide;
        const int cx_lo = std::max(std::max(x0, first_x), 0);
        const int cx_hi = std::min(std::min(x1, first_x + kPatchSide - 1), grid.width() - 1);
        const int cy_lo = std::max(std::max(y0, first_y), 0);
        const int cy_hi = std::min(std::min(y1, first_y + kPatchSide - 1), grid.height() - 1);
        if (cx_lo > cx_hi || cy_lo > cy_hi) continue;
        const std::int8_t* cells = grid.PatchCells(px, py);
        if (cells == nullptr) continue;
        any = true;
        for (int cy = cy_lo; cy <= cy_hi; ++cy) {
          for (int cx = cx_lo; cx <= cx_hi; ++cx) {
            local[(cy - y0) * side + (cx - x0)] =
                cells[((cy & (kPatchSide - 1)) << kPatchShift) | (cx & (kPatchSide - 1))];
          }
        }
      }
    }
    if (!any) return cap_sq;
    base = local;
    stride = side;
  }
  for (int dy = -w; dy <= w; ++dy) {
    const std::int8_t* row = base + (dy + w) * stride + w;
    for (int dx = -w; dx <= w; ++dx) {
      const int q = row[dx];
      const int cx = ex + dx;
      const int cy = ey + dy;
      if (q <= occupied_q) continue;
      if (check_free) {
        if (!have_offset) {  // lazily: most windows hold no occupied cell
          float fu = 0.0f;
          float fv = 0.0f;
          pose.Act(beam.free, &fu, &fv);
          ox = FloorToCell(fu) - lx;
          oy = FloorToCell(fv) - ly;
          have_offset = true;
        }
        if (grid.LogOddsQ(cx + ox, cy + oy) > occupied_q) continue;
      }
      const float ddx = static_cast<float>(dx) - rx;
      const float ddy = static_cast<float>(dy) - ry;
      const float d2 = ddx * ddx + ddy * ddy;
      if (d2 < best) best = d2;
    }
  }
  return best;
}

}  // namespace

Status ObservationParams::Validate() const {
  const float v[] = {sigma_hit, z_hit, z_floor, scale, free_offset_cells, occupied_threshold,
                     usable_range};
  for (float x : v) {
    if (!std::isfinite(x)) return Status::InvalidArgument();
  }
  if (sigma_hit <= 0.0f || z_hit <= 0.0f || z_floor <= 0.0f) return Status::InvalidArgument();
  if (scale <= 0.0f || scale > 1.0f) return Status::InvalidArgument();
  if (window_cells < 0 || window_cells > 4 || beam_step < 1) return Status::InvalidArgument();
  if (free_offset_cells < 0.0f || usable_range <= 0.0f) return Status::InvalidArgument();
  if (free_offset_cells > 16.0f || usable_range > kMaxBeamRange) return Status::OutOfRange();
  if (std::fabs(occupied_threshold) > 127.0f * kLogOddsUnit) return Status::OutOfRange();
  return Status::Ok();
}

int PrepareEndpoints(const LaserScanView& scan, const ObservationParams& params,
                     float resolution, Span<BeamEndpoint> out) {
  int written = 0;
  const int n = scan.count();
  const float back = params.free_offset_cells * resolution;
  for (int i = 0; i < n && static_cast<std::size_t>(written) < out.size(); i += params.beam_step) {
    if (!scan.IsHit(i)) continue;
    const float r = scan.ranges[static_cast<std::size_t>(i)];
    if (r > params.usable_range) continue;
    const float a = scan.angle(i);
    const float c = std::cos(a);
    const float s = std::sin(a);
    const float rf = std::fmax(r - back, 0.0f);
    BeamEndpoint& b = out[static_cast<std::size_t>(written)];
    b.hit = Vec2f(r * c, r * s);
    b.free = Vec2f(rf * c, rf * s);
    ++written;
  }
  return written;
}

float EndpointLogLikelihood(const OccupancyGrid& grid, const Se2f& world_T_laser,
                            Span<const BeamEndpoint> beams, const ObservationParams& params) {
  return EndpointLogLikelihood(grid, world_T_laser, beams, 1, params);
}

float EndpointLogLikelihood(const OccupancyGrid& grid, const Se2f& world_T_laser,
                            Span<const BeamEndpoint> beams, int stride,
                            const ObservationParams& params) {
  RBSLAM_ASSERT(stride >= 1);
  const int w = params.window_cells;
  const float res = grid.resolution();
  const float cap = static_cast<float>(w) + 0.5f;  // [cells]
  const float cap_sq = cap * cap;
  const int occupied_q = ThresholdQ(params.occupied_threshold);
  const bool check_free = params.free_offset_cells > 0.0f;
  // exp(-d^2 / 2 sigma^2) with d in cells: d_m^2 = d_cells^2 * res^2.
  const float inv_two_sigma_sq = res * res / (2.0f * params.sigma_hit * params.sigma_hit);
  float sum = 0.0f;
  const CellPose pose(world_T_laser, grid.geometry().Frame());
  for (std::size_t i = 0; i < beams.size(); i += static_cast<std::size_t>(stride)) {
    const float d2 =
        NearestHitDistanceSq(grid, pose, beams[i], w, occupied_q, check_free, cap_sq);
    sum += std::log(params.z_hit * std::exp(-d2 * inv_two_sigma_sq) + params.z_floor);
  }
  return params.scale * sum;
}

float EndpointScore(const OccupancyGrid& grid, const Se2f& world_T_laser,
                    Span<const BeamEndpoint> beams, const ObservationParams& params, int stride,
                    int window_cells) {
  RBSLAM_ASSERT(stride >= 1);
  const int w = window_cells >= 0 ? window_cells : params.window_cells;
  const float res = grid.resolution();
  const float cap = static_cast<float>(w) + 0.5f;  // [cells]
  const float cap_sq = cap * cap;
  const int occupied_q = ThresholdQ(params.occupied_threshold);
  const bool check_free = params.free_offset_cells > 0.0f;
  // exp(-d^2 / 2 sigma^2) with d in cells: d_m^2 = d_cells^2 * res^2.
  const float inv_two_sigma_sq = res * res / (2.0f * params.sigma_hit * params.sigma_hit);
  const CellPose pose(world_T_laser, grid.geometry().Frame());
  float score = 0.0f;
  for (std::size_t i = 0; i < beams.size(); i += static_cast<std::size_t>(stride)) {
    const float d2 =
        NearestHitDistanceSq(grid, pose, beams[i], w, occupied_q, check_free, cap_sq);
    if (d2 < cap_sq) score += std::exp(-d2 * inv_two_sigma_sq);
  }
  return score;
}

}  // namespace rbslam
