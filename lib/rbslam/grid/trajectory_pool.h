// The grid filter's trajectories: one 2-D pose per processed scan in a shared trajectory tree
// (rbslam/base/trajectory_tree.h: heads per particle, shared ancestors, iterative release;
// exhaustion returns ResourceExhausted and the filter keeps the old head, counted as a gap).
// Size: TrajectoryPool<N> = 28 * N + ~40 bytes (16-byte point, 8-byte link, 4-byte free slot).
#pragma once

#include <cstdint>

#include "rbslam/base/trajectory_tree.h"
#include "rbslam/geometry/se2.h"

namespace rbslam {

/// One pose of a grid trajectory. Size: 16 bytes.
struct TrajectoryPoint {
  Se2f world_T_robot;             ///< [m, m, rad] the pose.
  std::uint32_t scan_index = 0;   ///< Index (0-based count of Update() calls) of its scan.
};
static_assert(sizeof(TrajectoryPoint) == 16, "TrajectoryPoint budget: 16 bytes");

using GridTrajectoryPoolBase = TrajectoryPoolBase<TrajectoryPoint>;
template <int kNodes>
using GridTrajectoryPool = TrajectoryPool<TrajectoryPoint, kNodes>;
static_assert(sizeof(GridTrajectoryPool<1>) <= 28 + 40, "TrajectoryPool budget: 28 B per node + 40");

}  // namespace rbslam
