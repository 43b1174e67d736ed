// Tests of the exhaustive pose-space search (lib/rbslam/mono/pose_search.h and its stages).
// Scenes: tests/mono/synthetic_scene.h with a wide-parallax setting (depth 2-5 m, baseline
// 0.5-1 m) for "exact recovery" (see the report: the vote needs parallax >> the grid step).
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "mono/synthetic_scene.h"
#include "rbslam/base/static_vector.h"
#include "rbslam/mono/pose_search.h"
#include "rbslam/mono/pose_search_internal.h"
#include "support/alloc_guard.h"

namespace rbslam::mono {
namespace {

using test::NoHeapScope;

#if defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL
constexpr float kWideDeg = 3.0f;  // the full ±10° grid does not fit the bare-metal score array
#else
constexpr float kWideDeg = 10.0f;
#endif

PoseSearch<64, 16> g_search;  // ~90 KB: static storage
PoseSearch<16, 4> g_small;    // another capacity sharing the same core code
test::SyntheticScene g_scene;

test::SyntheticSceneConfig WideParallax() {
  test::SyntheticSceneConfig c;
  c.min_depth_m = 2.0f;
  c.max_depth_m = 5.0f;
  c.min_baseline_m = 0.5f;
  c.max_baseline_m = 1.0f;
  c.max_angle_deg = kWideDeg > 8.5f ? 8.0f : kWideDeg - 0.5f;  // inside the ±kWideDeg grid
  return c;
}

float AngleDeg(const So3f& a, const So3f& b) {
  return test::SceneRadToDeg((a.Inverse() * b).Log().norm());
}

/// Region of half-range `half_deg` whose centre is the truth offset by `offset_deg` per axis.
RotationSearchRegion RegionAround(const Vec3f& rpy, float half_deg, const Vec3f& offset_deg) {
  RotationSearchRegion r = RotationSearchRegion::Identity(half_deg, 1.0f);
  const Vec3f c = rpy - DegToRad(1.0f) * offset_deg;
  r.center = So3f::FromRollPitchYaw(c.x(), c.y(), c.z());
  return r;
}

bool AnyCandidateWithin(const PoseSearch<64, 16>& s, const So3f& truth, float deg) {
  for (const RotationCandidate& c : s.candidates()) {
    if (test::RotationWithin(c.camera1_R_camera2, truth, deg)) return true;
  }
  return false;
}

TEST_CASE("TranslationVotes: sign-free bins, bin centres, one peak for coplanar normals") {
  static TranslationVotes votes;
  REQUIRE(votes.ConfigureBinWidth(DegToRad(2.0f)).ok());
  CHECK(votes.side() == 45);
  CHECK(votes.ConfigureSide(3) == Status::InvalidArgument());
  CHECK(votes.ConfigureBinWidth(0.0f) == Status::InvalidArgument());
  Pcg32 rng(3);
  for (int k = 0; k < 200; ++k) {
    const Vec3f t = test::RandomUnitVector(&rng);
    const std::uint16_t bin = votes.BinOf(t);
    CHECK(bin == votes.BinOf(-t));
    CHECK(bin == votes.BinOf(3.0f * t));
    CHECK(bin < votes.skip_bin());
    const Vec3f c = votes.BinDirection(bin);
    // Within a bin diagonal (about √2 · 2°, plus the warp's error) of ±t.
    CHECK(test::SceneRadToDeg(std::acos(std::fmin(std::fabs(c.dot(t)), 1.0f))) < 3.2f);
  }
  // 20 normals all ⟂ t: every pair votes t's bin; a second vote gives the same (table cleared).
  const Vec3f t = Vec3f(0.3f, -0.5f, 0.8f).normalized();
  static float x[20 + kVotePad], y[20 + kVotePad], z[20 + kVotePad],
      sq[20 + kVotePad];  // zero-initialised padding
  static std::int32_t zero[20 + kVotePad];
  static std::uint16_t bins[190 + kVotePad];
  for (int i = 0; i < 20; ++i) {
    const Vec3f n = t.cross(test::RandomUnitVector(&rng)) * (0.1f + 0.01f * static_cast<float>(i));
    x[i] = n.x();
    y[i] = n.y();
    z[i] = n.z();
    sq[i] = n.squaredNorm();
    zero[i] = 0;
  }
  NormalSet set{x, y, z, sq, zero, 20, 0.0f};
  VotePeak a;
  VotePeak b;
  {
    NoHeapScope guard;
    a = votes.VotePairs(set, bins);
    b = votes.VotePairs(set, bins);
  }
  CHECK(test::AllocationsWhileArmed() == 0);
  CHECK(a.count >= 185);  // 190 pairs, a few may straddle a bin edge from rounding
  CHECK(a.bin == votes.BinOf(t));
  CHECK(b.count == a.count);
  CHECK(b.bin == a.bin);
  // Flagged points ("explained by R alone") and parallel normals are skipped.
  zero[0] = 1;
  set.parallel_sin_sq = 2.0f;  // every pair is "parallel"
  const VotePeak c = votes.VotePairs(set, bins);
  CHECK(c.count == 0);
}

TEST_CASE("TranslationVotes: the dispatched vote kernel gives the portable kernel's bins") {
  // On x86-64 hosts with AVX-512 this checks the hand-written 512-bit kernel (else AVX2 or the
  // portable code against itself): same bins bit for bit, skip bins included.
  static TranslationVotes votes;
  MESSAGE("vote kernel on this CPU: " << doctest::String(internal::PairBinsIsa()));
  constexpr int kMax = 64;
  static float x[kMax + kVotePad], y[kMax + kVotePad], z[kMax + kVotePad], sq[kMax + kVotePad];
  static std::int32_t zero[kMax + kVotePad];
  static std::uint16_t got[kMax * (kMax - 1) / 2 + kVotePad];
  static std::uint16_t want[kMax * (kMax - 1) / 2 + kVotePad];
  Pcg32 rng(11);
  const int counts[] = {5, 16, 17, 50, 64};
  const std::int32_t sides[] = {4, 45, 64};
  std::int64_t pairs_checked = 0;
  std::int64_t skipped = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = counts[trial % 5];
    REQUIRE(votes.ConfigureSide(sides[trial % 3]).ok());
    const Vec3f t = test::RandomUnitVector(&rng);
    for (int i = 0; i < kMax + kVotePad; ++i) {
      x[i] = y[i] = z[i] = sq[i] = 0.0f;
      zero[i] = 1;
    }
    for (int i = 0; i < n; ++i) {
      // Half the normals ⟂ t (one shared peak), some repeated (parallel pairs), some on a
      // cube-face diagonal (|x| = |y| = |z| ties), a few flagged "explained by R alone".
      Vec3f v = test::RandomUnitVector(&rng);
      if (i % 2 == 0) v = t.cross(v);
      if (i % 7 == 3) v = Vec3f(x[i - 1], y[i - 1], z[i - 1]) * 2.0f;
      if (i % 11 == 5) v = Vec3f(0.5f, -0.5f, 0.5f);
      // Axis and face-diagonal normals: their pairs give exact |t_x| = |t_y| or |t_y| = |t_z|
      // ties, where the kernels' face choice must agree.
      if (i % 11 == 8) v = Vec3f::Unit(i % 3);
      if (i % 11 == 9) v = (i % 2 == 0) ? Vec3f(0.0f, 0.5f, 0.5f) : Vec3f(0.5f, 0.5f, 0.0f);
      x[i] = v.x();
      y[i] = v.y();
      z[i] = v.z();
      sq[i] = v.squaredNorm();
      zero[i] = (i % 13 == 6) ? 1 : 0;
    }
    const NormalSet set{x, y, z, sq, zero, n, Square(std::sin(DegToRad(3.0f)))};
    const std::int32_t pairs = internal::PairBinsPortable(set, votes.side(), want);
    REQUIRE(pairs == n * (n - 1) / 2);
    const VotePeak peak = votes.VotePairs(set, got);
    std::int32_t peak_count = 0;
    for (std::int32_t k = 0; k < pairs; ++k) {
      CHECK(got[k] == want[k]);
      if (want[k] == peak.bin) ++peak_count;
      if (want[k] >= votes.skip_bin()) ++skipped;
    }
    CHECK(peak_count == peak.count);
    pairs_checked += pairs;
  }
  CHECK(pairs_checked > 20000);
  CHECK(skipped > 500);  // the skip paths ran
}

TEST_CASE("Coarse-to-fine NMS: LatticeNms equals SparseNms on a lattice; radius 0 is top-K") {
  using Scored = PoseSearchCore::Scored;
  // Level-0 lists built as SearchCoarseToFine builds them (offsets in half steps, the outer
  // node of each axis clamped to the region), for several levels and uneven half counts
  // (0 included); scores 0..5 so that ties are frequent.
  static Scored cells[PoseSearchCore::kMaxSparseCells];
  static Scored lattice_best[64];
  static Scored sparse_best[64];
  Pcg32 rng(21);
  int lists = 0;
  int clamped_lists = 0;
  for (int trial = 0; trial < 120; ++trial) {
    const std::int32_t levels = 2 + trial % 3;
    const std::int32_t top = 1 << (levels - 1);
    std::int32_t half[3];
    std::int32_t dims[3];
    for (int k = 0; k < 3; ++k) {
      half[k] = static_cast<std::int32_t>(rng.NextU32() % 12u);
      dims[k] = 2 * ((half[k] + top / 2 - 1) / top) + 1;
    }
    if (dims[0] * dims[1] * dims[2] > static_cast<std::int32_t>(PoseSearchCore::kMaxSparseCells)) {
      continue;
    }
    int n = 0;
    bool clamped = false;
    for (std::int32_t a = 0; a < dims[0]; ++a) {
      for (std::int32_t b = 0; b < dims[1]; ++b) {
        for (std::int32_t c = 0; c < dims[2]; ++c) {
          const std::int32_t idx[3] = {a, b, c};
          Scored& cell = cells[n++];
          for (int k = 0; k < 3; ++k) {
            const std::int32_t v = (idx[k] - dims[k] / 2) * top * 2;
            const std::int32_t h = half[k] * 2;
            clamped = clamped || v > h || v < -h;
            cell.offset[k] = static_cast<std::int16_t>(std::min(std::max(v, -h), h));
          }
          cell.score = static_cast<std::uint16_t>(rng.NextU32() % 6u);
        }
      }
    }
    ++lists;
    if (clamped) ++clamped_lists;
    for (std::size_t cap : {std::size_t{4}, std::size_t{64}}) {
      std::size_t n_lattice = 0;
      std::size_t n_sparse = 0;
      const float threshold = trial % 2 == 0 ? 0.0f : 2.5f;
      internal::LatticeNms(cells, dims, threshold, lattice_best, &n_lattice, cap);
      internal::SparseNms(cells, static_cast<std::size_t>(n), top * 2, threshold, sparse_best,
                          &n_sparse, cap);
      REQUIRE(n_lattice == n_sparse);
      for (std::size_t k = 0; k < n_lattice; ++k) {
        CHECK(lattice_best[k].score == sparse_best[k].score);
        for (int axis = 0; axis < 3; ++axis) {
          CHECK(lattice_best[k].offset[axis] == sparse_best[k].offset[axis]);
        }
      }
      // Radius 0 (distinct cells): the `cap` best cells above the threshold by score, ties in
      // list order, i.e. a stable sort.
      internal::SparseNms(cells, static_cast<std::size_t>(n), 0, threshold, sparse_best,
                          &n_sparse, cap);
      std::size_t want = 0;
      for (std::int32_t score = 5; score >= 0; --score) {
        for (int i = 0; i < n && want < cap; ++i) {
          if (cells[i].score != score || !(static_cast<float>(score) > threshold)) continue;
          REQUIRE(want < n_sparse);
          CHECK(sparse_best[want].offset[0] == cells[i].offset[0]);
          CHECK(sparse_best[want].offset[1] == cells[i].offset[1]);
          CHECK(sparse_best[want].offset[2] == cells[i].offset[2]);
          ++want;
        }
      }
      CHECK(want == n_sparse);
    }
  }
  CHECK(lists > 100);
  CHECK(clamped_lists > 20);  // the clamped outer nodes were exercised
}

TEST_CASE("RotationGrid and search regions") {
  auto g = RotationGrid::Make(RotationSearchRegion::Identity(), kMaxRotationCells * 4u);
  REQUIRE(g.ok());
  CHECK(g->size() == 9261u);
  CHECK(g->half_count[0] == 10);
  RotationSearchRegion bad = RotationSearchRegion::Identity();
  bad.step_rad = 0.0f;
  CHECK(RotationGrid::Make(bad, 100000u).status() == Status::InvalidArgument());
  bad = RotationSearchRegion::Identity();
  bad.half_range_rad.x() = std::numeric_limits<float>::quiet_NaN();
  CHECK(RotationGrid::Make(bad, 100000u).status() == Status::InvalidArgument());
  CHECK(RotationGrid::Make(RotationSearchRegion::Identity(), 9260u).status() ==
        Status::OutOfRange());
  // Gyro prior: centre Exp(ω dt), half-range n σ dt + bias dt, at least one step.
  const Vec3f rate(0.5f, -0.2f, 0.1f);
  const RotationSearchRegion gyro = RotationSearchRegion::FromGyro(rate, 0.1f, 0.1f, 0.01f);
  CHECK(AngleDeg(gyro.center, So3f::Exp(0.1f * rate)) < 1e-4f);
  CHECK(gyro.half_range_rad.x() == doctest::Approx(3.0f * 0.1f * 0.1f + 0.01f * 0.1f));
  const RotationSearchRegion tight = RotationSearchRegion::FromGyro(rate, 0.01f, 0.001f);
  CHECK(tight.half_range_rad.x() == doctest::Approx(DegToRad(1.0f)));
  auto tg = RotationGrid::Make(tight, kMaxRotationCells);
  REQUIRE(tg.ok());
  CHECK(tg->size() == 27u);
  const RotationSearchRegion cv = RotationSearchRegion::ConstantVelocity(gyro.center);
  CHECK(AngleDeg(cv.center, gyro.center) < 1e-4f);
}

TEST_CASE("RotationGrid::Make: a tiny step is OutOfRange, checked before conversion") {
  test::NoHeapScope guard;
  // rbslam_two_view --step-deg 1e-9: ~1.7e10 half-steps per axis (beyond int32).
  CHECK(RotationGrid::Make(RotationSearchRegion::Identity(10.0f, 1e-9f), kMaxRotationCells)
            .status() == Status::OutOfRange());
  CHECK(RotationGrid::Make(RotationSearchRegion::Identity(10.0f, 1e-5f), kMaxRotationCells)
            .status() == Status::OutOfRange());
  // Largest capacity: 20001 cells per axis fit a uint32, their cube does not (no wrap-around).
  CHECK(RotationGrid::Make(RotationSearchRegion::Identity(10.0f, 1e-3f), 0xFFFFFFFFu).status() ==
        Status::OutOfRange());
  CHECK(RotationGrid::Make(RotationSearchRegion::Identity(90.0f, 1e-30f), 0xFFFFFFFFu).status() ==
        Status::OutOfRange());
  // One axis long, two flat: 2001 cells, exactly at capacity, then one under.
  RotationSearchRegion line = RotationSearchRegion::Identity(1.0f, 1e-3f);
  line.half_range_rad.y() = 0.0f;
  line.half_range_rad.z() = 0.0f;
  auto g = RotationGrid::Make(line, 2001u);
  REQUIRE(g.ok());
  CHECK(g->size() == 2001u);
  CHECK(RotationGrid::Make(line, 2000u).status() == Status::OutOfRange());
}

TEST_CASE("PoseSearch: exact recovery of random noise-free poses, sign of t, covariance") {
  Pcg32 rng(2024);
  const test::SyntheticSceneConfig config = WideParallax();
  const PoseSearchConfig search_config;
  static StaticVector<MotionHypothesis, 16> out;
  for (int trial = 0; trial < 6; ++trial) {
    CAPTURE(trial);
    REQUIRE(test::MakeSyntheticScene(config, &rng, &g_scene));
    // A region around the truth (random sub-step offset) keeps the suite fast; one trial uses
    // the paper's full ±10° grid around identity.
    RotationSearchRegion region = RotationSearchRegion::Identity(kWideDeg);
    if (trial > 0) {
      const Vec3f off(rng.Uniform(-2.5f, 2.5f), rng.Uniform(-2.5f, 2.5f), rng.Uniform(-2.5f, 2.5f));
      region = RegionAround(g_scene.roll_pitch_yaw, 3.0f, off);
    }
    Status s;
    {
      NoHeapScope guard;
      s = g_search.Search(g_scene.bearings1(), g_scene.bearings2(), region, search_config, &out);
    }
    CHECK(test::AllocationsWhileArmed() == 0);
    REQUIRE(s.ok());
    REQUIRE(out.size() >= 1);
    // Step 3: some grid rotation within one grid step (1°) of the truth on every axis.
    // Step 3: with the default NMS (radius 1) the winning cell can be the neighbour of the
    // nearest one (the score ridge of the rotation-translation ambiguity): within 1.5 steps.
    CHECK(AnyCandidateWithin(g_search, g_scene.camera1_R_camera2, 1.5f));
    const MotionHypothesis& h = out[0];
    CHECK((h.flags & kHypothesisRefined) != 0);
    CHECK((h.flags & kHypothesisDegenerate) == 0);
    CHECK((h.flags & kHypothesisCheiralityFailed) == 0);
    CHECK(AngleDeg(h.camera1_R_camera2, g_scene.camera1_R_camera2) < 0.05f);
    // Translation direction, with the sign fixed by cheirality.
    CHECK(h.camera1_t_camera2.norm() == doctest::Approx(1.0f).epsilon(1e-4));
    CHECK(h.camera1_t_camera2.dot(g_scene.camera1_t_camera2) > std::cos(DegToRad(0.2f)));
    CHECK(h.inlier_count == 50);
    CHECK(h.inlier_mask == ~std::uint64_t{0} >> 14);
    CHECK(h.rms_error < 1e-4f);
    // Covariance: symmetric positive definite.
    CHECK((h.covariance - h.covariance.transpose()).cwiseAbs().maxCoeff() < 1e-12f);
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<float, 5, 5>> eig(h.covariance);
    CHECK(eig.eigenvalues().minCoeff() > 0.0f);
    // Without NMS every cell above h1·max is a candidate: one is within one grid step.
    PoseSearchConfig no_nms;
    no_nms.nms_radius_cells = 0;
    {
      NoHeapScope guard;
      s = g_search.Search(g_scene.bearings1(), g_scene.bearings2(), region, no_nms, &out);
    }
    REQUIRE(s.ok());
    CHECK(AnyCandidateWithin(g_search, g_scene.camera1_R_camera2, 1.0f));
  }
}

TEST_CASE("PoseSearch: noisy scene with outliers finds the pose and marks the outliers") {
  Pcg32 rng(77);
  test::SyntheticSceneConfig config = WideParallax();
  config.noise_px = 0.5f;
  config.outlier_fraction = 0.3f;
  static StaticVector<MotionHypothesis, 16> out;
  REQUIRE(test::MakeSyntheticScene(config, &rng, &g_scene));
  const RotationSearchRegion region = RegionAround(g_scene.roll_pitch_yaw, 3.0f, Vec3f(1.3f, -0.4f, 2.2f));
  {
    NoHeapScope guard;
    REQUIRE(g_search.Search(g_scene.bearings1(), g_scene.bearings2(), region, PoseSearchConfig(), &out).ok());
  }
  CHECK(test::AllocationsWhileArmed() == 0);
  REQUIRE(out.size() >= 1);
  const MotionHypothesis& h = out[0];
  CHECK(test::RotationWithin(h.camera1_R_camera2, g_scene.camera1_R_camera2, 0.5f));
  CHECK(h.camera1_t_camera2.dot(g_scene.camera1_t_camera2) > std::cos(DegToRad(5.0f)));
  std::size_t wrong = 0;
  for (std::size_t i = 0; i < g_scene.size; ++i) {
    const bool marked = (h.inlier_mask >> i) & 1u;
    wrong += marked != g_scene.inlier[i] ? 1u : 0u;
  }
  CHECK(wrong <= 3);  // an outlier can fall on its epipolar line by chance
  CHECK(h.rms_error < 0.004f);
}

TEST_CASE("PoseSearch: truth half a grid step off on every axis, with noise and outliers") {
  // The worst case of the grid: every angle of the truth lies midway between two grid values,
  // so the nearest cell is 0.5° off on each axis and every pair's vote moves with it. The
  // 2° translation bins must still give a cell within 1° a peak above h1 × the maximum that
  // survives NMS, and the refined best hypothesis must stay within 1°.
  static StaticVector<MotionHypothesis, 16> out;
  test::SyntheticSceneConfig config = WideParallax();
  config.fixed_motion = true;
  config.noise_px = 0.5f;
  config.outlier_fraction = 0.2f;
  const Vec3f t_dirs[3] = {Vec3f(0.7f, -0.2f, 0.3f), Vec3f(-0.1f, 0.2f, 0.8f),
                           Vec3f(0.2f, 0.6f, -0.4f)};
  for (int trial = 0; trial < 3; ++trial) {
    CAPTURE(trial);
    config.fixed_roll_pitch_yaw = DegToRad(1.0f) * Vec3f(1.5f - static_cast<float>(trial),
                                                         -0.5f + static_cast<float>(trial),
                                                         0.5f);
    config.fixed_translation_m = t_dirs[trial];
    Pcg32 rng(static_cast<std::uint64_t>(900 + trial));
    REQUIRE(test::MakeSyntheticScene(config, &rng, &g_scene));
    Status s;
    {
      NoHeapScope guard;
      s = g_search.Search(g_scene.bearings1(), g_scene.bearings2(),
                          RotationSearchRegion::Identity(3.0f), PoseSearchConfig(), &out);
    }
    CHECK(test::AllocationsWhileArmed() == 0);
    REQUIRE(s.ok());
    REQUIRE(out.size() >= 1);
    // Non-maximum suppression keeps the strongest of neighbouring cells, which can be the
    // neighbour one step beyond the truth's nearest cell (seen on armhf: 1.5° on one axis).
    CHECK(AnyCandidateWithin(g_search, g_scene.camera1_R_camera2, 1.5f));
    // With σ = 0.5 px the refined rotation of these scenes is 0.01-1.2° off (roll and pitch
    // trade against t); the last ulp of libm's sin/cos differs between targets and moves it.
    CHECK(test::RotationWithin(out[0].camera1_R_camera2, g_scene.camera1_R_camera2, 1.5f));
    CHECK(out[0].camera1_t_camera2.dot(g_scene.camera1_t_camera2) > std::cos(DegToRad(5.0f)));
    CHECK(out[0].inlier_count >= 35);  // 40 inliers; an outlier may fall on its line
  }
}

TEST_CASE("PoseSearch: rotation at the edge of the grid, and a gyro-prior centre") {
  static StaticVector<MotionHypothesis, 4> out;
  test::SyntheticSceneConfig config = WideParallax();
  config.fixed_motion = true;
  config.fixed_roll_pitch_yaw = DegToRad(1.0f) * Vec3f(3.0f, -3.0f, 3.0f);
  config.fixed_translation_m = Vec3f(0.6f, -0.2f, 0.3f);
  Pcg32 rng(5);
  REQUIRE(test::MakeSyntheticScene(config, &rng, &g_scene));
  {
    // Truth exactly on the corner of a ±3° grid around identity.
    NoHeapScope guard;
    REQUIRE(g_search.Search(g_scene.bearings1(), g_scene.bearings2(),
                            RotationSearchRegion::Identity(3.0f), PoseSearchConfig(), &out).ok());
  }
  CHECK(test::AllocationsWhileArmed() == 0);
  REQUIRE(out.size() >= 1);
  CHECK(AnyCandidateWithin(g_search, g_scene.camera1_R_camera2, 1.0f));
  CHECK(AngleDeg(out[0].camera1_R_camera2, g_scene.camera1_R_camera2) < 0.05f);
  CHECK((out[0].flags & kHypothesisAtRegionEdge) != 0);

  // Gyro: the rate that integrates to the truth, plus a small error; 1 mrad/s noise over
  // 0.1 s gives a ±1° (3 x 3 x 3) search instead of 21³.
  const Vec3f rate = g_scene.camera1_R_camera2.Log() / 0.1f + Vec3f(0.02f, -0.03f, 0.01f);
  const RotationSearchRegion gyro = RotationSearchRegion::FromGyro(rate, 0.1f, 0.001f);
  {
    NoHeapScope guard;
    REQUIRE(g_search.Search(g_scene.bearings1(), g_scene.bearings2(), gyro, PoseSearchConfig(), &out).ok());
  }
  CHECK(test::AllocationsWhileArmed() == 0);
  CHECK(g_search.rotations_scored() == 27u);
  REQUIRE(out.size() >= 1);
  CHECK(AngleDeg(out[0].camera1_R_camera2, g_scene.camera1_R_camera2) < 0.05f);
  CHECK(out[0].camera1_t_camera2.dot(g_scene.camera1_t_camera2) > 0.999f);
}

TEST_CASE("PoseSearch: cheirality fixes the sign of t for forward and backward motion") {
  static StaticVector<MotionHypothesis, 4> out;
  const Vec3f translations[] = {Vec3f(0.0f, 0.0f, 0.8f), Vec3f(0.0f, 0.0f, -0.8f),
                                Vec3f(-0.7f, 0.1f, 0.0f), Vec3f(0.5f, 0.5f, -0.2f)};
  for (const Vec3f& t : translations) {
    CAPTURE(t.transpose());
    test::SyntheticSceneConfig config = WideParallax();
    config.fixed_motion = true;
    config.fixed_roll_pitch_yaw = DegToRad(1.0f) * Vec3f(-2.3f, 1.6f, 0.7f);
    config.fixed_translation_m = t;
    Pcg32 rng(9);
    REQUIRE(test::MakeSyntheticScene(config, &rng, &g_scene));
    REQUIRE(g_search.Search(g_scene.bearings1(), g_scene.bearings2(),
                            RegionAround(g_scene.roll_pitch_yaw, 2.0f, Vec3f(0.4f, -0.3f, 0.2f)),
                            PoseSearchConfig(), &out).ok());
    REQUIRE(out.size() >= 1);
    CHECK(out[0].camera1_t_camera2.dot(t.normalized()) > 0.999f);
    CHECK((out[0].flags & kHypothesisCheiralityFailed) == 0);
  }
}

TEST_CASE("PoseSearch: zero baseline is flagged degenerate with the rotation recovered") {
  static StaticVector<MotionHypothesis, 16> out;
  test::SyntheticSceneConfig config;
  config.fixed_motion = true;
  config.fixed_roll_pitch_yaw = DegToRad(1.0f) * Vec3f(2.4f, -1.2f, 0.6f);
  config.fixed_translation_m = Vec3f::Zero();
  Pcg32 rng(13);
  REQUIRE(test::MakeSyntheticScene(config, &rng, &g_scene));
  {
    NoHeapScope guard;
    REQUIRE(g_search.Search(g_scene.bearings1(), g_scene.bearings2(),
                            RotationSearchRegion::Identity(3.0f), PoseSearchConfig(), &out).ok());
  }
  CHECK(test::AllocationsWhileArmed() == 0);
  REQUIRE(out.size() >= 1);
  const MotionHypothesis& h = out[0];
  CHECK((h.flags & kHypothesisDegenerate) != 0);
  CHECK(h.camera1_t_camera2 == Vec3f::Zero());  // no random t
  CHECK(AngleDeg(h.camera1_R_camera2, g_scene.camera1_R_camera2) < 0.05f);
  CHECK(h.covariance(3, 3) == kUndefinedDirectionVariance);
  CHECK(h.inlier_count >= 45);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<float, 5, 5>> eig(h.covariance);
  CHECK(eig.eigenvalues().minCoeff() > 0.0f);
}

/// Leaves one sentinel hypothesis (score 4242) in `out`, to check that failures write nothing.
void PutSentinel(IVector<MotionHypothesis>* out) {
  MotionHypothesis sentinel;
  sentinel.score = 4242;
  out->clear();
  REQUIRE(out->push_back(sentinel).ok());
}

/// A failed call allocated nothing, returned `want` and left the sentinel alone.
void CheckFailedUntouched(Status got, Status want, const IVector<MotionHypothesis>& out) {
  CHECK(test::AllocationsWhileArmed() == 0);
  CHECK(got == want);
  CHECK(out.size() == 1);
  CHECK(out[0].score == 4242);
}

TEST_CASE("PoseSearch: bad input returns a Status and writes nothing") {
  static StaticVector<MotionHypothesis, 16> out;
  static Vec3f a[70];
  static Vec3f b[70];
  Pcg32 rng(1);
  REQUIRE(test::MakeSyntheticScene(WideParallax(), &rng, &g_scene));
  for (int i = 0; i < 70; ++i) {
    a[i] = g_scene.q1[static_cast<std::size_t>(i % 50)];
    b[i] = g_scene.q2[static_cast<std::size_t>(i % 50)];
  }
  // A first successful search, so that we can check its results survive the failures.
  const RotationSearchRegion region = RegionAround(g_scene.roll_pitch_yaw, 1.0f, Vec3f::Zero());
  REQUIRE(g_search.Search(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 50), region,
                          PoseSearchConfig(), &out).ok());
  const std::size_t n_candidates = g_search.candidates().size();
  const std::uint16_t first_score = g_search.candidates()[0].score;
  PutSentinel(&out);

  auto expect = [&](Span<const Vec3f> q1, Span<const Vec3f> q2, const RotationSearchRegion& r,
                    const PoseSearchConfig& c, Status want) {
    Status s;
    {
      NoHeapScope guard;
      s = g_search.Search(q1, q2, r, c, &out);
    }
    CheckFailedUntouched(s, want, out);
    CHECK(g_search.candidates().size() == n_candidates);
    CHECK(g_search.candidates()[0].score == first_score);
  };
  const PoseSearchConfig ok_config;
  expect(Span<const Vec3f>(a, 4), Span<const Vec3f>(b, 4), region, ok_config,
         Status::InvalidArgument());                                           // fewer than 5
  expect(Span<const Vec3f>(a, 65), Span<const Vec3f>(b, 65), region, ok_config,
         Status::OutOfRange());                                                // over capacity
  expect(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 49), region, ok_config,
         Status::InvalidArgument());                                           // sizes differ
  a[7] = Vec3f(std::numeric_limits<float>::quiet_NaN(), 0.0f, 1.0f);
  expect(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 50), region, ok_config,
         Status::InvalidArgument());                                           // NaN
  a[7] = Vec3f(0.0f, std::numeric_limits<float>::infinity(), 1.0f);
  expect(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 50), region, ok_config,
         Status::InvalidArgument());                                           // inf
  a[7] = g_scene.q1[7];
  b[9] = Vec3f::Zero();
  expect(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 50), region, ok_config,
         Status::InvalidArgument());                                           // zero length
  b[9] = g_scene.q2[9];
  PoseSearchConfig bad_config;
  bad_config.h1 = 0.0f;
  expect(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 50), region, bad_config,
         Status::InvalidArgument());                                           // bad config
  bad_config.h1 = 1.0f;  // no score exceeds the maximum itself: it could never find anything
  expect(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 50), region, bad_config,
         Status::InvalidArgument());
  RotationSearchRegion bad_region = region;
  bad_region.step_rad = -1.0f;
  expect(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 50), bad_region, ok_config,
         Status::InvalidArgument());                                           // bad region
  expect(Span<const Vec3f>(a, 50), Span<const Vec3f>(b, 50),
         RotationSearchRegion::Identity(30.0f), ok_config, Status::OutOfRange());  // grid too big
  // Capacity of another instantiation: 16 points.
  static StaticVector<MotionHypothesis, 4> small_out;
  CHECK(g_small.Search(Span<const Vec3f>(a, 17), Span<const Vec3f>(b, 17), region, ok_config,
                       &small_out) == Status::OutOfRange());
  CHECK(g_small.Search(Span<const Vec3f>(a, 16), Span<const Vec3f>(b, 16), region, ok_config,
                       &small_out).ok());
  CHECK(small_out.size() >= 1);
}

TEST_CASE("PoseSearch: all outliers is NotFound") {
  static StaticVector<MotionHypothesis, 16> out;
  Pcg32 rng(99);
  test::SyntheticSceneConfig config = WideParallax();
  config.outlier_fraction = 1.0f;
  REQUIRE(test::MakeSyntheticScene(config, &rng, &g_scene));
  MotionHypothesis sentinel;
  sentinel.score = 7;
  REQUIRE(out.push_back(sentinel).ok());
  Status s;
  {
    NoHeapScope guard;
    s = g_search.Search(g_scene.bearings1(), g_scene.bearings2(),
                        RotationSearchRegion::Identity(3.0f), PoseSearchConfig(), &out);
  }
  CHECK(test::AllocationsWhileArmed() == 0);
  CHECK(s == Status::NotFound());
  CHECK(out.size() == 1);
  CHECK(out[0].score == 7);
}

// Worst-case rotations of a coarse-to-fine search on a cubic region of ±half steps (the
// bound documented at CoarseToFineConfig).
std::uint32_t C2fWorstCase(const CoarseToFineConfig& c, std::int32_t half) {
  const std::int32_t top = 1 << (c.levels - 1);
  const std::uint32_t side = static_cast<std::uint32_t>(2 * ((half + top / 2 - 1) / top) + 1);
  const std::uint32_t last = c.last_level_cells > 0 ? c.last_level_cells : c.cells_per_level;
  return side * side * side + static_cast<std::uint32_t>(c.levels - 2) * c.cells_per_level * 27u +
         last * 27u + c.half_step_cells * 26u + c.refined_blocks * 27u +
         (c.levels == 2 ? c.lattice_maxima : 0u);
}

// A wide-parallax g_scene from `seed` and the ±3° region whose centre is the truth minus
// `offset_steps` per axis.
RotationSearchRegion OffLatticeScene(std::uint64_t seed, float offset_steps) {
  Pcg32 rng(seed);
  REQUIRE(test::MakeSyntheticScene(WideParallax(), &rng, &g_scene));
  return RegionAround(g_scene.roll_pitch_yaw, 3.0f, Vec3f::Constant(offset_steps));
}

/// SearchCoarseToFine on g_scene with the default PoseSearchConfig.
Status C2f(const RotationSearchRegion& region, const CoarseToFineConfig& config,
           IVector<MotionHypothesis>* out) {
  return g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(), region,
                                     PoseSearchConfig(), config, out);
}

// A coarse-to-fine search of g_scene under the no-heap guard; checks it allocates nothing,
// succeeds and stays within its worst-case bound on a ±half-step region.
void GuardedCoarseToFine(const RotationSearchRegion& region, const CoarseToFineConfig& config,
                         std::int32_t half, IVector<MotionHypothesis>* out) {
  Status s;
  {
    NoHeapScope guard;
    s = g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(), region,
                                    PoseSearchConfig(), config, out);
  }
  CHECK(test::AllocationsWhileArmed() == 0);
  REQUIRE(s.ok());
  CHECK(g_search.rotations_scored() <= C2fWorstCase(config, half));
}

TEST_CASE("PoseSearch: coarse-to-fine recovers random noise-free poses within its bound") {
  static StaticVector<MotionHypothesis, 16> full;
  static StaticVector<MotionHypothesis, 16> c2f;
  Pcg32 rng(31);
  const std::int32_t half = static_cast<std::int32_t>(kWideDeg + 0.5f);
  const CoarseToFineConfig configs[] = {CoarseToFineConfig(), CoarseToFineConfig::Balanced(),
                                         CoarseToFineConfig::Fast(),
                                         CoarseToFineConfig::HighOutliers()};
  // ±10° at 1°, of 9,261: 1,331 + 24·27 + 27 = 2,006 (default), 125 + 2·24·27 + 27 = 1,448
  // (Balanced), 125 + 2·4·27 + 27 = 368 (Fast), 1,331 + 16·27 + 27 + 100 = 1,890 (HighOutliers).
  if (half == 10) {
    CHECK(C2fWorstCase(configs[0], half) == 2006u);
    CHECK(C2fWorstCase(configs[3], half) == 1890u);
    CHECK(C2fWorstCase(configs[1], half) == 1448u);
    CHECK(C2fWorstCase(configs[2], half) == 368u);
  }
  for (int trial = 0; trial < 3; ++trial) {
    CAPTURE(trial);
    REQUIRE(test::MakeSyntheticScene(WideParallax(), &rng, &g_scene));
    const RotationSearchRegion region = RotationSearchRegion::Identity(kWideDeg);
    REQUIRE(g_search.Search(g_scene.bearings1(), g_scene.bearings2(), region, PoseSearchConfig(),
                            &full).ok());
    REQUIRE(full.size() >= 1);
    for (const CoarseToFineConfig& config : configs) {
      CAPTURE(static_cast<int>(config.levels));
      CAPTURE(static_cast<int>(config.cells_per_level));
      GuardedCoarseToFine(region, config, half, &c2f);
      CHECK(g_search.rotations_scored() <= 2006u);
      REQUIRE(c2f.size() >= 1);
      CHECK(AngleDeg(c2f[0].camera1_R_camera2, g_scene.camera1_R_camera2) < 0.05f);
      CHECK(c2f[0].camera1_t_camera2.dot(g_scene.camera1_t_camera2) > 0.999f);
      CHECK(c2f[0].inlier_count == 50);
      // Same optimum as the full grid (same lattice cells, same refinement).
      CHECK(AngleDeg(c2f[0].camera1_R_camera2, full[0].camera1_R_camera2) < 0.01f);
      // Step-3 candidates are lattice cells of the region.
      for (const RotationCandidate& c : g_search.candidates()) {
        for (int k = 0; k < 3; ++k) {
          const float steps = test::SceneRadToDeg(c.roll_pitch_yaw[k]);
          CHECK(std::fabs(steps - std::round(steps)) < 1e-3f);
          CHECK(std::fabs(steps) <= static_cast<float>(half) + 1e-3f);
        }
      }
    }
  }
}

TEST_CASE("PoseSearch: coarse-to-fine half-step level reaches a truth between lattice cells") {
  static StaticVector<MotionHypothesis, 16> out;
  const RotationSearchRegion region = OffLatticeScene(77, 2.5f);  // half a step off the lattice
  CoarseToFineConfig config;
  config.half_step_cells = 2;
  GuardedCoarseToFine(region, config, 3, &out);
  // The half-step neighbour of the best lattice corner is the truth itself.
  CHECK(AnyCandidateWithin(g_search, g_scene.camera1_R_camera2, 0.05f));
  REQUIRE(out.size() >= 1);
  CHECK(AngleDeg(out[0].camera1_R_camera2, g_scene.camera1_R_camera2) < 0.05f);
  // Without the half-step level the nearest candidate is a lattice cell, 0.5° off per axis.
  config.half_step_cells = 0;
  REQUIRE(C2f(region, config, &out).ok());
  CHECK(!AnyCandidateWithin(g_search, g_scene.camera1_R_camera2, 0.4f));
  CHECK(AnyCandidateWithin(g_search, g_scene.camera1_R_camera2, 1.5f));
}

TEST_CASE("PoseSearch: coarse-to-fine refined block scores the cells around the refined pose") {
  static StaticVector<MotionHypothesis, 16> out;
  const RotationSearchRegion region = OffLatticeScene(12, 1.3f);  // 0.3° off the lattice
  CoarseToFineConfig config = CoarseToFineConfig::Fast();
  config.refined_blocks = 0;
  REQUIRE(C2f(region, config, &out).ok());
  const std::uint32_t without = g_search.rotations_scored();
  config.refined_blocks = 1;
  GuardedCoarseToFine(region, config, 3, &out);
  CHECK(g_search.rotations_scored() >= without);
  CHECK(g_search.rotations_scored() <= without + 27u);
  REQUIRE(out.size() >= 1);
  CHECK(AngleDeg(out[0].camera1_R_camera2, g_scene.camera1_R_camera2) < 0.05f);
  // The lattice cell nearest the refined (true) pose was scored: 0.3° off per axis, it is the
  // block's peak and a step-3 candidate.
  CHECK(AnyCandidateWithin(g_search, g_scene.camera1_R_camera2, 0.5f));
}

TEST_CASE("PoseSearch: coarse-to-fine with a match subset on the coarse levels") {
  static StaticVector<MotionHypothesis, 16> all;
  static StaticVector<MotionHypothesis, 16> sub;
  const RotationSearchRegion region = OffLatticeScene(8, 0.0f);
  CoarseToFineConfig config;
  REQUIRE(C2f(region, config, &all).ok());
  const std::uint32_t rotations_all = g_search.rotations_scored();
  // coarse_points ≥ N means all matches: identical search.
  config.coarse_points = 50;
  REQUIRE(C2f(region, config, &sub).ok());
  CHECK(g_search.rotations_scored() == rotations_all);
  REQUIRE(sub.size() == all.size());
  CHECK(sub[0].score == all[0].score);
  CHECK(AngleDeg(sub[0].camera1_R_camera2, all[0].camera1_R_camera2) == 0.0f);
  // 25 of the 50 on the coarse levels: the last level and the refinement use all 50.
  config.coarse_points = 25;
  GuardedCoarseToFine(region, config, 3, &sub);
  REQUIRE(sub.size() >= 1);
  CHECK(AngleDeg(sub[0].camera1_R_camera2, g_scene.camera1_R_camera2) < 0.05f);
  CHECK(sub[0].inlier_count == 50);
  // Scores of the last level count pairs of all 50 matches (a 25-match vote has at most 300).
  CHECK(g_search.candidates()[0].score > 300);
}

TEST_CASE("PoseSearch: refined hypotheses are distinct motions (no duplicates)") {
  // Neighbouring cells (and the coarse-to-fine refined block) can refine into the same optimum;
  // the search reports it once. Scenes like the demo's: noise, 30 % outliers, baseline 0.3-0.7 m.
  test::SyntheticSceneConfig config;
  config.noise_px = 0.5f;
  config.outlier_fraction = 0.3f;
  config.min_baseline_m = 0.3f;
  config.max_baseline_m = 0.7f;
  config.max_angle_deg = kWideDeg > 8.5f ? 8.0f : kWideDeg - 0.5f;
  static StaticVector<MotionHypothesis, 16> out;
  std::size_t searches = 0;
  for (std::uint64_t seed = 1; seed <= 6; ++seed) {
    Pcg32 rng(seed, 3);
    REQUIRE(test::MakeSyntheticScene(config, &rng, &g_scene));
    const RotationSearchRegion region = RotationSearchRegion::Identity(kWideDeg, 1.0f);
    for (int mode = 0; mode < 2; ++mode) {
      const Status st =
          mode == 0 ? g_search.Search(g_scene.bearings1(), g_scene.bearings2(), region,
                                      PoseSearchConfig(), &out)
                    : g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(), region,
                                                  PoseSearchConfig(), CoarseToFineConfig(), &out);
      if (!st.ok()) continue;
      ++searches;
      for (std::size_t i = 0; i < out.size(); ++i) {
        for (std::size_t j = i + 1; j < out.size(); ++j) {
          const bool same_r = AngleDeg(out[i].camera1_R_camera2, out[j].camera1_R_camera2) < 0.05f;
          const bool same_t = out[i].camera1_t_camera2.dot(out[j].camera1_t_camera2) > 0.99996f;
          CHECK_FALSE((same_r && same_t));
        }
      }
    }
  }
  CHECK(searches >= 8);
}

TEST_CASE("PoseSearch: refine_local_maxima keeps all-outlier input NotFound and the lists bounded") {
  // Every local maximum refined (255) still finds no motion in random matches: NotFound, out
  // untouched; and on a good scene the published lists stay within the capacity, sorted by
  // the MSAC cost.
  static StaticVector<MotionHypothesis, 16> out;
  PoseSearchConfig config;
  config.refine_local_maxima = 255;
  Pcg32 rng(99);
  test::SyntheticSceneConfig scene = WideParallax();
  scene.outlier_fraction = 1.0f;
  REQUIRE(test::MakeSyntheticScene(scene, &rng, &g_scene));
  MotionHypothesis sentinel;
  sentinel.score = 7;
  REQUIRE(out.push_back(sentinel).ok());
  for (int mode = 0; mode < 2; ++mode) {
    Status s;
    {
      NoHeapScope guard;
      s = mode == 0 ? g_search.Search(g_scene.bearings1(), g_scene.bearings2(),
                                      RotationSearchRegion::Identity(3.0f), config, &out)
                    : g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(),
                                                  RotationSearchRegion::Identity(3.0f), config,
                                                  CoarseToFineConfig(), &out);
    }
    CHECK(test::AllocationsWhileArmed() == 0);
    CHECK(s == Status::NotFound());
    CHECK(out.size() == 1);
    CHECK(out[0].score == 7);
  }
  scene.outlier_fraction = 0.5f;
  scene.noise_px = 0.5f;
  REQUIRE(test::MakeSyntheticScene(scene, &rng, &g_scene));
  static StaticVector<MotionHypothesis, 4> small_out;
  for (int mode = 0; mode < 2; ++mode) {
    Status s;
    {
      NoHeapScope guard;
      s = mode == 0 ? g_small.Search(Span<const Vec3f>(g_scene.q1.data(), 16),
                                     Span<const Vec3f>(g_scene.q2.data(), 16),
                                     RotationSearchRegion::Identity(3.0f), config, &small_out)
                    : g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(),
                                                  RotationSearchRegion::Identity(kWideDeg), config,
                                                  CoarseToFineConfig(), &out);
    }
    CHECK(test::AllocationsWhileArmed() == 0);
    if (mode == 1) {
      REQUIRE(s.ok());
      CHECK(g_search.candidates().size() <= 16);
      CHECK(g_search.hypotheses().size() <= 16);
      for (std::size_t i = 1; i < out.size(); ++i) {
        CHECK(out[i - 1].robust_cost <= out[i].robust_cost);
      }
      CHECK(test::RotationWithin(out[0].camera1_R_camera2, g_scene.camera1_R_camera2, 1.0f));
    } else if (s.ok()) {
      CHECK(g_small.candidates().size() <= 4);
      CHECK(g_small.hypotheses().size() <= 4);
    }
  }
}

#if !(defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL)
/// Two search settings (k = 0, 1) on the same trials of one rbslam_fig3 cell (Fig. 3's scene:
/// depth 2-10 m, baseline 0.1-0.5 m, ~2° median parallax, ±10° at 1°).
struct SettingsTally {
  int found[2] = {0, 0};                ///< best hypothesis within 1° of the truth [trials]
  int not_found[2] = {0, 0};            ///< searches that answered NotFound [trials]
  std::uint32_t most_scored[2] = {0, 0};  ///< most rotations one search scored [-]
};

/// Runs `search(k, &out)` for k = 0 and 1 on the first `trials` scenes of rbslam_fig3's cell
/// (σ = noise_px, outlier rate 10·(rate_index + 1) %; the tool's seeds) and counts the
/// outcomes. Checks every call: no allocation, NotFound as the only error, at most 16
/// candidates, hypotheses sorted by MSAC cost.
template <typename SearchFn>
SettingsTally CompareOnFig3Cell(float noise_px, int rate_index, int trials, SearchFn&& search) {
  test::SyntheticSceneConfig scene;
  scene.outlier_fraction = 0.1f * static_cast<float>(rate_index + 1);
  scene.noise_px = noise_px;
  const std::uint64_t sigma_index = noise_px > 0.0f ? 1 : 0;
  static StaticVector<MotionHypothesis, 16> out;
  SettingsTally tally;
  for (int trial = 0; trial < trials; ++trial) {
    Pcg32 rng(2007ULL * 1000003ULL + sigma_index * 100003ULL +
              static_cast<std::uint64_t>(rate_index) * 10007ULL +
              static_cast<std::uint64_t>(trial));
    REQUIRE(test::MakeSyntheticScene(scene, &rng, &g_scene));
    for (int k = 0; k < 2; ++k) {
      Status s;
      {
        NoHeapScope guard;
        s = search(k, &out);
      }
      CHECK(test::AllocationsWhileArmed() == 0);
      if (!s.ok()) {
        CHECK(s == Status::NotFound());
        ++tally.not_found[k];
        continue;
      }
      tally.most_scored[k] = std::max(tally.most_scored[k], g_search.rotations_scored());
      CHECK(g_search.candidates().size() <= 16);
      for (std::size_t i = 1; i < out.size(); ++i) CHECK(out[i - 1].robust_cost <= out[i].robust_cost);
      tally.found[k] +=
          test::RotationWithin(out[0].camera1_R_camera2, g_scene.camera1_R_camera2, 1.0f) ? 1 : 0;
    }
  }
  return tally;
}

TEST_CASE("PoseSearch: refining more local maxima lifts Fig. 3's 40 % outlier scenes") {
  // σ 0.5 px, 40 % outliers: the true rotation's local maximum is often below h1
  // (examples/fig3/README.md), so refining only those misses it; the 24 best local maxima
  // (the default) find it more often (see the MESSAGE).
  const SettingsTally t = CompareOnFig3Cell(0.5f, 3, 50, [](int k, IVector<MotionHypothesis>* out) {
    PoseSearchConfig config;
    config.refine_local_maxima = k == 0 ? 0 : 24;
    return g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(),
                                       RotationSearchRegion::Identity(10.0f, 1.0f), config,
                                       CoarseToFineConfig(), out);
  });
  MESSAGE("best within 1 deg: " << t.found[0] << " (refine_local_maxima 0), " << t.found[1]
          << " (24) of 50; NotFound " << t.not_found[0] << ", " << t.not_found[1]);
  CHECK(t.found[1] >= t.found[0] + 5);
  CHECK(t.not_found[1] <= t.not_found[0]);
  CHECK(PoseSearchConfig().refine_local_maxima == 24);
}

TEST_CASE("PoseSearch: the full grid refines full_grid_local_maxima, and 0 maxima is the paper") {
  // σ 0.5 px, 50 % outliers: the full grid's list of local maxima is long and the true
  // rotation's cell ranks low in it (examples/fig3/README.md), so refining the 255 best (the
  // default) finds it more often than the 24 of refine_local_maxima (full_grid_local_maxima =
  // 0); see the MESSAGE.
  const SettingsTally t = CompareOnFig3Cell(0.5f, 4, 20, [](int k, IVector<MotionHypothesis>* out) {
    PoseSearchConfig config;
    if (k == 0) config.full_grid_local_maxima = 0;
    return g_search.Search(g_scene.bearings1(), g_scene.bearings2(),
                           RotationSearchRegion::Identity(10.0f, 1.0f), config, out);
  });
  MESSAGE("full grid best within 1 deg: " << t.found[0] << " (24 maxima), " << t.found[1]
          << " (255) of 20; NotFound " << t.not_found[0] << ", " << t.not_found[1]);
  CHECK(t.found[1] >= t.found[0] + 4);
  CHECK(t.not_found[1] <= t.not_found[0]);
  CHECK(PoseSearchConfig().full_grid_local_maxima == 255);
  // With refine_local_maxima = 0 the full grid keeps the paper's step 3: every candidate above
  // h1 × the best score (full_grid_local_maxima stays 255: ignored).
  static StaticVector<MotionHypothesis, 16> out;
  PoseSearchConfig paper;
  paper.refine_local_maxima = 0;
  int checked = 0;
  for (std::uint64_t trial = 0; trial < 3; ++trial) {
    Pcg32 rng(2007ULL * 1000003ULL + 100003ULL + 4ULL * 10007ULL + trial);  // σ 0.5, 50 %
    test::SyntheticSceneConfig scene;
    scene.outlier_fraction = 0.5f;
    scene.noise_px = 0.5f;
    REQUIRE(test::MakeSyntheticScene(scene, &rng, &g_scene));
    if (!g_search.Search(g_scene.bearings1(), g_scene.bearings2(),
                         RotationSearchRegion::Identity(10.0f, 1.0f), paper, &out).ok()) {
      continue;
    }
    ++checked;
    std::uint16_t top = 0;
    for (const RotationCandidate& c : g_search.candidates()) top = std::max(top, c.score);
    for (const RotationCandidate& c : g_search.candidates()) {
      // (scores re-voted from the cell's rotation can differ by a vote from the grid's)
      CHECK(static_cast<float>(c.score) + 1.0f > paper.h1 * static_cast<float>(top));
    }
  }
  CHECK(checked > 0);
}

TEST_CASE("PoseSearch: refining from the points near the peak's epipolar planes lifts 50 % outliers") {
  // σ 0.5 px, 50 % outliers: the truth's peak bin holds mostly pairs with an outlier, so a
  // refinement started from its points fails; the points within seed_threshold_scale ×
  // outlier_threshold_rad of the cell's epipolar geometry (4; off by default) hold most inliers.
  // Both searches, the first 30 trials of rbslam_fig3's cell (see the MESSAGE).
  int found[2][2] = {};
  for (int full = 0; full < 2; ++full) {
    const SettingsTally t =
        CompareOnFig3Cell(0.5f, 4, 30, [full](int k, IVector<MotionHypothesis>* out) {
          PoseSearchConfig config;
          if (k == 1) config.seed_threshold_scale = 4;
          const RotationSearchRegion region = RotationSearchRegion::Identity(10.0f, 1.0f);
          return full == 1 ? g_search.Search(g_scene.bearings1(), g_scene.bearings2(), region,
                                             config, out)
                           : g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(),
                                                         region, config, CoarseToFineConfig(),
                                                         out);
        });
    if (full == 1) {
      MESSAGE("full grid best within 1 deg: " << t.found[0] << " (peak bin's points), "
              << t.found[1] << " (seed_threshold_scale 4) of 30; NotFound " << t.not_found[0]
              << ", " << t.not_found[1]);
    } else {
      MESSAGE("c2f best within 1 deg: " << t.found[0] << " (peak bin's points), " << t.found[1]
              << " (seed_threshold_scale 4) of 30; NotFound " << t.not_found[0] << ", "
              << t.not_found[1]);
    }
    found[full][0] = t.found[0];
    found[full][1] = t.found[1];
    CHECK(t.not_found[1] <= t.not_found[0] + 1);
  }
  // x86-64: c2f 12 -> 20, full grid 22 -> 26; aarch64 (libm and the vote's rounding differ in
  // the last bits, enough to move a trial or two at 50 % outliers): 11 -> 17, 26 -> 27. So: the
  // coarse-to-fine search gains, the full grid does not lose, and both together gain.
  CHECK(found[0][1] >= found[0][0] + 3);
  CHECK(found[1][1] >= found[1][0]);
  CHECK(found[0][1] + found[1][1] >= found[0][0] + found[1][0] + 5);
  CHECK(PoseSearchConfig().seed_threshold_scale == 0);
}

TEST_CASE("PoseSearch: with the wider start, jittered standing-still matches stay degenerate") {
  // A camera standing still with ~0.3 px of tracking noise (examples/two_view's jitter.txt,
  // f = 300 px): a pure rotation explains every match. The wider start lets a cell a few
  // tenths of a degree off fit a translation to the jitter; the pure-rotation check keeps the
  // best hypothesis degenerate, with both starts as with the peak bin's alone.
  const float px[14][4] = {{12, 30, 11.84f, 30.03f},    {250, 40, 249.92f, 40.06f},
                           {40, 210, 40.08f, 209.74f},  {160, 100, 160.12f, 99.8f},
                           {290, 200, 290.15f, 200.27f}, {80, 150, 79.81f, 149.93f},
                           {220, 160, 220.2f, 159.72f}, {130, 30, 129.77f, 30.23f},
                           {20, 100, 20.17f, 99.88f},   {300, 120, 299.86f, 120.08f},
                           {60, 60, 60.29f, 59.9f},     {200, 220, 199.76f, 220.2f},
                           {110, 190, 110.04f, 189.71f}, {270, 80, 269.83f, 80.16f}};
  Vec3f q1[14];
  Vec3f q2[14];
  for (int i = 0; i < 14; ++i) {
    q1[i] = Vec3f((px[i][0] - 159.5f) / 300.0f, (px[i][1] - 119.5f) / 300.0f, 1.0f);
    q2[i] = Vec3f((px[i][2] - 159.5f) / 300.0f, (px[i][3] - 119.5f) / 300.0f, 1.0f);
  }
  static StaticVector<MotionHypothesis, 16> out;
  for (int k = 0; k < 2; ++k) {
    CAPTURE(k);
    PoseSearchConfig config;
    config.seed_threshold_scale = k == 0 ? 0 : 4;
    for (int c2f = 0; c2f < 2; ++c2f) {
      CAPTURE(c2f);
      Status st;
      {
        NoHeapScope guard;
        const RotationSearchRegion region = RotationSearchRegion::Identity(10.0f, 1.0f);
        st = c2f == 1 ? g_search.SearchCoarseToFine(Span<const Vec3f>(q1, 14),
                                                    Span<const Vec3f>(q2, 14), region, config,
                                                    CoarseToFineConfig(), &out)
                      : g_search.Search(Span<const Vec3f>(q1, 14), Span<const Vec3f>(q2, 14),
                                        region, config, &out);
      }
      CHECK(test::AllocationsWhileArmed() == 0);
      REQUIRE(st.ok());
      REQUIRE(out.size() >= 1);
      CHECK((out[0].flags & kHypothesisDegenerate) != 0);
      CHECK(out[0].camera1_t_camera2 == Vec3f::Zero());
      CHECK(AngleDeg(out[0].camera1_R_camera2, So3f()) < 0.1f);
    }
  }
}

TEST_CASE("PoseSearch: coarse-to-fine lattice maxima lift Fig. 3's 50 % outlier scenes") {
  // HighOutliers() (16 lattice cells refined into 1° blocks, the other level-0 local maxima
  // scored alone and refined) against the default (24 blocks, no lattice maxima), which
  // scores more cells: on the first 30 trials of rbslam_fig3's cell (σ 0.5 px, 50 % outliers)
  // HighOutliers() finds the truth more often (see the MESSAGE).
  const SettingsTally t = CompareOnFig3Cell(0.5f, 4, 30, [](int k, IVector<MotionHypothesis>* out) {
    const CoarseToFineConfig c2f =
        k == 0 ? CoarseToFineConfig() : CoarseToFineConfig::HighOutliers();
    return g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(),
                                       RotationSearchRegion::Identity(10.0f, 1.0f),
                                       PoseSearchConfig(), c2f, out);
  });
  MESSAGE("c2f best within 1 deg: " << t.found[0] << " (24 cells), " << t.found[1]
          << " (16 cells + lattice maxima) of 30; NotFound " << t.not_found[0] << ", "
          << t.not_found[1] << "; most rotations scored " << t.most_scored[0] << ", "
          << t.most_scored[1]);
  CHECK(t.found[1] >= t.found[0] + 3);
  CHECK(t.not_found[1] <= t.not_found[0]);
  // Fewer rotations scored: 1,331 + 16·27 + 27 + the lattice maxima (< 1,331 + 24·27 + 27).
  CHECK(t.most_scored[1] < t.most_scored[0]);
  CHECK(t.most_scored[1] <= 1331u + 16u * 27u + 27u + 100u);
  CHECK(CoarseToFineConfig().lattice_maxima == 0);
  CHECK(CoarseToFineConfig().cells_per_level == 24);
  // Out of range: lattice maxima on top of the blocks over kMaxSparseCells.
  static StaticVector<MotionHypothesis, 16> out;
  CoarseToFineConfig big;
  big.cells_per_level = 50;
  big.last_level_cells = 50;
  big.refined_blocks = 2;
  big.half_step_cells = 0;
  big.lattice_maxima = 255;  // 50·27 + 2·27 + 255 > 1,536
  MotionHypothesis sentinel;
  sentinel.score = 9;
  out.clear();
  REQUIRE(out.push_back(sentinel).ok());
  CHECK(g_search.SearchCoarseToFine(g_scene.bearings1(), g_scene.bearings2(),
                                    RotationSearchRegion::Identity(10.0f, 1.0f),
                                    PoseSearchConfig(), big, &out) == Status::InvalidArgument());
  CHECK(out.size() == 1);
  CHECK(out[0].score == 9);
}
#endif

TEST_CASE("PoseSearch: coarse-to-fine bad input returns a Status and writes nothing") {
  static StaticVector<MotionHypothesis, 16> out;
  Pcg32 rng(5);
  const RotationSearchRegion region = OffLatticeScene(5, 0.0f);
  REQUIRE(C2f(region, CoarseToFineConfig(), &out).ok());
  const std::size_t n_candidates = g_search.candidates().size();
  const std::uint32_t rotations = g_search.rotations_scored();
  PutSentinel(&out);
  auto expect = [&](Span<const Vec3f> q1, Span<const Vec3f> q2, const RotationSearchRegion& r,
                    const CoarseToFineConfig& c, Status want) {
    Status s;
    {
      NoHeapScope guard;
      s = g_search.SearchCoarseToFine(q1, q2, r, PoseSearchConfig(), c, &out);
    }
    CheckFailedUntouched(s, want, out);
    CHECK(g_search.candidates().size() == n_candidates);
    CHECK(g_search.rotations_scored() == rotations);
  };
  const Span<const Vec3f> q1 = g_scene.bearings1();
  const Span<const Vec3f> q2 = g_scene.bearings2();
  const CoarseToFineConfig ok;
  CoarseToFineConfig bad = ok;
  bad.levels = 1;
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad = ok;
  bad.levels = 7;
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad = ok;
  bad.cells_per_level = 0;
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad = ok;
  bad.last_level_cells = 60;  // 60·27 cells > PoseSearchCore::kMaxSparseCells
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad = ok;
  bad.refined_blocks = 40;  // (24 + 40)·27 cells > PoseSearchCore::kMaxSparseCells
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad = ok;
  bad.coarse_bin_scale = 0.5f;
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad = ok;
  bad.coarse_bin_scale = std::numeric_limits<float>::quiet_NaN();
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad = ok;
  bad.coarse_zero_parallax_scale = -1.0f;
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad = ok;
  bad.final_h1 = 1.5f;
  expect(q1, q2, region, bad, Status::InvalidArgument());
  bad.final_h1 = 1.0f;
  expect(q1, q2, region, bad, Status::InvalidArgument());
  // Bad bearings and sizes as for Search.
  expect(Span<const Vec3f>(q1.data(), 4), Span<const Vec3f>(q2.data(), 4), region, ok,
         Status::InvalidArgument());
  expect(q1, Span<const Vec3f>(q2.data(), 49), region, ok, Status::InvalidArgument());
  // A level-0 lattice over kMaxSparseCells: ±12° at 1° with 2 levels has 13³ = 2,197 cells
  // (on bare metal the 25³ grid itself is already over kMaxRotationCells: also OutOfRange).
  bad = ok;
  bad.levels = 2;
  expect(q1, q2, RotationSearchRegion::Identity(12.0f), bad, Status::OutOfRange());
  // All outliers: NotFound, nothing written.
  static test::SyntheticScene random_scene;
  test::SyntheticSceneConfig all_out = WideParallax();
  all_out.outlier_fraction = 1.0f;
  REQUIRE(test::MakeSyntheticScene(all_out, &rng, &random_scene));
  expect(random_scene.bearings1(), random_scene.bearings2(), region, ok, Status::NotFound());
}

}  // namespace
}  // namespace rbslam::mono
