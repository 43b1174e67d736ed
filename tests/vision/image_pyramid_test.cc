#include <doctest/doctest.h>

#include <cstdint>

#include "support/alloc_guard.h"
#include "rbslam/vision/image.h"
#include "rbslam/vision/pyramid.h"
#include "test_images.h"

namespace rbslam::vision {
namespace {

// Reference pyrDown: the 5x5 binomial kernel on every output pixel, REFLECT_101 borders.
int Reflect(int i, int n) {
  if (n == 1) return 0;
  if (i < 0) i = -i;
  if (i >= n) i = 2 * n - 2 - i;
  return i < 0 ? 0 : (i >= n ? n - 1 : i);
}

int ReferenceDown(ConstGreyView src, int ox, int oy) {
  static const int k[5] = {1, 4, 6, 4, 1};
  int s = 0;
  for (int j = 0; j < 5; ++j) {
    for (int i = 0; i < 5; ++i) {
      s += k[i] * k[j] * src.at(Reflect(2 * ox + i - 2, src.width()), Reflect(2 * oy + j - 2, src.height()));
    }
  }
  return (s + 128) >> 8;
}

Image<97, 61> g_src;
Pyramid<97, 61, 4> g_pyr;

}  // namespace

TEST_CASE("Image: CopyFrom / Resize validate and leave the image unchanged on error") {
  static Image<16, 8> img;
  static std::uint8_t big[20 * 10];
  static std::uint8_t small[4 * 3] = {1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12};
  rbslam::test::NoHeapScope guard;
  CHECK(img.width() == 16);  // a new image has its capacity size
  CHECK(img.height() == 8);
  CHECK(img.Resize(0, 0).ok());
  CHECK(img.empty());
  CHECK(img.view().data() == nullptr);
  CHECK(img.CopyFrom(ConstGreyView(small, 4, 3)).ok());
  CHECK(img.width() == 4);
  CHECK(img.height() == 3);
  CHECK(img.view().at(3, 2) == 12);
  CHECK(img.view().stride_bytes() == 4);
  CHECK(img.CopyFrom(ConstGreyView(big, 20, 10)) == Status::OutOfRange());
  CHECK(img.CopyFrom(ConstGreyView()) == Status::InvalidArgument());
  CHECK(img.Resize(17, 8) == Status::OutOfRange());
  CHECK(img.Resize(-1, 8) == Status::InvalidArgument());
  CHECK(img.width() == 4);  // unchanged
  CHECK(img.view().at(0, 1) == 5);
  // A strided source (sub-view) is copied row by row.
  CHECK(img.CopyFrom(ConstGreyView(small, 4, 3).SubView(1, 1, 2, 2)).ok());
  CHECK(img.view().at(0, 0) == 6);
  CHECK(img.view().at(1, 1) == 11);
  CHECK(img.Resize(16, 8).ok());
  CHECK(img.view().width() == 16);
}

TEST_CASE("Pyramid: level sizes, storage, and the 5-tap reduction against a reference") {
  static_assert(PyramidLevelSide(97, 1) == 49 && PyramidLevelSide(97, 3) == 13, "sizes");
  static_assert(PyramidStorageBytes(97, 61, 4) == 97 * 61 + 49 * 31 + 25 * 16 + 13 * 8, "bytes");
  test::RenderNoise(g_src.view(), 7);
  rbslam::test::NoHeapScope guard;
  REQUIRE(g_pyr.Build(g_src.view()).ok());
  REQUIRE(g_pyr.levels() == 4);
  for (int l = 0; l < 4; ++l) {
    CHECK(g_pyr.level(l).width() == PyramidLevelSide(97, l));
    CHECK(g_pyr.level(l).height() == PyramidLevelSide(61, l));
  }
  int mismatches = 0;
  for (int l = 1; l < 4; ++l) {
    const ConstGreyView src = g_pyr.level(l - 1);
    const ConstGreyView dst = g_pyr.level(l);
    for (int y = 0; y < dst.height(); ++y) {
      for (int x = 0; x < dst.width(); ++x) mismatches += dst.at(x, y) != ReferenceDown(src, x, y);
    }
  }
  CHECK(mismatches == 0);
  // Level 0 is a copy.
  CHECK(g_pyr.level(0).at(96, 60) == g_src.view().at(96, 60));
  // Fewer levels on request.
  REQUIRE(g_pyr.Build(g_src.view(), 2).ok());
  CHECK(g_pyr.levels() == 2);
}

TEST_CASE("Pyramid: tiny images and a constant image stay exact") {
  static Pyramid<8, 8, 5> pyr;
  static std::uint8_t px[3 * 2] = {9, 9, 9, 9, 9, 9};
  rbslam::test::NoHeapScope guard;
  REQUIRE(pyr.Build(ConstGreyView(px, 3, 2)).ok());
  CHECK(pyr.levels() == 5);
  CHECK(pyr.level(4).width() == 1);
  CHECK(pyr.level(4).height() == 1);
  CHECK(pyr.level(1).at(1, 0) == 9);
  CHECK(pyr.level(4).at(0, 0) == 9);
  static std::uint8_t one = 200;
  REQUIRE(pyr.Build(ConstGreyView(&one, 1, 1)).ok());
  CHECK(pyr.level(3).at(0, 0) == 200);
}

TEST_CASE("Pyramid: bad input is rejected and the pyramid is unchanged") {
  static Pyramid<16, 16, 3> pyr;
  static std::uint8_t px[20 * 20] = {};
  rbslam::test::NoHeapScope guard;
  REQUIRE(pyr.Build(ConstGreyView(px, 16, 16)).ok());
  CHECK(pyr.Build(ConstGreyView()) == Status::InvalidArgument());
  CHECK(pyr.Build(ConstGreyView(px, 17, 16)) == Status::OutOfRange());
  CHECK(pyr.Build(ConstGreyView(px, 16, 20)) == Status::OutOfRange());
  CHECK(pyr.Build(ConstGreyView(px, 16, 16), 4) == Status::InvalidArgument());
  CHECK(pyr.Build(ConstGreyView(px, 16, 16), -1) == Status::InvalidArgument());
  CHECK(pyr.levels() == 3);
  CHECK(pyr.level(0).width() == 16);
}

}  // namespace rbslam::vision
