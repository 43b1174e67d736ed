// GREY / YUYV with strides to packed grey: values, strides, size errors.
#include <doctest/doctest.h>

#include <cstdint>
#include <vector>

#include "rbslam/port_v4l2/pixel_convert.h"
#include "support/alloc_guard.h"

namespace rbslam::test {
namespace {

using port_v4l2::GreyToGrey;
using port_v4l2::YuyvToGrey;

TEST_CASE("pixel convert: GREY rows with padding") {
  // 3x2, stride 5: row 0 = 1 2 3 | pad pad, row 1 = 4 5 6
  const std::vector<std::uint8_t> src = {1, 2, 3, 99, 99, 4, 5, 6};
  std::vector<std::uint8_t> dst(6, 0);
  Status status;
  {
    NoHeapScope guard;
    status = GreyToGrey(Span<const std::uint8_t>(src.data(), src.size()), 3, 2, 5,
                        Span<std::uint8_t>(dst.data(), dst.size()));
  }
  REQUIRE(status.ok());
  CHECK(dst == std::vector<std::uint8_t>{1, 2, 3, 4, 5, 6});
}

TEST_CASE("pixel convert: YUYV keeps the Y bytes, odd widths included") {
  // 3x2 (pairs rounded up: 4 pixels = 8 bytes per row), stride 10
  const std::vector<std::uint8_t> src = {10, 200, 11, 201, 12, 202, 77, 203, 0, 0,
                                         20, 200, 21, 201, 22, 202, 77, 203};
  std::vector<std::uint8_t> dst(6, 0);
  Status status;
  {
    NoHeapScope guard;
    status = YuyvToGrey(Span<const std::uint8_t>(src.data(), src.size()), 3, 2, 10,
                        Span<std::uint8_t>(dst.data(), dst.size()));
  }
  REQUIRE(status.ok());
  CHECK(dst == std::vector<std::uint8_t>{10, 11, 12, 20, 21, 22});
  CHECK(port_v4l2::YuyvRowBytes(3) == 8);
  CHECK(port_v4l2::YuyvRowBytes(4) == 8);
}

TEST_CASE("pixel convert: short source, small destination, bad stride") {
  std::vector<std::uint8_t> src(100, 7);
  std::vector<std::uint8_t> dst(100, 0);
  const Span<const std::uint8_t> s(src.data(), src.size());
  const Span<std::uint8_t> d(dst.data(), dst.size());
  CHECK(GreyToGrey(s.subspan(0, 10 * 9 + 9), 10, 10, 10, d) == Status::DataLoss());
  CHECK(GreyToGrey(s, 10, 10, 10, d.subspan(0, 99)) == Status::OutOfRange());
  CHECK(GreyToGrey(s, 10, 10, 9, d) == Status::InvalidArgument());
  CHECK(GreyToGrey(s, 0, 10, 10, d) == Status::InvalidArgument());
  CHECK(YuyvToGrey(s, 5, 10, 10, d) == Status::InvalidArgument());  // 5 px need 12 bytes
  CHECK(YuyvToGrey(s, 5, 9, 12, d) == Status::DataLoss());          // 8 * 12 + 12 > 100
  CHECK(YuyvToGrey(s, 5, 8, 12, d).ok());                           // 7 * 12 + 12 = 96
  CHECK(YuyvToGrey(s, 4, 10, 8, d.subspan(0, 39)) == Status::OutOfRange());
  CHECK(GreyToGrey(s, 10, 10, 10, d).ok());
  CHECK(dst[99] == 7);
}

}  // namespace
}  // namespace rbslam::test
