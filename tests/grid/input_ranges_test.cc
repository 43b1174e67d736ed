// Range checks at the grid's input boundary: every number is checked
// before a float->int conversion; far-away poses and huge ranges read as "outside the map".
#include <doctest/doctest.h>

#include <cmath>
#include <limits>

#include "rbslam/grid/grid_slam.h"
#include "rbslam/grid/observation_model.h"
#include "rbslam/grid/occupancy_grid.h"
#include "rbslam/grid/scan_integration.h"
#include "support/alloc_guard.h"
#include "test_room_map.h"

namespace rbslam {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
constexpr float kInf = std::numeric_limits<float>::infinity();

TEST_CASE("GridGeometry::MakeCentered: size and resolution checked before conversion") {
  test::NoHeapScope guard;
  GridGeometry g;
  g.width = 7;
  // rbslam_grid --map-size 1e9: 2e10 cells per side.
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, 1e9f, 1e9f, 0.05f, &g) == Status::OutOfRange());
  // --resolution 0, negative, NaN, inf.
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, 10.0f, 10.0f, 0.0f, &g) ==
        Status::InvalidArgument());
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, 10.0f, 10.0f, -0.05f, &g) ==
        Status::InvalidArgument());
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, 10.0f, 10.0f, kNaN, &g) ==
        Status::InvalidArgument());
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, 10.0f, 10.0f, kInf, &g) ==
        Status::InvalidArgument());
  // A denormal resolution: 10 m / 1e-40 would be inf cells.
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, 10.0f, 10.0f, 1e-40f, &g) == Status::OutOfRange());
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, 10.0f, 10.0f, 1e3f, &g) == Status::OutOfRange());
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, -1.0f, 10.0f, 0.05f, &g) ==
        Status::InvalidArgument());
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, 10.0f, kNaN, 0.05f, &g) ==
        Status::InvalidArgument());
  CHECK(GridGeometry::MakeCentered(1e30f, 0.0f, 10.0f, 10.0f, 0.05f, &g) == Status::OutOfRange());
  CHECK(GridGeometry::MakeCentered(kNaN, 0.0f, 10.0f, 10.0f, 0.05f, &g) ==
        Status::InvalidArgument());
  CHECK(g.width == 7);  // untouched by every failure
  // Exactly kMaxGridCells cells per side is accepted; one cell more is not.
  const float side = static_cast<float>(kMaxGridCells) * 0.5f;
  REQUIRE(GridGeometry::MakeCentered(0.0f, 0.0f, side, side, 0.5f, &g).ok());
  CHECK(g.width == kMaxGridCells);
  CHECK(GridGeometry::MakeCentered(0.0f, 0.0f, side + 0.5f, side, 0.5f, &g) ==
        Status::OutOfRange());
  REQUIRE(GridGeometry::MakeCentered(1.0f, 2.0f, 6.4f, 3.2f, 0.05f, &g).ok());
  CHECK(g.width == 128);
  CHECK(g.height == 64);
  CHECK(g.Validate(8).ok());
}

TEST_CASE("GridGeometry::Centered on bad input: an empty geometry Validate rejects") {
  const GridGeometry huge = GridGeometry::Centered(0.0f, 0.0f, 1e9f, 1e9f, 0.05f);
  CHECK(huge.width == 0);
  CHECK(huge.height == 0);
  CHECK(!huge.Validate(1 << 30).ok());
  const GridGeometry zero = GridGeometry::Centered(0.0f, 0.0f, 10.0f, 10.0f, 0.0f);
  CHECK(zero.width == 0);
  CHECK(zero.Validate(1 << 30) == Status::InvalidArgument());
  GridGeometry g;  // 0.05 m
  g.width = 10;
  g.height = 10;
  g.resolution = 1e-6f;  // finite and positive, but a 1000 m beam would span 1e9 cells
  CHECK(g.Validate(100) == Status::OutOfRange());
  g.resolution = 0.05f;
  g.origin_x = 1e30f;
  CHECK(g.Validate(100) == Status::OutOfRange());
}

TEST_CASE("FloorToCell clamps far and NaN coordinates; WorldToCell of a far point is outside") {
  CHECK(FloorToCell(2.5f) == 2);
  CHECK(FloorToCell(-0.5f) == -1);
  CHECK(FloorToCell(-3.0f) == -3);
  CHECK(FloorToCell(0.0f) == 0);
  CHECK(FloorToCell(1e30f) == kMaxCellCoordinate);
  CHECK(FloorToCell(-1e30f) == -kMaxCellCoordinate);
  CHECK(FloorToCell(kInf) == kMaxCellCoordinate);
  CHECK(FloorToCell(kNaN) == -kMaxCellCoordinate);
  CHECK(FloorToCell(3e9f) == kMaxCellCoordinate);  // beyond INT_MAX: UB as a plain cast
  static test::RoomMap m;
  int cx = 0;
  int cy = 0;
  m.grid.WorldToCell(1e30f, -1e30f, &cx, &cy);
  // The lattice coordinate clamps, then the frame's integer base renumbers it (CellFrame).
  const CellFrame f = m.grid.geometry().Frame();
  CHECK(cx == kMaxCellCoordinate + f.base_x);
  CHECK(cy == -kMaxCellCoordinate + f.base_y);
  CHECK(!m.grid.Contains(cx, cy));
  m.grid.WorldToCell(kNaN, 0.0f, &cx, &cy);
  CHECK(!m.grid.Contains(cx, cy));
}

TEST_CASE("CellFrame: the lattice of a geometry, independent of its extent; far origins rejected") {
  GridGeometry small;
  GridGeometry big;
  REQUIRE(GridGeometry::MakeCentered(2.5f, 2.0f, 6.4f, 6.4f, 0.05f, &small).ok());
  REQUIRE(GridGeometry::MakeCentered(2.5f, 2.0f, 3276.8f, 3276.8f, 0.05f, &big).ok());
  const CellFrame a = small.Frame();
  const CellFrame b = big.Frame();
  // Both origins lie on the lattice of 5 cm cells through the world origin: no fraction, and
  // the bases are the cells of the world origin (-0.7 m / 5 cm = -14 cells from the corner).
  CHECK(a.frac_x == 0.0f);
  CHECK(a.frac_y == 0.0f);
  CHECK(b.frac_x == 0.0f);
  CHECK(a.base_x == 14);
  CHECK(a.base_y == 24);
  CHECK(b.base_x == 32768 - 50);
  // The same world points give the same lattice floats and cells shifted by the bases' difference.
  const float xs[] = {0.0f, 0.049999f, 0.05f, 1.2345f, -0.3f, 5.6999f};
  for (const float x : xs) {
    CAPTURE(x);
    CHECK(a.U(x) == b.U(x));
    CHECK(a.CellX(a.U(x)) - a.base_x == b.CellX(b.U(x)) - b.base_x);
  }
  // An origin off the lattice keeps its fraction; CellCenter and WorldToCell agree.
  GridGeometry off = small;
  off.origin_x = -0.725f;  // 14.5 cells
  const CellFrame o = off.Frame();
  CHECK(std::fabs(std::fabs(o.frac_x) - 0.5f) < 1e-4f);
  PatchPool<4> pool;
  std::uint16_t dir[DirectorySlotsFor(4)];
  for (auto& id : dir) id = kNoPatch;
  const OccupancyGrid grid(&pool, Span<std::uint16_t>(dir), &off);
  for (int c = 0; c < 40; ++c) {
    const Vec2f p = grid.CellCenter(c, c);
    int cx = -1;
    int cy = -1;
    grid.WorldToCell(p.x(), p.y(), &cx, &cy);
    CHECK(cx == c);
    CHECK(cy == c);
    CHECK(std::fabs(p.x() - (off.origin_x + (static_cast<float>(c) + 0.5f) * 0.05f)) < 1e-5f);
  }
  // An origin more than 2^27 cells away is refused (the base must stay far inside int).
  GridGeometry far = small;
  far.resolution = 1e-3f;
  far.origin_x = 2e5f;  // 2e8 cells
  CHECK(far.Validate(kMaxGeometryPatches) == Status::OutOfRange());
  far.origin_x = 1e5f;  // 1e8 cells < 2^27
  CHECK(far.Validate(kMaxGeometryPatches).ok());
}

TEST_CASE("Range parameters: usable_range 1e30 and absurd thresholds are rejected") {
  ObservationParams obs;
  CHECK(obs.Validate().ok());
  obs.usable_range = 1e30f;
  CHECK(obs.Validate() == Status::OutOfRange());
  obs.usable_range = kMaxBeamRange;
  CHECK(obs.Validate().ok());
  obs.occupied_threshold = 1e30f;
  CHECK(obs.Validate() == Status::OutOfRange());
  obs = ObservationParams();
  obs.free_offset_cells = 1e30f;
  CHECK(obs.Validate() == Status::OutOfRange());
  MapUpdateParams upd;
  CHECK(upd.Validate().ok());
  upd.usable_range = 1e30f;
  CHECK(upd.Validate() == Status::OutOfRange());
  upd = MapUpdateParams();
  upd.max_free_range = 1e30f;
  CHECK(upd.Validate() == Status::OutOfRange());
}

TEST_CASE("GridSlam Init rejects --range-max/--usable-range 1e30 and --map-size 1e9") {
  using Config = GridSlamConfig<2, 91, 16, 64, 256, 10, 2>;
  static GridSlam<Config> slam;
  GridSlamParams params;
  params.particles = 2;
  params.map = GridGeometry::Centered(0.0f, 0.0f, 6.4f, 6.4f, 0.05f);
  params.look_ahead.localisation_particles = 1;
  params.look_ahead.steps = 0;
  REQUIRE(slam.Init(params, Se2f(0.0f, 0.0f, 0.0f)).ok());
  GridSlamParams bad = params;
  bad.observation.usable_range = 1e30f;
  bad.map_update.usable_range = 1e30f;
  CHECK(slam.Init(bad, Se2f(0.0f, 0.0f, 0.0f)) == Status::OutOfRange());
  bad = params;
  bad.map = GridGeometry::Centered(0.0f, 0.0f, 1e9f, 1e9f, 0.05f);
  CHECK(!slam.Init(bad, Se2f(0.0f, 0.0f, 0.0f)).ok());
  bad = params;
  bad.map = GridGeometry::Centered(0.0f, 0.0f, 6.4f, 6.4f, 0.0f);
  CHECK(!slam.Init(bad, Se2f(0.0f, 0.0f, 0.0f)).ok());
}

TEST_CASE("A pose far outside the map: likelihood of an unknown map, no update, no overflow") {
  static test::RoomMap m;
  ObservationParams obs;
  const Se2f truth(2.2f, 1.7f, 0.3f);
  test::Build(&m, truth, obs);
  REQUIRE(m.beam_count > 100);
  const Span<const BeamEndpoint> beams = m.endpoints();
  test::NoHeapScope guard;
  // 50 m away is outside the 6.4 m map: every beam gets the floor. 1e29 m and 3e9 cells must
  // give the same (before: FloorToInt cast beyond int range).
  const float outside = EndpointLogLikelihood(m.grid, Se2f(50.0f, 50.0f, 0.0f), beams, obs);
  CHECK(EndpointLogLikelihood(m.grid, Se2f(1e29f, -1e29f, 0.0f), beams, obs) ==
        doctest::Approx(outside));
  CHECK(EndpointLogLikelihood(m.grid, Se2f(1.6e8f, 0.0f, 1.0f), beams, obs) ==
        doctest::Approx(outside));
  // Integrating a scan from there touches nothing and allocates no patch.
  const int before = m.grid.AllocatedPatches();
  const std::int8_t sample = m.grid.LogOddsQ(40, 40);
  MapUpdateParams upd;
  CHECK(IntegrateScan(m.grid, Se2f(1e29f, 1e29f, 0.0f), m.scan.view(), upd).ok());
  CHECK(IntegrateScan(m.grid, Se2f(-1.6e8f, 0.0f, 0.0f), m.scan.view(), upd).ok());
  CHECK(m.grid.AllocatedPatches() == before);
  CHECK(m.grid.LogOddsQ(40, 40) == sample);
}

}  // namespace
}  // namespace rbslam
