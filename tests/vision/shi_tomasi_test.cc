#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>

#include "support/alloc_guard.h"
#include "rbslam/vision/shi_tomasi.h"
#include "test_images.h"

namespace rbslam::vision {
namespace {

constexpr int kW = 64;
constexpr int kH = 48;
Image<kW, kH> g_img;
float g_response[kW * kH];
ShiTomasiDetector<160, 512> g_det;
Image<160, 120> g_board;
Image<160, 120> g_tex;
StaticVector<Corner, 200> g_corners;

/// Brute force: Sobel (or central differences) at every pixel in double, block sums,
/// closed-form lambda_min.
double BruteForceMinEig(ConstGreyView im, int x, int y, int block, bool central = false) {
  const int hb = block / 2;
  double a = 0, b = 0, c = 0;
  for (int v = y - hb; v <= y + hb; ++v) {
    for (int u = x - hb; u <= x + hb; ++u) {
      auto p = [&](int du, int dv) { return static_cast<double>(im.at(u + du, v + dv)); };
      double gx = (p(1, -1) - p(-1, -1)) + 2 * (p(1, 0) - p(-1, 0)) + (p(1, 1) - p(-1, 1));
      double gy = (p(-1, 1) - p(-1, -1)) + 2 * (p(0, 1) - p(0, -1)) + (p(1, 1) - p(1, -1));
      if (central) {
        gx = p(1, 0) - p(-1, 0);
        gy = p(0, 1) - p(0, -1);
      }
      a += gx * gx;
      b += gx * gy;
      c += gy * gy;
    }
  }
  return 0.5 * (a + c) - std::sqrt(0.25 * (a - c) * (a - c) + b * b);
}

}  // namespace

TEST_CASE("ShiTomasi: response equals a brute-force eigenvalue computation (blocks 3, 5, 7)") {
  test::RenderNoise(g_img.view(), 11);
  for (int central = 0; central <= 1; ++central) {
    for (int block = 3; block <= 7; block += 2) {
      {
        rbslam::test::NoHeapScope guard;
        REQUIRE(g_det.ComputeResponse(g_img.view(), block, 0, Span<float>(g_response, kW * kH),
                                      central ? CornerGradient::kCentral : CornerGradient::kSobel)
                    .ok());
      }
      const int margin = block / 2 + 1;
      double worst = 0;
      int nonzero_outside = 0, positive = 0;
      for (int y = 0; y < kH; ++y) {
        for (int x = 0; x < kW; ++x) {
          const bool inside = x >= margin && y >= margin && x < kW - margin && y < kH - margin;
          if (!inside) {
            nonzero_outside += g_response[y * kW + x] != 0.0f;
            continue;
          }
          const double ref = BruteForceMinEig(g_img.view(), x, y, block, central != 0);
          positive += ref > 0;
          const double err =
              std::fabs(static_cast<double>(g_response[y * kW + x]) - ref) / (1.0 + std::fabs(ref));
          if (err > worst) worst = err;
        }
      }
      INFO("block " << block << " central " << central);
      CHECK(worst < 1e-4);
      CHECK(nonzero_outside == 0);
      CHECK(positive > (kW - 2 * margin) * (kH - 2 * margin) / 2);  // noise: responses everywhere
    }
  }
}

TEST_CASE("ShiTomasi: checkerboard corners are found at the square intersections") {
  constexpr int kSquare = 16;
  test::RenderCheckerboard(g_board.view(), kSquare);
  ShiTomasiParams p;
  p.max_corners = 100;
  p.min_distance = 5.0f;
  p.quality_level = 0.1f;
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_det.Detect(g_board.view(), p, g_corners).ok());
  }
  // Interior intersections: x = 16 i - 0.5, y = 16 j - 0.5 with i in 1..9, j in 1..7.
  const int nx = (160 - 1) / kSquare;
  const int ny = (120 - 1) / kSquare;
  CHECK(g_corners.size() == static_cast<std::size_t>(nx * ny));
  int matched[16][16] = {};
  for (const Corner& c : g_corners) {
    const int i = static_cast<int>(std::lround((c.x + 0.5f) / kSquare));
    const int j = static_cast<int>(std::lround((c.y + 0.5f) / kSquare));
    CHECK(std::fabs(c.x + 0.5f - static_cast<float>(i * kSquare)) <= 1.0f);
    CHECK(std::fabs(c.y + 0.5f - static_cast<float>(j * kSquare)) <= 1.0f);
    REQUIRE(i >= 1);
    REQUIRE(j >= 1);
    REQUIRE(i <= nx);
    REQUIRE(j <= ny);
    ++matched[i][j];
  }
  int missing = 0, duplicated = 0;
  for (int i = 1; i <= nx; ++i) {
    for (int j = 1; j <= ny; ++j) {
      missing += matched[i][j] == 0;
      duplicated += matched[i][j] > 1;
    }
  }
  CHECK(missing == 0);
  CHECK(duplicated == 0);
  // Sorted best first.
  for (std::size_t i = 1; i < g_corners.size(); ++i) {
    CHECK(g_corners[i - 1].response >= g_corners[i].response);
  }
}

TEST_CASE("ShiTomasi: checkerboard corners with central differences") {
  test::RenderCheckerboard(g_board.view(), 16);
  ShiTomasiParams p;
  p.gradient = CornerGradient::kCentral;
  p.max_corners = 100;
  p.min_distance = 5.0f;
  p.quality_level = 0.1f;
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_det.Detect(g_board.view(), p, g_corners).ok());
  }
  CHECK(g_corners.size() == 63u);
  for (const Corner& c : g_corners) {
    const float ex = 16.0f * std::round((c.x + 0.5f) / 16.0f) - 0.5f;
    const float ey = 16.0f * std::round((c.y + 0.5f) / 16.0f) - 0.5f;
    CHECK(std::fabs(c.x - ex) <= 1.0f);
    CHECK(std::fabs(c.y - ey) <= 1.0f);
  }
}

TEST_CASE("ShiTomasi: a bright blob's four corners") {
  static Image<40, 40> blob;
  test::Fill(blob.view(), 30);
  for (int y = 12; y < 28; ++y) {
    for (int x = 10; x < 30; ++x) blob.view().at(x, y) = 220;
  }
  ShiTomasiParams p;
  p.max_corners = 10;
  p.quality_level = 0.2f;
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_det.Detect(blob.view(), p, g_corners).ok());
  }
  REQUIRE(g_corners.size() == 4);
  const float ex[2] = {10.0f, 29.0f}, ey[2] = {12.0f, 27.0f};
  for (const Corner& c : g_corners) {
    const float dx = std::fmin(std::fabs(c.x - ex[0]), std::fabs(c.x - ex[1]));
    const float dy = std::fmin(std::fabs(c.y - ey[0]), std::fabs(c.y - ey[1]));
    CHECK(dx <= 1.0f);
    CHECK(dy <= 1.0f);
  }
}

TEST_CASE("ShiTomasi: max_corners, min_distance, bucketing, exclusion and mask are honoured") {
  test::RenderTexture(test::MakeTexture(3), g_tex.view());
  ShiTomasiParams p;
  p.max_corners = 200;
  p.quality_level = 0.001f;
  p.min_distance = 7.0f;
  rbslam::test::NoHeapScope guard;
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners).ok());
  const std::size_t all = g_corners.size();
  REQUIRE(all > 40);
  for (std::size_t i = 0; i < all; ++i) {
    for (std::size_t j = i + 1; j < all; ++j) {
      const float dx = g_corners[i].x - g_corners[j].x, dy = g_corners[i].y - g_corners[j].y;
      CHECK(dx * dx + dy * dy >= 49.0f);
    }
    if (i > 0) CHECK(g_corners[i - 1].response >= g_corners[i].response);
  }
  // max_corners: the best ones, the same as the head of the unlimited list.
  const Corner best = g_corners[0];
  p.max_corners = 10;
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners).ok());
  CHECK(g_corners.size() == 10);
  CHECK(g_corners[0].x == best.x);
  CHECK(g_corners[0].y == best.y);
  // quality_level: nothing below quality x best.
  p.max_corners = 200;
  p.quality_level = 0.3f;
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners).ok());
  CHECK(g_corners.size() < all);
  for (const Corner& c : g_corners) CHECK(c.response >= 0.3f * g_corners[0].response);
  // Bucketing: 4 x 3 grid, at most 2 per cell.
  p.quality_level = 0.001f;
  p.grid_cols = 4;
  p.grid_rows = 3;
  p.max_per_cell = 2;
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners).ok());
  int cells[3][4] = {};
  for (const Corner& c : g_corners) ++cells[static_cast<int>(c.y) * 3 / 120][static_cast<int>(c.x) * 4 / 160];
  int full = 0;
  for (auto& row : cells) {
    for (int n : row) {
      CHECK(n <= 2);
      full += n == 2;
    }
  }
  CHECK(full >= 10);  // the texture has corners everywhere: nearly every cell is filled
  CHECK(g_corners.size() <= 24);
  // Excluded points: no corner within the radius; they count in their bucket.
  p.grid_cols = 0;
  p.grid_rows = 0;
  p.exclusion_radius = 20.0f;
  const Vec2f live[2] = {Vec2f(40.0f, 40.0f), Vec2f(120.0f, 80.0f)};
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners, Span<const Vec2f>(live, 2)).ok());
  REQUIRE(g_corners.size() > 10);
  for (const Corner& c : g_corners) {
    for (const Vec2f& l : live) CHECK((Vec2f(c.x, c.y) - l).norm() >= 20.0f);
  }
  p.exclusion_radius = 0.0f;
  p.grid_cols = 1;
  p.grid_rows = 1;
  p.max_per_cell = 3;
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners, Span<const Vec2f>(live, 2)).ok());
  CHECK(g_corners.size() == 1);  // 3 per cell, 2 taken by the live points
  // Mask: only the left half.
  static Image<160, 120> mask;
  test::Fill(mask.view(), 0);
  for (int y = 0; y < 120; ++y) {
    for (int x = 0; x < 80; ++x) mask.view().at(x, y) = 1;
  }
  p.grid_cols = 0;
  p.grid_rows = 0;
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners, Span<const Vec2f>(), mask.view()).ok());
  REQUIRE(g_corners.size() > 10);
  for (const Corner& c : g_corners) CHECK(c.x < 80.0f);
  // Border: nothing closer than block/2 + 1 + border to the edge.
  p.border = 15;
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners).ok());
  for (const Corner& c : g_corners) {
    CHECK(c.x >= 17.0f);
    CHECK(c.y >= 17.0f);
    CHECK(c.x <= 160.0f - 18.0f);
    CHECK(c.y <= 120.0f - 18.0f);
  }
  // Output capacity bounds the count.
  static StaticVector<Corner, 5> five;
  p.border = 0;
  REQUIRE(g_det.Detect(g_tex.view(), p, five).ok());
  CHECK(five.size() == 5);
}

TEST_CASE("ShiTomasi: bad input gives a Status and leaves the output unchanged") {
  test::RenderTexture(test::MakeTexture(3), g_tex.view());
  static Image<200, 20> wide;
  test::Fill(wide.view(), 0);
  rbslam::test::NoHeapScope guard;
  ShiTomasiParams p;
  REQUIRE(g_det.Detect(g_tex.view(), p, g_corners).ok());
  const std::size_t n = g_corners.size();
  REQUIRE(n > 0);
  const float x0 = g_corners[0].x;
  auto bad = [&](ShiTomasiParams q) { return g_det.Detect(g_tex.view(), q, g_corners); };
  ShiTomasiParams q = p;
  q.block_size = 4;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.block_size = 9;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.quality_level = std::nanf("");
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.quality_level = 0.0f;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.min_distance = -1.0f;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.min_distance = INFINITY;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.max_corners = 0;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.grid_cols = 4;  // rows missing
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.grid_cols = 64;
  q.grid_rows = 64;
  q.max_per_cell = 1;  // 4096 cells > kMaxBuckets
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.gradient = static_cast<CornerGradient>(7);
  CHECK(bad(q) == Status::InvalidArgument());
  CHECK(g_det.Detect(ConstGreyView(), p, g_corners) == Status::InvalidArgument());
  CHECK(g_det.Detect(wide.view(), p, g_corners) == Status::OutOfRange());
  CHECK(g_det.Detect(g_tex.view(), p, g_corners, Span<const Vec2f>(), wide.view()) ==
        Status::InvalidArgument());
  CHECK(g_corners.size() == n);
  CHECK(g_corners[0].x == x0);
  static float resp[160 * 120];
  CHECK(g_det.ComputeResponse(g_tex.view(), 3, 0, Span<float>(resp, 160 * 119)) == Status::InvalidArgument());
  CHECK(g_det.ComputeResponse(g_tex.view(), 4, 0, Span<float>(resp, 160 * 120)) == Status::InvalidArgument());
  CHECK(g_det.ComputeResponse(wide.view(), 3, 0, Span<float>(resp, 200 * 20)) == Status::OutOfRange());
  // Too small for the block: Ok, no corners. NaN excluded points are ignored.
  static std::uint8_t tiny[5 * 5] = {};
  REQUIRE(g_det.Detect(ConstGreyView(tiny, 5, 5), p, g_corners).ok());
  CHECK(g_corners.empty());
  const Vec2f nan_point(std::nanf(""), 3.0f);
  q = p;
  q.exclusion_radius = 5.0f;
  q.grid_cols = 2;
  q.grid_rows = 2;
  q.max_per_cell = 100;
  REQUIRE(g_det.Detect(g_tex.view(), q, g_corners, Span<const Vec2f>(&nan_point, 1)).ok());
  CHECK(g_corners.size() > 0);
}

TEST_CASE("ShiTomasi: a full candidate heap keeps the best maxima") {
  static ShiTomasiDetector<160, 16> small_det;
  static StaticVector<Corner, 200> big;
  test::RenderTexture(test::MakeTexture(5), g_tex.view());
  ShiTomasiParams p;
  p.quality_level = 0.001f;
  p.min_distance = 0.0f;
  rbslam::test::NoHeapScope guard;
  REQUIRE(g_det.Detect(g_tex.view(), p, big).ok());
  REQUIRE(small_det.Detect(g_tex.view(), p, g_corners).ok());
  CHECK(small_det.dropped_candidates() > 0);
  REQUIRE(g_corners.size() == 16);
  for (std::size_t i = 0; i < 16; ++i) {
    CHECK(g_corners[i].x == big[i].x);
    CHECK(g_corners[i].y == big[i].y);
  }
}

}  // namespace rbslam::vision
