// SharedPool: a fixed pool of reference-counted items for copy-on-write sharing between
// particles (the grid's map patches, the monocular filter's landmarks).
//
//   * Allocate() hands out a zero-filled item with one reference.
//   * Retain()/Release() count the tables that point at an item; the item returns to the free
//     list when the count reaches zero.
//   * Clone() copies an item (for a table that is about to write into a shared one); Writable()
//     does the copy-on-write step: the item itself when unshared, else a clone that replaces
//     the caller's reference.
// Items are plain bytes to the pool (plain data: zero-fill and memcpy copy it exactly).
// Ids are 16 bits (at most 65,535 items); exhaustion is Status::ResourceExhausted, never an
// assertion. SharedPoolBase is size-erased (pointers into the storage of SharedPool<T, N> or a
// derived pool), so the algorithms exist once for every item type and capacity.
// Size: SharedPool<T, N> = N * (sizeof(T) + 4) + ~48 bytes (refcount and free-list slot each).
#pragma once

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "rbslam/base/status.h"

namespace rbslam {

/// Id meaning "no item".
constexpr std::uint16_t kNoSharedItem = 0xFFFFu;
/// Largest pool a 16-bit id can address.
constexpr int kMaxSharedItems = 0xFFFF;

class SharedPoolBase {
 public:
  SharedPoolBase(const SharedPoolBase&) = delete;
  SharedPoolBase& operator=(const SharedPoolBase&) = delete;

  [[nodiscard]] int capacity() const { return capacity_; }
  [[nodiscard]] int free_count() const { return free_count_; }
  [[nodiscard]] int in_use() const { return capacity_ - free_count_; }
  /// Largest in_use() seen since construction, Reset() or ResetPeak().
  [[nodiscard]] int peak_in_use() const { return peak_in_use_; }
  void ResetPeak() { peak_in_use_ = in_use(); }

  /// A zero-filled item with refcount 1, or ResourceExhausted.
  [[nodiscard]] Result<std::uint16_t> Allocate();
  /// A copy of item `id` with refcount 1, or ResourceExhausted (`id` untouched).
  [[nodiscard]] Result<std::uint16_t> Clone(std::uint16_t id);
  /// Copy-on-write: `*id` (held by the caller) if it is not shared, else a clone that takes
  /// the caller's reference (the shared item loses one). ResourceExhausted leaves `*id` as is.
  [[nodiscard]] Status MakeWritable(std::uint16_t* id);
  void Retain(std::uint16_t id);
  /// Drops one reference; the item is freed when none remain.
  void Release(std::uint16_t id);
  [[nodiscard]] std::uint16_t refcount(std::uint16_t id) const;
  [[nodiscard]] bool IsLive(std::uint16_t id) const { return id < capacity_ && refcounts_[id] > 0; }

  /// Frees every item (all tables pointing into the pool become invalid).
  void Reset();

 protected:
  SharedPoolBase(void* items, std::size_t item_size, std::uint16_t* refcounts,
                 std::uint16_t* free_list, int capacity);
  ~SharedPoolBase() = default;
  [[nodiscard]] const void* bytes(std::uint16_t id) const;
  /// The bytes of an unshared live item (asserts refcount == 1).
  [[nodiscard]] void* mutable_bytes(std::uint16_t id);

 private:
  std::uint16_t Take();

  unsigned char* items_;
  std::size_t item_size_;
  std::uint16_t* refcounts_;   ///< per item; 0 = free
  std::uint16_t* free_list_;   ///< stack of free ids, top at free_count_ - 1
  int capacity_;
  int free_count_ = 0;
  int peak_in_use_ = 0;
};

/// Typed view of a shared pool of T (storage elsewhere, e.g. SharedPool<T, N>).
template <typename T>
class SharedPoolOf : public SharedPoolBase {
  // Items are zero-filled and copied as bytes: plain data (fixed-size Eigen members are fine:
  // their copy constructors copy the coefficients and nothing else).
  static_assert(std::is_trivially_destructible<T>::value, "SharedPool items are plain data");

 public:
  [[nodiscard]] const T& get(std::uint16_t id) const {
    RBSLAM_ASSERT(IsLive(id));
    return *static_cast<const T*>(bytes(id));
  }
  /// An unshared item, to write (asserts refcount == 1: call MakeWritable first).
  [[nodiscard]] T& mutable_get(std::uint16_t id) { return *static_cast<T*>(mutable_bytes(id)); }

 protected:
  SharedPoolOf(T* items, std::uint16_t* refcounts, std::uint16_t* free_list, int capacity)
      : SharedPoolBase(items, sizeof(T), refcounts, free_list, capacity) {}
  ~SharedPoolOf() = default;
};

template <typename T, int kItems>
class SharedPool final : public SharedPoolOf<T> {
  static_assert(kItems > 0 && kItems <= kMaxSharedItems, "SharedPool: 1..65535 items");

 public:
  SharedPool() : SharedPoolOf<T>(items_, refcounts_, free_, kItems) {}

 private:
  T items_[static_cast<std::size_t>(kItems)];
  std::uint16_t refcounts_[static_cast<std::size_t>(kItems)];
  std::uint16_t free_[static_cast<std::size_t>(kItems)];
};

}  // namespace rbslam
