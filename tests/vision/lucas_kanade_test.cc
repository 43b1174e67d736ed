#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "support/alloc_guard.h"
#include "rbslam/vision/lucas_kanade.h"
#include "rbslam/vision/shi_tomasi.h"
#include "test_images.h"

namespace rbslam::vision {
namespace {

constexpr int kW = 160;
constexpr int kH = 120;
constexpr std::size_t kN = 40;

Image<kW, kH> g_a;
Image<kW, kH> g_b;
Pyramid<kW, kH, 4> g_pa;
Pyramid<kW, kH, 4> g_pb;
LucasKanade g_klt;
ShiTomasiDetector<kW, 1024> g_det;
StaticVector<Corner, kN> g_corners;
Vec2f g_p0[kN];
Vec2f g_p1[kN];
TrackStatus g_status[kN];
float g_err[kN];

/// Shi-Tomasi seeds at least `border` px inside; returns how many.
std::size_t Seeds(ConstGreyView im, int border, std::size_t max) {
  ShiTomasiParams p;
  p.max_corners = static_cast<std::int32_t>(max);
  p.min_distance = 8.0f;
  p.border = border;
  REQUIRE(g_det.Detect(im, p, g_corners).ok());
  for (std::size_t i = 0; i < g_corners.size(); ++i) g_p0[i] = Vec2f(g_corners[i].x, g_corners[i].y);
  return g_corners.size();
}

struct Outcome {
  std::size_t tracked = 0;
  double max_err = 0;
  double mean_err = 0;
};

Outcome Compare(std::size_t n, const test::Warp& warp) {
  Outcome o;
  for (std::size_t i = 0; i < n; ++i) {
    if (g_status[i] != TrackStatus::kTracked) continue;
    ++o.tracked;
    const double e = static_cast<double>((g_p1[i] - warp.Apply(g_p0[i])).norm());
    o.max_err = e > o.max_err ? e : o.max_err;
    o.mean_err += e;
  }
  if (o.tracked > 0) o.mean_err /= static_cast<double>(o.tracked);
  return o;
}

Status Run(std::size_t n, const LucasKanadeParams& params) {
  rbslam::test::NoHeapScope guard;
  return g_klt.Track(g_pa, g_pb, Span<const Vec2f>(g_p0, n), Span<Vec2f>(g_p1, n),
                     Span<TrackStatus>(g_status, n), Span<float>(g_err, n), params);
}

void Prepare(const test::Texture& tex, const test::Warp& warp) {
  test::RenderTexture(tex, g_a.view());
  test::RenderWarped(tex, warp, g_b.view());
  REQUIRE(g_pa.Build(g_a.view()).ok());
  REQUIRE(g_pb.Build(g_b.view()).ok());
}

}  // namespace

TEST_CASE("LucasKanade: sub-pixel translations are recovered within 0.05 px") {
  const test::Texture tex = test::MakeTexture(21);
  const double shifts[][2] = {{0.3, -0.7}, {1.25, 0.5}, {-2.4, 1.6}, {3.5, -2.75}, {0.05, 0.0}};
  for (const auto& s : shifts) {
    const test::Warp warp = test::Warp::Translation(s[0], s[1]);
    Prepare(tex, warp);
    const std::size_t n = Seeds(g_a.view(), 14, kN);
    REQUIRE(n >= 20);
    LucasKanadeParams p;
    p.max_level = 2;
    REQUIRE(Run(n, p).ok());
    const Outcome o = Compare(n, warp);
    INFO("shift " << s[0] << ", " << s[1] << ": max " << o.max_err << " mean " << o.mean_err);
    CHECK(o.tracked == n);
    CHECK(o.max_err < 0.05);
    for (std::size_t i = 0; i < n; ++i) CHECK(g_err[i] < 3.0f);  // mean |J - I| [grey]
  }
}

TEST_CASE("LucasKanade: small affine warps") {
  // The model is a pure translation (Bouguet's Sec. 2.4): an affine warp leaves a residual
  // that biases it. 0.5 % scale + 0.3 deg: within 0.05 px; 1 % + 0.5 deg and 2 % + 1 deg:
  // mean within 0.05 / 0.08 px, worst point 0.1 / 0.25 px (measured 0.075 / 0.17).
  const test::Texture tex = test::MakeTexture(22);
  struct Case {
    test::Warp warp;
    double max_err, mean_err;
  };
  const Case cases[] = {
      {test::Warp::Similarity(1.005, 0.3 * 0.0174533, 80, 60, 0.8, -0.4), 0.05, 0.05},
      {test::Warp::Similarity(1.01, 0.5 * 0.0174533, 80, 60, 0.8, -0.4), 0.1, 0.05},
      {test::Warp::Similarity(0.98, -1.0 * 0.0174533, 80, 60, -1.3, 0.6), 0.25, 0.08},
  };
  for (const Case& c : cases) {
    Prepare(tex, c.warp);
    const std::size_t n = Seeds(g_a.view(), 16, kN);
    REQUIRE(n >= 20);
    LucasKanadeParams p;
    p.max_level = 2;
    REQUIRE(Run(n, p).ok());
    const Outcome o = Compare(n, c.warp);
    INFO("max " << o.max_err << " mean " << o.mean_err);
    CHECK(o.tracked == n);
    CHECK(o.max_err < c.max_err);
    CHECK(o.mean_err < c.mean_err);
  }
}

TEST_CASE("LucasKanade: a 20 px motion is recovered through the pyramid") {
  static Image<320, 240> a, b;
  static Pyramid<320, 240, 4> pa, pb;
  const test::Texture tex = test::MakeTexture(23);
  const test::Warp warp = test::Warp::Translation(20.0, -12.5);
  test::RenderTexture(tex, a.view());
  test::RenderWarped(tex, warp, b.view());
  REQUIRE(pa.Build(a.view()).ok());
  REQUIRE(pb.Build(b.view()).ok());
  ShiTomasiParams sp;
  sp.max_corners = static_cast<std::int32_t>(kN);
  sp.min_distance = 20.0f;
  sp.border = 40;
  static ShiTomasiDetector<320, 1024> det;
  REQUIRE(det.Detect(a.view(), sp, g_corners).ok());
  const std::size_t n = g_corners.size();
  REQUIRE(n >= 30);
  for (std::size_t i = 0; i < n; ++i) g_p0[i] = Vec2f(g_corners[i].x, g_corners[i].y);
  LucasKanadeParams p;
  p.max_level = 3;
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_klt.Track(pa, pb, Span<const Vec2f>(g_p0, n), Span<Vec2f>(g_p1, n),
                        Span<TrackStatus>(g_status, n), Span<float>(), p).ok());
  }
  const Outcome o = Compare(n, warp);
  INFO("max " << o.max_err << " mean " << o.mean_err);
  CHECK(o.tracked == n);
  CHECK(o.max_err < 0.05);
  // Without the pyramid the same motion is not found.
  p.max_level = 0;
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_klt.Track(pa, pb, Span<const Vec2f>(g_p0, n), Span<Vec2f>(g_p1, n),
                        Span<TrackStatus>(g_status, n), Span<float>(), p).ok());
  }
  std::size_t good = 0;
  for (std::size_t i = 0; i < n; ++i) {
    good += g_status[i] == TrackStatus::kTracked &&
            (g_p1[i] - warp.Apply(g_p0[i])).norm() < 0.1f;
  }
  CHECK(good < n / 4);
  // With an initial guess 1 px off, a single level suffices.
  for (std::size_t i = 0; i < n; ++i) g_p1[i] = warp.Apply(g_p0[i]) + Vec2f(0.7f, -0.7f);
  p.use_initial_guess = true;
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_klt.Track(pa, pb, Span<const Vec2f>(g_p0, n), Span<Vec2f>(g_p1, n),
                        Span<TrackStatus>(g_status, n), Span<float>(), p).ok());
  }
  const Outcome guessed = Compare(n, warp);
  CHECK(guessed.tracked == n);
  CHECK(guessed.max_err < 0.05);
}

TEST_CASE("LucasKanade: occluded patches are lost (error threshold, forward-backward check)") {
  const test::Texture tex = test::MakeTexture(24);
  const test::Texture other = test::MakeTexture(99);
  const test::Warp warp = test::Warp::Translation(1.5, 1.0);
  Prepare(tex, warp);
  const std::size_t n = Seeds(g_a.view(), 16, kN);
  REQUIRE(n >= 20);
  // Occlude every other point: a 25 x 25 patch of another texture (and an offset) over it.
  static Image<kW, kH> occluder;
  test::RenderWarped(other, test::Warp::Translation(7.0, 3.0), occluder.view());
  bool occluded[kN] = {};
  for (std::size_t i = 0; i < n; i += 2) {
    occluded[i] = true;
    const Vec2f c = warp.Apply(g_p0[i]);
    for (int y = static_cast<int>(c.y()) - 12; y <= static_cast<int>(c.y()) + 12; ++y) {
      for (int x = static_cast<int>(c.x()) - 12; x <= static_cast<int>(c.x()) + 12; ++x) {
        if (g_b.view().Contains(x, y)) g_b.view().at(x, y) = occluder.view().at(x, y);
      }
    }
  }
  REQUIRE(g_pb.Build(g_b.view()).ok());
  // Points far enough from every occluder (their windows are clean).
  bool clean[kN] = {};
  for (std::size_t i = 0; i < n; ++i) {
    clean[i] = !occluded[i];
    for (std::size_t j = 0; j < n; j += 2) {
      if (i != j && (g_p0[i] - g_p0[j]).cwiseAbs().maxCoeff() < 12.0f + 10.0f + 3.0f) clean[i] = false;
    }
  }
  LucasKanadeParams p;
  p.max_level = 2;
  p.max_error = 6.0f;  // clean windows: ~0.5 grey (quantisation)
  REQUIRE(Run(n, p).ok());
  std::size_t lost_occluded = 0, n_occluded = 0, clean_tracked = 0, n_clean = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (occluded[i]) {
      ++n_occluded;
      lost_occluded += g_status[i] != TrackStatus::kTracked;
    }
    if (clean[i]) {
      ++n_clean;
      clean_tracked += g_status[i] == TrackStatus::kTracked;
    }
  }
  CHECK(lost_occluded == n_occluded);
  CHECK(clean_tracked == n_clean);
  // Forward-backward alone (no error threshold) rejects the occluded tracks too.
  p.max_error = 0.0f;
  REQUIRE(Run(n, p).ok());
  std::size_t accepted_without_fb = 0;
  for (std::size_t i = 0; i < n; ++i) accepted_without_fb += occluded[i] && g_status[i] == TrackStatus::kTracked;
  p.forward_backward_threshold = 0.5f;
  REQUIRE(Run(n, p).ok());
  std::size_t fb_rejected = 0, occluded_tracked = 0;
  clean_tracked = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (occluded[i]) {
      occluded_tracked += g_status[i] == TrackStatus::kTracked;
      fb_rejected += g_status[i] == TrackStatus::kLostForwardBackward;
    }
    if (clean[i]) clean_tracked += g_status[i] == TrackStatus::kTracked;
  }
  MESSAGE("occluded: " << n_occluded << ", accepted without checks " << accepted_without_fb
                       << ", rejected by forward-backward " << fb_rejected);
  CHECK(accepted_without_fb * 2 > n_occluded);  // plain LK converges somewhere on most...
  CHECK(fb_rejected * 4 >= n_occluded * 3);     // ...and the backward track exposes them
  CHECK(occluded_tracked * 4 <= n_occluded);
  CHECK(clean_tracked == n_clean);
}

TEST_CASE("LucasKanade: points leaving the image and near the border") {
  const test::Texture tex = test::MakeTexture(25);
  const test::Warp warp = test::Warp::Translation(12.0, 0.0);
  Prepare(tex, warp);
  const Vec2f pts[] = {Vec2f(155.0f, 60.0f), Vec2f(150.0f, 30.0f), Vec2f(4.0f, 60.0f),
                       Vec2f(80.0f, 3.0f), Vec2f(-300.0f, 50.0f)};
  const std::size_t n = 5;
  for (std::size_t i = 0; i < n; ++i) g_p0[i] = pts[i];
  LucasKanadeParams p;
  p.max_level = 2;
  p.window = 15;
  REQUIRE(Run(n, p).ok());
  CHECK(g_status[0] == TrackStatus::kLostOutOfImage);  // lands at x = 167 > 159
  CHECK(g_status[1] == TrackStatus::kLostOutOfImage);  // 162
  CHECK(g_status[4] == TrackStatus::kLostOutOfImage);  // far outside
  // Near the border, moving inwards: tracked (window partly outside, clamped samples).
  CHECK(g_status[2] == TrackStatus::kTracked);
  CHECK(g_status[3] == TrackStatus::kTracked);
  // Clamped samples do not move with the scene: a bias below 1 px (FeatureTracker's
  // edge_margin keeps tracks away from it).
  CHECK((g_p1[2] - warp.Apply(g_p0[2])).norm() < 1.0f);
  CHECK((g_p1[3] - warp.Apply(g_p0[3])).norm() < 1.0f);
}

TEST_CASE("LucasKanade: flat and edge-only windows have a small eigenvalue") {
  test::Fill(g_a.view(), 100);
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) g_b.view().at(x, y) = static_cast<std::uint8_t>(x < 80 ? 50 : 200);
  }
  REQUIRE(g_pa.Build(g_a.view()).ok());
  REQUIRE(g_pb.Build(g_b.view()).ok());
  LucasKanadeParams p;
  g_p0[0] = Vec2f(80.0f, 60.0f);
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_klt.Track(g_pa, g_pb, Span<const Vec2f>(g_p0, 1), Span<Vec2f>(g_p1, 1),
                        Span<TrackStatus>(g_status, 1), Span<float>(), p).ok());
    CHECK(g_status[0] == TrackStatus::kLostSmallEigenvalue);
    // A vertical edge: the aperture problem, lambda_min = 0.
    REQUIRE(g_klt.Track(g_pb, g_pa, Span<const Vec2f>(g_p0, 1), Span<Vec2f>(g_p1, 1),
                        Span<TrackStatus>(g_status, 1), Span<float>(), p).ok());
    CHECK(g_status[0] == TrackStatus::kLostSmallEigenvalue);
    // With the threshold at 0 only the determinant check is left: still lost (singular G).
    p.min_eigen_threshold = 0.0f;
    REQUIRE(g_klt.Track(g_pb, g_pa, Span<const Vec2f>(g_p0, 1), Span<Vec2f>(g_p1, 1),
                        Span<TrackStatus>(g_status, 1), Span<float>(), p).ok());
    CHECK(g_status[0] == TrackStatus::kLostSmallEigenvalue);
  }
}

TEST_CASE("LucasKanade: not converged, invalid points and bad arguments") {
  const test::Texture tex = test::MakeTexture(26);
  const test::Warp warp = test::Warp::Translation(6.3, -4.1);
  Prepare(tex, warp);
  const std::size_t n = Seeds(g_a.view(), 16, 10);
  REQUIRE(n == 10);
  LucasKanadeParams p;
  p.max_level = 0;
  p.max_iterations = 1;
  p.reject_not_converged = true;
  REQUIRE(Run(n, p).ok());
  std::size_t not_converged = 0;
  for (std::size_t i = 0; i < n; ++i) not_converged += g_status[i] == TrackStatus::kLostNotConverged;
  CHECK(not_converged == n);
  p = LucasKanadeParams();
  g_p0[1] = Vec2f(std::nanf(""), 20.0f);
  g_p0[2] = Vec2f(1e30f, 20.0f);
  g_p0[3] = Vec2f(INFINITY, 20.0f);
  REQUIRE(Run(n, p).ok());
  CHECK(g_status[0] == TrackStatus::kTracked);
  CHECK(g_status[1] == TrackStatus::kLostInvalidInput);
  CHECK(g_status[2] == TrackStatus::kLostInvalidInput);
  CHECK(g_status[3] == TrackStatus::kLostInvalidInput);
  CHECK(std::string(TrackStatusName(TrackStatus::kLostInvalidInput)) == "lost_invalid_input");
  // Bad guesses are invalid points too.
  p.use_initial_guess = true;
  g_p1[0] = Vec2f(std::nanf(""), 0.0f);
  REQUIRE(Run(1, p).ok());
  CHECK(g_status[0] == TrackStatus::kLostInvalidInput);
  // Bad parameters and spans: a Status, outputs untouched.
  p = LucasKanadeParams();
  g_status[0] = TrackStatus::kTracked;
  g_p1[0] = Vec2f(-5.0f, -5.0f);
  auto bad = [&](const LucasKanadeParams& q) { return Run(1, q); };
  LucasKanadeParams q = p;
  q.window = 6;
  CHECK(bad(q) == Status::InvalidArgument());
  q.window = 33;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.max_level = 5;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.max_iterations = 0;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.epsilon = std::nanf("");
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.forward_backward_threshold = -1.0f;
  CHECK(bad(q) == Status::InvalidArgument());
  q = p;
  q.min_eigen_threshold = INFINITY;
  CHECK(bad(q) == Status::InvalidArgument());
  {
    rbslam::test::NoHeapScope guard;
    CHECK(g_klt.Track(g_pa, g_pb, Span<const Vec2f>(g_p0, 2), Span<Vec2f>(g_p1, 1),
                      Span<TrackStatus>(g_status, 2), Span<float>(), p) == Status::InvalidArgument());
    CHECK(g_klt.Track(g_pa, g_pb, Span<const Vec2f>(g_p0, 2), Span<Vec2f>(g_p1, 2),
                      Span<TrackStatus>(g_status, 2), Span<float>(g_err, 1), p) == Status::InvalidArgument());
    static Pyramid<kW, kH, 4> smaller, empty;
    REQUIRE(smaller.Build(g_a.view().SubView(0, 0, 100, 100)).ok());
    CHECK(g_klt.Track(g_pa, smaller, Span<const Vec2f>(g_p0, 1), Span<Vec2f>(g_p1, 1),
                      Span<TrackStatus>(g_status, 1), Span<float>(), p) == Status::InvalidArgument());
    CHECK(g_klt.Track(g_pa, empty, Span<const Vec2f>(g_p0, 1), Span<Vec2f>(g_p1, 1),
                      Span<TrackStatus>(g_status, 1), Span<float>(), p) == Status::InvalidArgument());
  }
  CHECK(g_status[0] == TrackStatus::kTracked);
  CHECK(g_p1[0] == Vec2f(-5.0f, -5.0f));
  // Empty input is fine.
  REQUIRE(Run(0, p).ok());
}

}  // namespace rbslam::vision
