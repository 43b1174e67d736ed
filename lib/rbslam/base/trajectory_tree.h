// Trajectory trees: every particle's history as a tree of nodes in one fixed pool, shared by
// the grid filter (a 2-D pose per scan) and the monocular filter (a 3-D pose per key frame).
// A particle holds the id of its newest node ("head"); each node points at its parent (the
// particle's previous entry). Resampling copies heads (Retain), so particles that share an
// ancestor share its nodes; a node is freed when no head or child refers to it (Release walks
// up iteratively, never recursively). Exhaustion: Append() returns ResourceExhausted and the
// caller keeps the old head (the filters count it as a trajectory gap in their telemetry).
//
//   TrajectoryTreeBase        size-erased links (parent, refcount) and free list: the tree
//                             algorithms exist once for every payload and capacity.
//   TrajectoryPoolBase<Point> typed payload on top (Append with a Point, Copy out oldest-first).
//   TrajectoryPool<Point, N>  the same with storage for N nodes inside the object.
// Size: TrajectoryPool<Point, N> = N * (sizeof(Point) + 12) + ~40 bytes (8-byte link and
// 4-byte free-list slot per node).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"

namespace rbslam {

/// Id of a trajectory node; kNoNode = none.
using TrajectoryNodeId = std::int32_t;
constexpr TrajectoryNodeId kNoNode = -1;

/// The tree part of a node. Size: 8 bytes.
struct TrajectoryLink {
  TrajectoryNodeId parent = kNoNode;  ///< previous entry of the same particle [-]
  std::uint32_t refs = 0;             ///< heads + children pointing here (0 = free) [-]
};
static_assert(sizeof(TrajectoryLink) == 8, "TrajectoryLink budget: 8 bytes");

class TrajectoryTreeBase {
 public:
  TrajectoryTreeBase(const TrajectoryTreeBase&) = delete;
  TrajectoryTreeBase& operator=(const TrajectoryTreeBase&) = delete;

  [[nodiscard]] int capacity() const { return capacity_; }
  [[nodiscard]] int in_use() const { return capacity_ - free_count_; }

  void Retain(TrajectoryNodeId id);
  /// Drops one reference; frees nodes up the chain that become unreferenced.
  void Release(TrajectoryNodeId id);
  [[nodiscard]] TrajectoryNodeId parent(TrajectoryNodeId id) const;
  [[nodiscard]] std::uint32_t refs(TrajectoryNodeId id) const;
  /// Number of nodes from `head` back to the root.
  [[nodiscard]] int Length(TrajectoryNodeId head) const;
  /// Frees every node (all heads become invalid).
  void Reset();

 protected:
  TrajectoryTreeBase(TrajectoryLink* links, TrajectoryNodeId* free_list, int capacity);
  ~TrajectoryTreeBase() = default;
  /// A node with parent `parent` (its refcount grows by one) and one reference (the caller's
  /// head), or ResourceExhausted.
  Result<TrajectoryNodeId> AppendLink(TrajectoryNodeId parent);

 private:
  TrajectoryLink* links_;
  TrajectoryNodeId* free_list_;
  int capacity_;
  int free_count_ = 0;
};

template <class Point>
class TrajectoryPoolBase : public TrajectoryTreeBase {
 public:
  /// New node holding `point` after `parent` (may be kNoNode).
  [[nodiscard]] Result<TrajectoryNodeId> Append(TrajectoryNodeId parent, const Point& point) {
    const Result<TrajectoryNodeId> id = AppendLink(parent);
    if (id.ok()) points_[*id] = point;
    return id;
  }
  [[nodiscard]] const Point& point(TrajectoryNodeId id) const {
    RBSLAM_ASSERT(id >= 0 && id < capacity());
    return points_[id];
  }
  /// Copies the chain ending at `head` into `out`, oldest first. If it is longer than out, the
  /// newest out.size() entries are copied. Returns the number written.
  int Copy(TrajectoryNodeId head, Span<Point> out) const {
    const int length = Length(head);
    const int n = length < static_cast<int>(out.size()) ? length : static_cast<int>(out.size());
    TrajectoryNodeId id = head;
    for (int i = n - 1; i >= 0; --i) {
      out[static_cast<std::size_t>(i)] = points_[id];
      id = parent(id);
    }
    return n;
  }

 protected:
  TrajectoryPoolBase(Point* points, TrajectoryLink* links, TrajectoryNodeId* free_list,
                     int capacity)
      : TrajectoryTreeBase(links, free_list, capacity), points_(points) {}
  ~TrajectoryPoolBase() = default;

 private:
  Point* points_;
};

template <class Point, int kNodes>
class TrajectoryPool final : public TrajectoryPoolBase<Point> {
  static_assert(kNodes > 0, "TrajectoryPool needs nodes");

 public:
  TrajectoryPool() : TrajectoryPoolBase<Point>(points_, links_, free_, kNodes) {}

 private:
  Point points_[static_cast<std::size_t>(kNodes)];
  TrajectoryLink links_[static_cast<std::size_t>(kNodes)];
  TrajectoryNodeId free_[static_cast<std::size_t>(kNodes)];
};

}  // namespace rbslam
