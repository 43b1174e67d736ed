// Record counts of the real logs in RBSLAM_DATA_DIR (or ../shared/data); skipped when absent.
#include <doctest/doctest.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "rbslam/port_file/log_scan_stream.h"
#include "test_files.h"

using rbslam::Status;
using namespace rbslam::port_file;

namespace {
std::string DataPath(const char* rel) {
  return rbslam::test::SharedDataPath(rel);
}

/// Scans in a log, or -1 when the file is absent.
int CountScans(const char* rel, LogScan* first, LogScan* last) {
  const std::string path = DataPath(rel);
  if (path.empty()) {
    MESSAGE("skipping: ", rel, " not found (set RBSLAM_DATA_DIR)");
    return -1;
  }
  auto stream = std::make_unique<LogScanStream>();
  REQUIRE(stream->Open(path.c_str()).ok());
  int n = 0;
  Status s;
  auto scan = std::make_unique<LogScan>();
  while ((s = stream->Next(scan.get())).ok()) {
    if (n == 0) *first = *scan;
    ++n;
  }
  *last = *scan;
  INFO(stream->error().reason);
  CHECK(s == Status::NotFound());
  return n;
}
}  // namespace

TEST_CASE("Real logs: Intel 910 FLASER, exp1 756 scans, exp2 641 scans") {
  auto first = std::make_unique<LogScan>();
  auto last = std::make_unique<LogScan>();
  const int intel = CountScans("carmen/intel-corrected.log.gz", first.get(), last.get());
  if (intel >= 0) {
    CHECK(intel == 910);
    CHECK(first->num_beams == 180);
    CHECK(first->line == 175);
    CHECK(first->reference_pose.x == doctest::Approx(0.600266));
    // Recovered raw odometry drifts away from the corrected reference trajectory.
    CHECK(std::abs(last->odometry_pose.x - last->reference_pose.x) +
              std::abs(last->odometry_pose.y - last->reference_pose.y) > 0.1);
  }
  const int exp1 = CountScans("breezyslam/exp1.dat", first.get(), last.get());
  if (exp1 >= 0) CHECK(exp1 == 756);
  const int exp2 = CountScans("breezyslam/exp2.dat", first.get(), last.get());
  if (exp2 >= 0) {
    CHECK(exp2 == 641);
    CHECK(first->num_beams == 682);
    CHECK(last->timestamp_s - first->timestamp_s == doctest::Approx(63.2).epsilon(0.01));
  }
}

TEST_CASE("Real logs: exp2 encoder path with BreezySLAM's conversion") {
  // The scan-matched path of exp2 is ~44 m (rbslam_grid, SMP-30, wide motion prior); the
  // default conversion gives 44.5 m, the textbook one half of it.
  const std::string path = DataPath("breezyslam/exp2.dat");
  if (path.empty()) {
    MESSAGE("skipping: breezyslam/exp2.dat not found (set RBSLAM_DATA_DIR)");
    return;
  }
  for (const double scale : {2.0, 1.0}) {
    auto stream = std::make_unique<LogScanStream>();
    LogScanStream::Options o;
    o.breezy.arc_scale = scale;
    REQUIRE(stream->Open(path.c_str(), o).ok());
    auto scan = std::make_unique<LogScan>();
    double length = 0.0;
    while (stream->Next(scan.get()).ok()) {
      length += std::hypot(scan->odometry_increment.x, scan->odometry_increment.y);
    }
    CAPTURE(scale);
    CHECK(length == doctest::Approx(22.3 * scale).epsilon(0.02));
  }
}
