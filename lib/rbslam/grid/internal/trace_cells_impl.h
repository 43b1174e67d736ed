// Implementation of TraceCells (scan_integration.h): Amanatides & Woo (1987) grid traversal in
// continuous cell coordinates. Bounded loop: at most max_cells iterations.
#pragma once

#include <cmath>
#include <limits>

namespace rbslam {

template <class Visit>
int TraceCells(const OccupancyGrid& grid, float ax, float ay, float bx, float by, int max_cells,
               Visit&& visit) {
  // Lattice coordinates (CellFrame): the same floats for any map extent.
  const CellFrame f = grid.geometry().Frame();
  const float ux = f.U(ax);
  const float uy = f.V(ay);
  const float vx = f.U(bx);
  const float vy = f.V(by);
  // Clamped to +-kMaxCellCoordinate (FloorToCell) plus a base <= 2^27: the Manhattan sum below
  // cannot overflow. t_max uses the lattice floors (before the base), as the floats do.
  const int lx = FloorToCell(ux);
  const int ly = FloorToCell(uy);
  int cx = lx + f.base_x;
  int cy = ly + f.base_y;
  const int end_x = f.CellX(vx);
  const int end_y = f.CellY(vy);
  const float dx = vx - ux;
  const float dy = vy - uy;
  const int step_x = dx > 0.0f ? 1 : (dx < 0.0f ? -1 : 0);
  const int step_y = dy > 0.0f ? 1 : (dy < 0.0f ? -1 : 0);
  constexpr float kInf = std::numeric_limits<float>::infinity();
  // Parameter t in [0, 1] along the segment; t_max = t at the next cell boundary.
  const float t_delta_x = step_x != 0 ? std::fabs(1.0f / dx) : kInf;
  const float t_delta_y = step_y != 0 ? std::fabs(1.0f / dy) : kInf;
  float t_max_x = kInf;
  float t_max_y = kInf;
  if (step_x > 0) t_max_x = (static_cast<float>(lx + 1) - ux) * t_delta_x;
  if (step_x < 0) t_max_x = (ux - static_cast<float>(lx)) * t_delta_x;
  if (step_y > 0) t_max_y = (static_cast<float>(ly + 1) - uy) * t_delta_y;
  if (step_y < 0) t_max_y = (uy - static_cast<float>(ly)) * t_delta_y;
  // Manhattan distance in cells bounds the number of steps of the exact traversal.
  const int manhattan = std::abs(end_x - cx) + std::abs(end_y - cy);
  const int limit = manhattan + 1 < max_cells ? manhattan + 1 : max_cells;
  int visited = 0;
  for (int i = 0; i < limit; ++i) {
    ++visited;
    if (!visit(cx, cy)) break;
    if (cx == end_x && cy == end_y) break;
    if (t_max_x < t_max_y) {
      cx += step_x;
      t_max_x += t_delta_x;
    } else {
      cy += step_y;
      t_max_y += t_delta_y;
    }
  }
  return visited;
}

}  // namespace rbslam
