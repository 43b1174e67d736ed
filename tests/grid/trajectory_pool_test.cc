#include "rbslam/grid/trajectory_pool.h"

#include <doctest/doctest.h>

#include "support/alloc_guard.h"

namespace rbslam {
namespace {

TEST_CASE("TrajectoryPool: shared ancestors, copy oldest-first, release frees chains") {
  static GridTrajectoryPool<8> pool;
  pool.Reset();
  test::NoHeapScope guard;
  // a: 0 -> 1 -> 2 ; b branches from 1: 0 -> 1 -> 3
  TrajectoryNodeId a = pool.Append(kNoNode, {Se2f(0.0f, 0.0f, 0.0f), 0}).value();
  const TrajectoryNodeId n1 = pool.Append(a, {Se2f(1.0f, 0.0f, 0.0f), 1}).value();
  pool.Release(a);  // the particle moves its reference to the new head
  a = n1;
  pool.Retain(a);   // b copies a (resampling)
  TrajectoryNodeId b = a;
  const TrajectoryNodeId a2 = pool.Append(a, {Se2f(2.0f, 0.0f, 0.0f), 2}).value();
  pool.Release(a);
  a = a2;
  const TrajectoryNodeId b2 = pool.Append(b, {Se2f(2.0f, 1.0f, 0.0f), 2}).value();
  pool.Release(b);
  b = b2;
  CHECK(pool.in_use() == 4);
  CHECK(pool.Length(a) == 3);
  CHECK(pool.Length(b) == 3);
  TrajectoryPoint out[4];
  REQUIRE(pool.Copy(b, Span<TrajectoryPoint>(out)) == 3);
  CHECK(out[0].scan_index == 0);
  CHECK(out[1].world_T_robot.x() == 1.0f);
  CHECK(out[2].world_T_robot.y() == 1.0f);
  // Truncated copy keeps the newest poses.
  REQUIRE(pool.Copy(a, Span<TrajectoryPoint>(out, 2)) == 2);
  CHECK(out[0].scan_index == 1);
  CHECK(out[1].scan_index == 2);
  pool.Release(b);
  CHECK(pool.in_use() == 3);
  pool.Release(a);
  CHECK(pool.in_use() == 0);
}

TEST_CASE("TrajectoryPool: exhaustion returns ResourceExhausted") {
  static GridTrajectoryPool<2> pool;
  pool.Reset();
  test::NoHeapScope guard;
  const TrajectoryNodeId a = pool.Append(kNoNode, {Se2f(), 0}).value();
  const TrajectoryNodeId b = pool.Append(a, {Se2f(), 1}).value();
  CHECK(pool.Append(b, {Se2f(), 2}).status() == Status::ResourceExhausted());
  pool.Release(a);
  CHECK(pool.in_use() == 2);  // a still referenced by b
  pool.Release(b);
  CHECK(pool.in_use() == 0);
}

}  // namespace
}  // namespace rbslam
