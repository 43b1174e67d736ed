#include "rbslam/base/trajectory_tree.h"

namespace rbslam {

TrajectoryTreeBase::TrajectoryTreeBase(TrajectoryLink* links, TrajectoryNodeId* free_list,
                                       int capacity)
    : links_(links), free_list_(free_list), capacity_(capacity) {
  RBSLAM_ASSERT(capacity > 0);
  Reset();
}

void TrajectoryTreeBase::Reset() {
  for (int i = 0; i < capacity_; ++i) {
    links_[i] = TrajectoryLink{};
    free_list_[i] = capacity_ - 1 - i;
  }
  free_count_ = capacity_;
}

Result<TrajectoryNodeId> TrajectoryTreeBase::AppendLink(TrajectoryNodeId parent) {
  if (free_count_ == 0) return Status::ResourceExhausted();
  --free_count_;
  const TrajectoryNodeId id = free_list_[free_count_];
  links_[id].parent = parent;
  links_[id].refs = 1;
  if (parent != kNoNode) Retain(parent);
  return id;
}

void TrajectoryTreeBase::Retain(TrajectoryNodeId id) {
  RBSLAM_ASSERT(id >= 0 && id < capacity_ && links_[id].refs > 0);
  ++links_[id].refs;
}

void TrajectoryTreeBase::Release(TrajectoryNodeId id) {
  // Iterative: free the chain while references drop to zero (bounded by capacity_).
  for (int guard = 0; id != kNoNode && guard < capacity_; ++guard) {
    RBSLAM_ASSERT(id >= 0 && id < capacity_ && links_[id].refs > 0);
    TrajectoryLink& n = links_[id];
    --n.refs;
    if (n.refs != 0) return;
    const TrajectoryNodeId up = n.parent;
    n.parent = kNoNode;
    free_list_[free_count_] = id;
    ++free_count_;
    id = up;
  }
}

TrajectoryNodeId TrajectoryTreeBase::parent(TrajectoryNodeId id) const {
  RBSLAM_ASSERT(id >= 0 && id < capacity_);
  return links_[id].parent;
}

std::uint32_t TrajectoryTreeBase::refs(TrajectoryNodeId id) const {
  RBSLAM_ASSERT(id >= 0 && id < capacity_);
  return links_[id].refs;
}

int TrajectoryTreeBase::Length(TrajectoryNodeId head) const {
  int length = 0;
  for (TrajectoryNodeId id = head; id != kNoNode && length < capacity_; id = links_[id].parent) {
    ++length;
  }
  return length;
}

}  // namespace rbslam
