// ResizeGrey (area and bilinear) and ReadImageGreyResized.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "image_fixtures.h"
#include "rbslam/port_file/image_reader.h"
#include "rbslam/port_file/image_resize.h"
#include "test_files.h"

using rbslam::Span;
using rbslam::Status;
using rbslam::vision::ConstGreyView;
using rbslam::vision::GreyView;
using namespace rbslam::port_file;
using namespace rbslam::test;

TEST_CASE("ResizeGrey: same size copies exactly (strided source), constant stays constant") {
  const Bytes p = Pattern(10, 7, 1);
  const ConstGreyView whole(p.data(), 10, 7);
  const ConstGreyView sub = whole.SubView(1, 2, 6, 4);  // stride 10
  for (ResizeMethod m : {ResizeMethod::kArea, ResizeMethod::kBilinear}) {
    Bytes out(24);
    REQUIRE(ResizeGrey(sub, GreyView(out.data(), 6, 4), m).ok());
    for (int y = 0; y < 4; ++y) {
      for (int x = 0; x < 6; ++x) REQUIRE(out[static_cast<std::size_t>(y * 6 + x)] == sub.at(x, y));
    }
    const Bytes flat(35, 77);
    for (int w : {1, 3, 5, 9, 20}) {
      Bytes o(static_cast<std::size_t>(w * 11));
      REQUIRE(ResizeGrey(ConstGreyView(flat.data(), 7, 5), GreyView(o.data(), w, 11), m).ok());
      for (std::uint8_t v : o) REQUIRE(v == 77);
    }
  }
}

TEST_CASE("ResizeGrey kArea: halving equals the 2x2 box, a third averages 3x3 blocks") {
  const int w = 12, h = 9;
  const Bytes p = Pattern(w, h, 1, 4);
  const ConstGreyView src(p.data(), w, h);
  Bytes half(6 * 4);
  REQUIRE(ResizeGrey(src, GreyView(half.data(), 6, 4)).ok());
  // 9 rows -> 4: not an exact halving vertically; check the horizontal halving on 8 x 12 too.
  Bytes p8(static_cast<std::size_t>(12 * 8));
  std::memcpy(p8.data(), p.data(), p8.size());
  Bytes h8(6 * 4);
  REQUIRE(ResizeGrey(ConstGreyView(p8.data(), 12, 8), GreyView(h8.data(), 6, 4)).ok());
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 6; ++x) {
      const int s = src.at(2 * x, 2 * y) + src.at(2 * x + 1, 2 * y) + src.at(2 * x, 2 * y + 1) +
                    src.at(2 * x + 1, 2 * y + 1);
      REQUIRE(int{h8[static_cast<std::size_t>(y * 6 + x)]} == (s + 2) / 4);
    }
  }
  Bytes third(4 * 3);
  REQUIRE(ResizeGrey(src, GreyView(third.data(), 4, 3)).ok());
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 4; ++x) {
      int s = 0;
      for (int dy = 0; dy < 3; ++dy) {
        for (int dx = 0; dx < 3; ++dx) s += src.at(3 * x + dx, 3 * y + dy);
      }
      REQUIRE(int{third[static_cast<std::size_t>(y * 4 + x)]} == (s + 4) / 9);
    }
  }
  // 3 -> 2 pixels: output 0 covers input 0 and half of input 1.
  const Bytes row = {0, 90, 180};
  Bytes two(2);
  REQUIRE(ResizeGrey(ConstGreyView(row.data(), 3, 1), GreyView(two.data(), 2, 1)).ok());
  CHECK(two[0] == 30);   // (2*0 + 1*90) / 3
  CHECK(two[1] == 150);  // (1*90 + 2*180) / 3
}

TEST_CASE("ResizeGrey kBilinear: centre-aligned, exact on a linear ramp, clamped at borders") {
  const Bytes ramp = {0, 40, 80, 120};
  Bytes two(2);
  REQUIRE(ResizeGrey(ConstGreyView(ramp.data(), 4, 1), GreyView(two.data(), 2, 1),
                     ResizeMethod::kBilinear).ok());
  CHECK(two[0] == 20);   // position 0.5
  CHECK(two[1] == 100);  // position 2.5
  Bytes eight(8);
  REQUIRE(ResizeGrey(ConstGreyView(ramp.data(), 4, 1), GreyView(eight.data(), 8, 1),
                     ResizeMethod::kBilinear).ok());
  // Positions -0.25 (clamped to 0), 0.25, 0.75, ..., 3.25 (clamped to 3).
  const int expect[8] = {0, 10, 30, 50, 70, 90, 110, 120};
  for (int i = 0; i < 8; ++i) CHECK(int{eight[static_cast<std::size_t>(i)]} == expect[i]);
}

TEST_CASE("ResizeGrey: empty or overlapping views are InvalidArgument; ReadImageGreyResized") {
  Bytes a(16, 1);
  CHECK(ResizeGrey(ConstGreyView(), GreyView(a.data(), 4, 4)) == Status::InvalidArgument());
  CHECK(ResizeGrey(ConstGreyView(a.data(), 4, 4), GreyView()) == Status::InvalidArgument());
  CHECK(ResizeGrey(ConstGreyView(a.data(), 4, 4), GreyView(a.data() + 8, 2, 2)) ==
        Status::InvalidArgument());

  const std::string path = TempPath("resize.pgm");
  const Bytes p = Pattern(20, 10, 1);
  WriteBytes(path, EncodePnm(p, 20, 10, 1));
  Bytes storage(50);
  GreyView out;
  ReadError e;
  REQUIRE(ReadImageGreyResized(path.c_str(), 10, 5, Span<std::uint8_t>(storage.data(), storage.size()), &out, &e).ok());
  CHECK(out.width() == 10);
  CHECK(out.height() == 5);
  Bytes box(50);
  GreyView boxed;
  REQUIRE(ReadImageGrey(path.c_str(), Span<std::uint8_t>(box.data(), box.size()), &boxed, &e, 2).ok());
  CHECK(std::memcmp(out.data(), boxed.data(), 50) == 0);
  CHECK(ReadImageGreyResized(path.c_str(), 10, 6, Span<std::uint8_t>(storage.data(), storage.size()), &out, &e) ==
        Status::OutOfRange());
  CHECK(ReadImageGreyResized(path.c_str(), 0, 6, Span<std::uint8_t>(storage.data(), storage.size()), &out, &e) ==
        Status::InvalidArgument());
  CHECK(ReadImageGreyResized((path + ".none").c_str(), 10, 5, Span<std::uint8_t>(storage.data(), storage.size()), &out, &e) ==
        Status::Unavailable());
  ::unlink(path.c_str());
}
