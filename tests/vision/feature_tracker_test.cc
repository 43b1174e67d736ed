#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>

#include "support/alloc_guard.h"
#include "rbslam/vision/feature_tracker.h"
#include "test_images.h"

namespace rbslam::vision {
namespace {

constexpr int kW = 160;
constexpr int kH = 120;
using Tracker = FeatureTracker<60, kW, kH, 3>;
Tracker g_tracker;
Image<kW, kH> g_frame;

PinholeCamera<float> Camera() {
  RadTanDistortion<float> d;
  d.k1 = -0.08f;
  d.k2 = 0.01f;
  d.p1 = 0.001f;
  auto cam = PinholeCamera<float>::Create(150.0f, 150.0f, 79.5f, 59.5f, kW, kH, d);
  REQUIRE(cam.ok());
  return *cam;
}

FeatureTrackerParams Params() {
  FeatureTrackerParams p;
  p.target_features = 40;
  p.replenish_radius = 8.0f;
  p.detector.min_distance = 8.0f;
  p.edge_margin = 8.0f;  // half the window + 1: no clamped samples
  p.klt.window = 15;
  p.klt.max_level = 2;
  p.klt.forward_backward_threshold = 1.0f;
  return p;
}

struct Snapshot {
  std::size_t size = 0;
  std::size_t tracked = 0;
  TrackedFeature f[60];
  Vec3f b[60];
};

Snapshot Take(const IFeatureTracker& t) {
  Snapshot s;
  s.size = t.features().size();
  s.tracked = t.num_tracked();
  for (std::size_t i = 0; i < s.size; ++i) {
    s.f[i] = t.features()[i];
    s.b[i] = t.bearings()[i];
  }
  return s;
}

bool Same(const Snapshot& a, const Snapshot& b) {
  if (a.size != b.size || a.tracked != b.tracked) return false;
  for (std::size_t i = 0; i < a.size; ++i) {
    if (a.f[i].id != b.f[i].id || a.f[i].pixel != b.f[i].pixel || a.b[i] != b.b[i]) return false;
  }
  return true;
}

}  // namespace

TEST_CASE("FeatureTracker: RAM of the 320x240, 3-level, 150-feature configuration") {
  using Budget = FeatureTracker<150, 320, 240, 3>;
  MESSAGE("sizeof(FeatureTracker<150, 320, 240, 3>) = " << sizeof(Budget) << " bytes ("
          << sizeof(Pyramid<320, 240, 3>) << " per pyramid x 2, LucasKanade "
          << sizeof(LucasKanade) << ", ShiTomasiDetector<320, 2048> "
          << sizeof(ShiTomasiDetector<320, 2048>) << ")");
  CHECK(sizeof(Budget) <= 282u * 1024u);
  CHECK(sizeof(Budget) >= 2 * PyramidStorageBytes(320, 240, 3));
  // It runs: two frames of a moving texture at full size.
  static Budget big;
  static Image<320, 240> frame;
  const test::Texture tex = test::MakeTexture(41);
  auto cam = PinholeCamera<float>::Create(300.0f, 300.0f, 159.5f, 119.5f, 320, 240);
  REQUIRE(cam.ok());
  FeatureTrackerParams p;
  p.target_features = 150;
  p.klt.max_level = 2;
  REQUIRE(big.Configure(*cam, p).ok());
  test::RenderTexture(tex, frame.view());
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(big.Process(frame.view()).ok());
  }
  const std::size_t first = big.features().size();
  CHECK(first >= 100);
  test::RenderWarped(tex, test::Warp::Translation(2.0, 1.0), frame.view());
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(big.Process(frame.view()).ok());
  }
  CHECK(big.num_tracked() >= first * 9 / 10);
}

TEST_CASE("FeatureTracker: ids stay with their points, lost tracks are replaced") {
  const test::Texture tex = test::MakeTexture(42);
  const PinholeCamera<float> cam = Camera();
  REQUIRE(g_tracker.Configure(cam, Params()).ok());
  Snapshot prev;
  std::uint32_t max_id_seen = 0;
  std::size_t replaced = 0;
  const double vx = 3.0, vy = 0.75;  // px per frame: features leave on the right
  for (int k = 0; k < 12; ++k) {
    test::RenderWarped(tex, test::Warp::Translation(vx * k, vy * k), g_frame.view());
    {
      rbslam::test::NoHeapScope guard;
      REQUIRE(g_tracker.Process(g_frame.view()).ok());
    }
    const Snapshot now = Take(g_tracker);
    INFO("frame " << k);
    CHECK(g_tracker.stats().frames == static_cast<std::uint32_t>(k + 1));
    CHECK(now.size == 40);  // topped up every frame
    if (k == 0) {
      CHECK(now.tracked == 0);
      for (std::size_t i = 0; i < now.size; ++i) {
        CHECK(now.f[i].id == i);
        CHECK(now.f[i].age == 0);
      }
    } else {
      CHECK(now.tracked >= 30);
      replaced += now.size - now.tracked;
      // Tracked features: same id as a feature of the previous frame, moved by (vx, vy).
      for (std::size_t i = 0; i < now.tracked; ++i) {
        std::size_t j = 0;
        while (j < prev.size && prev.f[j].id != now.f[i].id) ++j;
        REQUIRE(j < prev.size);
        CHECK(now.f[i].age == prev.f[j].age + 1);
        const Vec2f moved = prev.f[j].pixel + Vec2f(static_cast<float>(vx), static_cast<float>(vy));
        CHECK((now.f[i].pixel - moved).norm() < 0.1f);
        CHECK((g_tracker.previous_bearings()[i] - prev.b[j]).norm() == 0.0f);
      }
      // New features: fresh, increasing ids, away from live tracks and the edge.
      for (std::size_t i = now.tracked; i < now.size; ++i) {
        CHECK(now.f[i].id > max_id_seen);
        CHECK(now.f[i].age == 0);
        if (i > now.tracked) CHECK(now.f[i].id == now.f[i - 1].id + 1);
        for (std::size_t j = 0; j < now.tracked; ++j) {
          CHECK((now.f[i].pixel - now.f[j].pixel).norm() >= 8.0f);
        }
      }
    }
    // Bearings: unit, and they project back to the pixels (distortion round trip).
    for (std::size_t i = 0; i < now.size; ++i) {
      CHECK(now.f[i].pixel.x() >= 8.0f);
      CHECK(now.f[i].pixel.y() >= 8.0f);
      CHECK(now.f[i].pixel.x() <= 159.0f - 8.0f);
      CHECK(now.f[i].pixel.y() <= 119.0f - 8.0f);
      CHECK(std::fabs(now.b[i].norm() - 1.0f) < 1e-5f);
      Vec2f px(-1.0f, -1.0f);
      REQUIRE(cam.Project(now.b[i], &px));
      CHECK((px - now.f[i].pixel).norm() < 1e-2f);
      if (now.f[i].id > max_id_seen) max_id_seen = now.f[i].id;
    }
    CHECK(g_tracker.bearings().size() == now.size);
    CHECK(g_tracker.previous_bearings().size() == now.tracked);
    prev = now;
  }
  CHECK(replaced >= 10);  // the motion pushed tracks out on the right and bottom
  CHECK(g_tracker.next_id() == max_id_seen + 1);
}

TEST_CASE("FeatureTracker: an occluded half is lost, then replenished") {
  const test::Texture tex = test::MakeTexture(43);
  REQUIRE(g_tracker.Configure(Camera(), Params()).ok());
  test::RenderTexture(tex, g_frame.view());
  REQUIRE(g_tracker.Process(g_frame.view()).ok());
  std::size_t left = 0;
  for (const TrackedFeature& f : g_tracker.features()) left += f.pixel.x() < 70.0f;
  REQUIRE(left >= 10);
  // The left half covered by a flat board.
  test::RenderWarped(tex, test::Warp::Translation(0.5, 0.5), g_frame.view());
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < 80; ++x) g_frame.view().at(x, y) = 128;
  }
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_tracker.Process(g_frame.view()).ok());
  }
  const FrameStats st = g_tracker.stats();
  CHECK(st.tracked + left <= 40 + 2);  // the covered tracks are gone
  CHECK(st.lost_forward_backward + st.lost_small_eigenvalue + st.lost_other + st.lost_out_of_image >= left - 2);
  for (std::size_t i = 0; i < g_tracker.num_tracked(); ++i) {
    CHECK(g_tracker.features()[i].pixel.x() > 70.0f);
  }
  // Nothing to detect on the flat half: the new ones are on the right.
  for (std::size_t i = g_tracker.num_tracked(); i < g_tracker.features().size(); ++i) {
    CHECK(g_tracker.features()[i].pixel.x() >= 78.0f);
  }
  // Topped up again from the visible half.
  CHECK(g_tracker.features().size() == 40);
  CHECK(st.detected + 2 >= left);
}

TEST_CASE("FeatureTracker: min_features defers detection until enough tracks are lost") {
  const test::Texture tex = test::MakeTexture(45);
  FeatureTrackerParams p = Params();
  p.min_features = 20;
  REQUIRE(g_tracker.Configure(Camera(), p).ok());
  test::RenderTexture(tex, g_frame.view());
  REQUIRE(g_tracker.Process(g_frame.view()).ok());
  REQUIRE(g_tracker.features().size() == 40);
  // 9 px to the right: the features near the right edge go, nothing new is detected.
  test::RenderWarped(tex, test::Warp::Translation(9.0, 0.0), g_frame.view());
  {
    rbslam::test::NoHeapScope guard;
    REQUIRE(g_tracker.Process(g_frame.view()).ok());
  }
  CHECK(g_tracker.num_tracked() < 40);
  CHECK(g_tracker.num_tracked() >= 20);
  CHECK(g_tracker.stats().detected == 0);
  CHECK(g_tracker.features().size() == g_tracker.num_tracked());
  // Most of the frame covered: fewer than 20 survive, so it tops up to 40 again.
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < 120; ++x) g_frame.view().at(x, y) = 90;
  }
  REQUIRE(g_tracker.Process(g_frame.view()).ok());
  CHECK(g_tracker.num_tracked() < 20);
  CHECK(g_tracker.stats().detected > 0);
  // Validation: min_features above the target is rejected.
  p.min_features = 41;
  CHECK(g_tracker.Configure(Camera(), p) == Status::InvalidArgument());
}

TEST_CASE("FeatureTracker: bad input gives a Status and leaves the state unchanged") {
  static Tracker fresh;
  static std::uint8_t big[200 * 130] = {};
  rbslam::test::NoHeapScope guard;
  CHECK(fresh.Process(g_frame.view()) == Status::FailedPrecondition());
  FeatureTrackerParams bad = Params();
  bad.target_features = 61;
  CHECK(fresh.Configure(Camera(), bad) == Status::InvalidArgument());
  bad = Params();
  bad.klt.window = 4;
  CHECK(fresh.Configure(Camera(), bad) == Status::InvalidArgument());
  bad = Params();
  bad.replenish_radius = std::nanf("");
  CHECK(fresh.Configure(Camera(), bad) == Status::InvalidArgument());
  bad = Params();
  bad.edge_margin = -1.0f;
  CHECK(fresh.Configure(Camera(), bad) == Status::InvalidArgument());
  CHECK(fresh.Process(g_frame.view()) == Status::FailedPrecondition());

  const test::Texture tex = test::MakeTexture(44);
  REQUIRE(g_tracker.Configure(Camera(), Params()).ok());
  test::RenderTexture(tex, g_frame.view());
  REQUIRE(g_tracker.Process(g_frame.view()).ok());
  test::RenderWarped(tex, test::Warp::Translation(1.0, 0.0), g_frame.view());
  REQUIRE(g_tracker.Process(g_frame.view()).ok());
  const Snapshot before = Take(g_tracker);
  const std::uint32_t next_id = g_tracker.next_id();
  REQUIRE(before.tracked > 0);
  CHECK(g_tracker.Process(ConstGreyView()) == Status::InvalidArgument());
  CHECK(g_tracker.Process(ConstGreyView(big, 200, 120)) == Status::OutOfRange());
  CHECK(g_tracker.Process(ConstGreyView(big, 160, 130)) == Status::OutOfRange());
  CHECK(g_tracker.Process(ConstGreyView(big, 7, 100)) == Status::InvalidArgument());
  CHECK(g_tracker.Process(g_frame.view().SubView(0, 0, 100, 100)) == Status::InvalidArgument());
  CHECK(Same(before, Take(g_tracker)));
  CHECK(g_tracker.next_id() == next_id);
  // The next good frame continues the same tracks.
  test::RenderWarped(tex, test::Warp::Translation(2.0, 0.0), g_frame.view());
  REQUIRE(g_tracker.Process(g_frame.view()).ok());
  CHECK(g_tracker.num_tracked() >= before.size - 3);
  CHECK(g_tracker.features()[0].id == before.f[0].id);
  // Reset drops everything; ids keep increasing; a new size is then accepted.
  g_tracker.Reset();
  CHECK(g_tracker.features().empty());
  REQUIRE(g_tracker.Process(g_frame.view().SubView(0, 0, 100, 100)).ok());
  CHECK(g_tracker.num_tracked() == 0);
  REQUIRE(!g_tracker.features().empty());
  CHECK(g_tracker.features()[0].id >= next_id);
}

}  // namespace rbslam::vision
