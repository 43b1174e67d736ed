#include "rbslam/grid/observation_model.h"

#include <doctest/doctest.h>

#include <cmath>

#include "rbslam/grid/scan_matcher.h"
#include "support/alloc_guard.h"
#include "test_room_map.h"

namespace rbslam {
namespace {

using test::Build;
using test::RoomMap;

/// The endpoint score by brute force: every window cell read through OccupancyGrid::LogOddsQ
/// (each one a directory lookup), in the lattice arithmetic of CellFrame.
float ReferenceScore(const OccupancyGrid& grid, const Se2f& pose, Span<const BeamEndpoint> beams,
                     const ObservationParams& obs, int w) {
  const CellFrame f = grid.geometry().Frame();
  const float c = std::cos(pose.theta());
  const float s = std::sin(pose.theta());
  const float x = f.U(pose.x());
  const float y = f.V(pose.y());
  const int occupied_q = static_cast<int>(std::floor(obs.occupied_threshold / kLogOddsUnit));
  const float cap = static_cast<float>(w) + 0.5f;
  const float res = grid.resolution();
  const float k = res * res / (2.0f * obs.sigma_hit * obs.sigma_hit);
  float score = 0.0f;
  for (const BeamEndpoint& b : beams) {
    const float eu = (c * b.hit.x() - s * b.hit.y()) * f.inv_resolution + x;
    const float ev = (s * b.hit.x() + c * b.hit.y()) * f.inv_resolution + y;
    const float fu = (c * b.free.x() - s * b.free.y()) * f.inv_resolution + x;
    const float fv = (s * b.free.x() + c * b.free.y()) * f.inv_resolution + y;
    const int lx = FloorToCell(eu);
    const int ly = FloorToCell(ev);
    const int ox = FloorToCell(fu) - lx;
    const int oy = FloorToCell(fv) - ly;
    const float rx = eu - (static_cast<float>(lx) + 0.5f);
    const float ry = ev - (static_cast<float>(ly) + 0.5f);
    float best = cap * cap;
    for (int dy = -w; dy <= w; ++dy) {
      for (int dx = -w; dx <= w; ++dx) {
        const int cx = lx + f.base_x + dx;
        const int cy = ly + f.base_y + dy;
        if (grid.LogOddsQ(cx, cy) <= occupied_q) continue;
        if (grid.LogOddsQ(cx + ox, cy + oy) > occupied_q) continue;
        const float ex = static_cast<float>(dx) - rx;
        const float ey = static_cast<float>(dy) - ry;
        best = std::fmin(best, ex * ex + ey * ey);
      }
    }
    if (best < cap * cap) score += std::exp(-best * k);
  }
  return score;
}

TEST_CASE("Observation model: windows across patch borders and the map's edge read every cell") {
  // The room's walls cross the 32-cell patch borders; the second map puts the wall x = 0 in
  // the map's first column, so windows reach past the edge. Windows of 1 to 4 cells, poses
  // around the scan's: the window search (one patch in place, or the <= 2 x 2 patches copied)
  // agrees with a cell-by-cell reference.
  static RoomMap m;
  static RoomMap edge;
  edge.geometry.origin_x = -0.03f;  // wall x = 0 in column 0
  edge.geometry.origin_y = -0.02f;
  ObservationParams obs;
  const Se2f truth(2.2f, 1.7f, 0.3f);
  Build(&m, truth, obs);
  Build(&edge, truth, obs);
  int straddling = 0;
  for (RoomMap* map : {&m, &edge}) {
    const Span<const BeamEndpoint> beams = map->endpoints();
    for (int w = 1; w <= 4; ++w) {
      for (int k = 0; k < 12; ++k) {
        const float d = 0.013f * static_cast<float>(k - 6);
        const Se2f x(truth.x() + d, truth.y() - 0.7f * d, truth.theta() + 0.4f * d);
        float got = 0.0f;
        {
          test::NoHeapScope guard;
          got = EndpointScore(map->grid, x, beams, obs, 1, w);
        }
        const float want = ReferenceScore(map->grid, x, beams, obs, w);
        CAPTURE(w);
        CAPTURE(k);
        CHECK(got == doctest::Approx(want).epsilon(1e-5));
        CHECK(want > 0.3f * static_cast<float>(beams.size()));
      }
    }
    // Beams whose 9 x 9 window straddles a patch border (the copied path is exercised).
    const CellFrame f = map->grid.geometry().Frame();
    for (const BeamEndpoint& b : beams) {
      const Vec2f e = truth * b.hit;
      const int cx = f.CellX(f.U(e.x()));
      const int cy = f.CellY(f.V(e.y()));
      straddling += ((cx - 4) >> kPatchShift) != ((cx + 4) >> kPatchShift) ||
                            ((cy - 4) >> kPatchShift) != ((cy + 4) >> kPatchShift) || cx < 4 ||
                            cy < 4
                        ? 1
                        : 0;
    }
  }
  MESSAGE("beams with a straddling 9 x 9 window: ", straddling);
  CHECK(straddling > 40);
}

TEST_CASE("Observation model: likelihood is highest at the true pose") {
  static RoomMap m;
  ObservationParams obs;
  const Se2f truth(2.2f, 1.7f, 0.3f);
  Build(&m, truth, obs);
  REQUIRE(m.beam_count > 100);
  const Span<const BeamEndpoint> beams(m.beams, static_cast<std::size_t>(m.beam_count));
  test::NoHeapScope guard;
  const float at_truth = EndpointLogLikelihood(m.grid, truth, beams, obs);
  const Se2f offsets[] = {Se2f(0.1f, 0.0f, 0.0f),  Se2f(-0.1f, 0.0f, 0.0f), Se2f(0.0f, 0.1f, 0.0f),
                          Se2f(0.0f, -0.1f, 0.0f), Se2f(0.0f, 0.0f, 0.05f), Se2f(0.0f, 0.0f, -0.05f),
                          Se2f(0.1f, 0.1f, 0.03f)};
  for (const Se2f& o : offsets) {
    const Se2f x(truth.x() + o.x(), truth.y() + o.y(), truth.theta() + o.theta());
    CHECK(at_truth > EndpointLogLikelihood(m.grid, x, beams, obs) + 5.0f * obs.scale);
    CHECK(EndpointScore(m.grid, truth, beams, obs) > EndpointScore(m.grid, x, beams, obs));
  }
  // A 1-D sweep in x and in y: the maximum lies within one cell of the truth.
  for (int axis = 0; axis < 2; ++axis) {
    float best = -1e30f;
    float best_offset = 1.0f;
    for (int k = -10; k <= 10; ++k) {
      const float d = 0.01f * static_cast<float>(k);
      const Se2f x(truth.x() + (axis == 0 ? d : 0.0f), truth.y() + (axis == 1 ? d : 0.0f),
                   truth.theta());
      const float l = EndpointLogLikelihood(m.grid, x, beams, obs);
      if (l > best) {
        best = l;
        best_offset = d;
      }
    }
    CHECK(std::fabs(best_offset) <= 0.05f);
  }
  // Most beams match at the truth.
  CHECK(EndpointScore(m.grid, truth, beams, obs) > 0.6f * static_cast<float>(m.beam_count));
  // Floor: one beam never contributes less than log(z_floor).
  const float far_away = EndpointLogLikelihood(m.grid, Se2f(50.0f, 50.0f, 0.0f), beams, obs);
  const float cap = 2.5f * 0.05f;
  const float floor_beam =
      std::log(obs.z_hit * std::exp(-cap * cap / (2.0f * obs.sigma_hit * obs.sigma_hit)) + obs.z_floor);
  CHECK(far_away ==
        doctest::Approx(obs.scale * static_cast<float>(m.beam_count) * floor_beam).epsilon(1e-4));
}

TEST_CASE("Observation model: float accumulation agrees with double; subsampling; empty map") {
  static RoomMap m;
  ObservationParams obs;
  const Se2f truth(3.0f, 1.2f, -0.4f);
  Build(&m, truth, obs);
  const Span<const BeamEndpoint> beams(m.beams, static_cast<std::size_t>(m.beam_count));
  // Double reference: sum per-beam terms computed one at a time.
  double sum = 0.0;
  for (int i = 0; i < m.beam_count; ++i) {
    sum += static_cast<double>(EndpointLogLikelihood(
        m.grid, Se2f(3.02f, 1.21f, -0.41f), Span<const BeamEndpoint>(m.beams + i, 1), obs));
  }
  const float all = EndpointLogLikelihood(m.grid, Se2f(3.02f, 1.21f, -0.41f), beams, obs);
  CHECK(static_cast<double>(all) == doctest::Approx(sum).epsilon(1e-5));
  // beam_step = 3 uses a third of the beams.
  ObservationParams sub = obs;
  sub.beam_step = 3;
  static BeamEndpoint few[181];
  const int n = PrepareEndpoints(m.scan.view(), sub, 0.05f, Span<BeamEndpoint>(few));
  CHECK(n <= (m.beam_count + 2) / 3 + 1);
  CHECK(n >= m.beam_count / 3 - 1);
  // An empty map gives every pose the same likelihood.
  static PatchPool<1> empty_pool;
  std::uint16_t table[DirectorySlotsFor(16)];
  for (auto& id : table) id = kNoPatch;
  const OccupancyGrid empty(&empty_pool, Span<std::uint16_t>(table), &m.geometry);
  CHECK(EndpointLogLikelihood(empty, truth, beams, obs) ==
        EndpointLogLikelihood(empty, Se2f(1.0f, 1.0f, 1.0f), beams, obs));
  ObservationParams bad;
  bad.sigma_hit = 0.0f;
  CHECK(bad.Validate() == Status::InvalidArgument());
}

TEST_CASE("Scan matcher: hill climbing recovers the pose from an offset guess") {
  static RoomMap m;
  ObservationParams obs;
  const Se2f truth(2.6f, 2.1f, 0.8f);
  Build(&m, truth, obs);
  const Span<const BeamEndpoint> beams(m.beams, static_cast<std::size_t>(m.beam_count));
  ScanMatcherParams params;
  const Se2f guesses[] = {Se2f(2.68f, 2.05f, 0.78f), Se2f(2.55f, 2.16f, 0.85f),
                          Se2f(2.6f, 2.1f, 0.74f)};
  test::NoHeapScope guard;
  for (const Se2f& guess : guesses) {
    const ScanMatchResult r = MatchScan(m.grid, guess, beams, obs, params);
    CHECK(r.good);
    // Within one cell (the map is quantised to 5 cm cells).
    CHECK(std::hypot(r.world_T_laser.x() - truth.x(), r.world_T_laser.y() - truth.y()) < 0.05f);
    CHECK(std::fabs(r.world_T_laser.theta() - truth.theta()) < 0.02f);
    CHECK(r.evaluations <= params.max_evaluations);
    CHECK(r.score > EndpointScore(m.grid, guess, beams, obs, params.beam_stride, params.window_cells));
  }
  // Far from anything the map explains: a poor match.
  const ScanMatchResult lost = MatchScan(m.grid, Se2f(2.6f, 2.1f, 2.5f), beams, obs, params);
  CHECK(!lost.good);
  ScanMatcherParams bad;
  bad.linear_step = 0.0f;
  CHECK(bad.Validate() == Status::InvalidArgument());
}

TEST_CASE("Scan matcher: the prior sets the basin; a scan mostly in unmapped space still matches") {
  static RoomMap m;
  ObservationParams obs;
  const Se2f truth(2.6f, 2.1f, 0.8f);
  Build(&m, truth, obs);
  const Span<const BeamEndpoint> beams(m.beams, static_cast<std::size_t>(m.beam_count));
  // Odometry 0.2-0.5 m and 0.1-0.4 rad off (a scan a metre after the last, as in the fhw log),
  // with a prior as broad as the motion model of such a step, centred on the odometry.
  ScanMatcherParams params;
  params.prior_step_fraction = 0.5f;
  ScanMatcherParams fixed = params;
  fixed.prior_step_fraction = 0.0f;
  const auto error = [&](const ScanMatchResult& r) {
    return std::hypot(r.world_T_laser.x() - truth.x(), r.world_T_laser.y() - truth.y()) +
           std::fabs(r.world_T_laser.theta() - truth.theta());
  };
  int wide_ok = 0;
  int narrow_ok = 0;
  for (const float dx : {0.2f, 0.3f, 0.4f, 0.5f}) {
    for (const float dt : {0.1f, 0.2f, 0.3f, 0.4f}) {
      PosePrior prior;
      prior.mean = Se2f(truth.x() + dx, truth.y() - 0.5f * dx, truth.theta() - dt);
      prior.sigma_x = 0.35f;
      prior.sigma_y = 0.25f;
      prior.sigma_theta = 0.3f;
      ScanMatchResult wide;
      ScanMatchResult narrow;
      {
        test::NoHeapScope guard;
        wide = MatchScan(m.grid, prior.mean, beams, obs, params, &prior);
        narrow = MatchScan(m.grid, prior.mean, beams, obs, fixed, &prior);
      }
      CHECK(wide.evaluations <= params.max_evaluations);
      // Within a cell and ~1 degree of the truth.
      if (error(wide) < 0.05f) ++wide_ok;
      if (error(narrow) < 0.05f) ++narrow_ok;
    }
  }
  MESSAGE("converged from 16 offsets: prior-sized start " << wide_ok << ", fixed 0.05 m / 0.05 rad "
                                                          << narrow_ok);
  CHECK(wide_ok >= 14);    // measured 15
  CHECK(narrow_ok <= 10);  // measured 6: the fixture needs the wider basin
  // Four of five endpoints pushed three times as far out, into unmapped space: about 0.2 of the
  // beams can match. Good at the default acceptance (0.1), poor at the former 0.3.
  static BeamEndpoint mixed[181];
  const int n = m.beam_count;
  for (int i = 0; i < n; ++i) {
    mixed[i] = m.beams[i];
    if (i % 5 != 0) {
      mixed[i].hit = 3.0f * m.beams[i].hit;
      mixed[i].free = 3.0f * m.beams[i].free;
    }
  }
  const Span<const BeamEndpoint> part(mixed, static_cast<std::size_t>(n));
  const Se2f near(2.63f, 2.08f, 0.79f);
  const ScanMatchResult r = MatchScan(m.grid, near, part, obs, params);
  CHECK(ScanMatcherParams().min_score_fraction == doctest::Approx(0.1f));
  CHECK(r.good);
  CHECK(std::hypot(r.world_T_laser.x() - truth.x(), r.world_T_laser.y() - truth.y()) < 0.05f);
  ScanMatcherParams strict = params;
  strict.min_score_fraction = 0.3f;
  CHECK(!MatchScan(m.grid, near, part, obs, strict).good);
  ScanMatcherParams bad;
  bad.prior_step_fraction = -1.0f;
  CHECK(bad.Validate() == Status::InvalidArgument());
}

TEST_CASE("Scan matcher: few hits and beam_stride 2 still give a good match (effective stride)") {
  static RoomMap m;
  ObservationParams obs;
  const Se2f truth(2.6f, 2.1f, 0.8f);
  Build(&m, truth, obs);
  // Keep 15 hits (like one box face with observation.beam_step 2): stride 2 would score only 8
  // beams, fewer than min_beams = 10.
  REQUIRE(m.beam_count >= 15);
  const Span<const BeamEndpoint> few(m.beams, 15);
  ScanMatcherParams params;
  REQUIRE(params.beam_stride == 2);
  REQUIRE(params.min_beams == 10);
  test::NoHeapScope guard;
  const ScanMatchResult r = MatchScan(m.grid, Se2f(2.62f, 2.08f, 0.79f), few, obs, params);
  CHECK(r.good);
  // stride 1 over 15 beams: the score counts every beam, so it can exceed 8 (the stride-2 count).
  CHECK(r.score > 8.0f);
  // With enough beams the stride stays: 40 beams / 10 -> stride 2 -> at most 20 scored.
  const Span<const BeamEndpoint> many(m.beams, 40);
  const ScanMatchResult r2 = MatchScan(m.grid, truth, many, obs, params);
  CHECK(r2.good);
  CHECK(r2.score <= 20.0f);
  // Fewer prepared beams than min_beams: never good.
  const ScanMatchResult r3 = MatchScan(m.grid, truth, Span<const BeamEndpoint>(m.beams, 9), obs,
                                       params);
  CHECK(!r3.good);
}

}  // namespace
}  // namespace rbslam
