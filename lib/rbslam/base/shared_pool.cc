#include "rbslam/base/shared_pool.h"

#include <cstring>

namespace rbslam {

SharedPoolBase::SharedPoolBase(void* items, std::size_t item_size, std::uint16_t* refcounts,
                               std::uint16_t* free_list, int capacity)
    : items_(static_cast<unsigned char*>(items)),
      item_size_(item_size),
      refcounts_(refcounts),
      free_list_(free_list),
      capacity_(capacity) {
  RBSLAM_ASSERT(items != nullptr && item_size > 0 && capacity > 0 && capacity <= kMaxSharedItems);
  Reset();
}

void SharedPoolBase::Reset() {
  // Free ids are handed out in increasing order (top of the stack = lowest id).
  for (int i = 0; i < capacity_; ++i) {
    refcounts_[i] = 0;
    free_list_[i] = static_cast<std::uint16_t>(capacity_ - 1 - i);
  }
  free_count_ = capacity_;
  peak_in_use_ = 0;
}

std::uint16_t SharedPoolBase::Take() {
  --free_count_;
  const std::uint16_t id = free_list_[free_count_];
  refcounts_[id] = 1;
  if (in_use() > peak_in_use_) peak_in_use_ = in_use();
  return id;
}

Result<std::uint16_t> SharedPoolBase::Allocate() {
  if (free_count_ == 0) return Status::ResourceExhausted();
  const std::uint16_t id = Take();
  std::memset(items_ + static_cast<std::size_t>(id) * item_size_, 0, item_size_);
  return id;
}

Result<std::uint16_t> SharedPoolBase::Clone(std::uint16_t id) {
  RBSLAM_ASSERT(IsLive(id));
  if (free_count_ == 0) return Status::ResourceExhausted();
  const std::uint16_t copy = Take();
  std::memcpy(items_ + static_cast<std::size_t>(copy) * item_size_,
              items_ + static_cast<std::size_t>(id) * item_size_, item_size_);
  return copy;
}

Status SharedPoolBase::MakeWritable(std::uint16_t* id) {
  RBSLAM_ASSERT(id != nullptr && IsLive(*id));
  if (refcounts_[*id] == 1) return Status::Ok();
  const Result<std::uint16_t> copy = Clone(*id);
  if (!copy.ok()) return copy.status();
  Release(*id);
  *id = *copy;
  return Status::Ok();
}

void SharedPoolBase::Retain(std::uint16_t id) {
  RBSLAM_ASSERT(IsLive(id) && refcounts_[id] < 0xFFFFu);
  ++refcounts_[id];
}

void SharedPoolBase::Release(std::uint16_t id) {
  RBSLAM_ASSERT(IsLive(id));
  --refcounts_[id];
  if (refcounts_[id] == 0) {
    free_list_[free_count_] = id;
    ++free_count_;
  }
}

std::uint16_t SharedPoolBase::refcount(std::uint16_t id) const {
  RBSLAM_ASSERT(id < capacity_);
  return refcounts_[id];
}

const void* SharedPoolBase::bytes(std::uint16_t id) const {
  RBSLAM_ASSERT(id < capacity_);
  return items_ + static_cast<std::size_t>(id) * item_size_;
}

void* SharedPoolBase::mutable_bytes(std::uint16_t id) {
  RBSLAM_ASSERT(id < capacity_ && refcounts_[id] == 1);
  return items_ + static_cast<std::size_t>(id) * item_size_;
}

}  // namespace rbslam
