#include "rbslam/base/shared_pool.h"

#include <doctest/doctest.h>

#include "support/alloc_guard.h"

namespace rbslam {
namespace {

struct Item {
  int value;
  float weight;
};

TEST_CASE("SharedPool: zeroed allocation, copy-on-write, refcounts back to zero") {
  static SharedPool<Item, 3> pool;
  pool.Reset();
  test::NoHeapScope guard;
  std::uint16_t a = pool.Allocate().value();
  CHECK(pool.get(a).value == 0);
  pool.mutable_get(a).value = 7;
  // Unshared: MakeWritable keeps the id and allocates nothing.
  std::uint16_t writer = a;
  REQUIRE(pool.MakeWritable(&writer).ok());
  CHECK(writer == a);
  CHECK(pool.in_use() == 1);
  // Shared by two tables: the writer gets a clone, the reader keeps the original.
  pool.Retain(a);
  std::uint16_t reader = a;
  REQUIRE(pool.MakeWritable(&writer).ok());
  CHECK(writer != reader);
  CHECK(pool.refcount(reader) == 1);
  CHECK(pool.refcount(writer) == 1);
  pool.mutable_get(writer).value = 9;
  CHECK(pool.get(reader).value == 7);
  CHECK(pool.get(writer).value == 9);
  CHECK(pool.in_use() == 2);
  CHECK(pool.peak_in_use() == 2);
  pool.Release(reader);
  pool.Release(writer);
  CHECK(pool.in_use() == 0);
}

TEST_CASE("SharedPool: exhaustion leaves the caller's id and the pool unchanged") {
  static SharedPool<Item, 2> pool;
  pool.Reset();
  test::NoHeapScope guard;
  const std::uint16_t a = pool.Allocate().value();
  const std::uint16_t b = pool.Allocate().value();
  CHECK(pool.Allocate().status() == Status::ResourceExhausted());
  pool.Retain(a);
  std::uint16_t writer = a;
  CHECK(pool.MakeWritable(&writer) == Status::ResourceExhausted());
  CHECK(writer == a);
  CHECK(pool.refcount(a) == 2);
  CHECK(pool.Clone(b).status() == Status::ResourceExhausted());
  pool.Release(a);
  pool.Release(a);
  pool.Release(b);
  CHECK(pool.in_use() == 0);
  CHECK(pool.free_count() == 2);
}

}  // namespace
}  // namespace rbslam
