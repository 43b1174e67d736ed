// TextSource::Memory: a text in memory (plain or gzip) reads exactly as the file with the same
// bytes (lines, line numbers, flags, errors), names itself in errors, and reaches every reader.
#include "rbslam/port_file/text_source.h"

#include <doctest/doctest.h>
#include <unistd.h>
#include <zlib.h>

#include <memory>
#include <string>
#include <vector>

#include "rbslam/port_file/euroc_source.h"
#include "rbslam/port_file/line_reader.h"
#include "rbslam/port_file/log_scan_stream.h"
#include "rbslam/port_file/matches_reader.h"
#include "rbslam/port_file/trajectory_reader.h"
#include "test_files.h"

using rbslam::Status;
using namespace rbslam::port_file;
using namespace rbslam::test;

namespace {

/// Everything a LineReader reports for one text: each line with its number and flag, then the
/// status that ended it with its line and reason.
std::string Transcript(LineReader* r, const TextSource& source) {
  std::string out;
  Status s = r->Open(source);
  for (; s.ok(); s = r->Next()) {
    if (r->line_number() == 0) continue;  // just opened
    out += std::to_string(r->line_number()) + (r->last_line_unterminated() ? "u:" : ":") +
           std::string(r->line(), r->length()) + "\n";
  }
  out += std::string("end ") + rbslam::StatusCodeName(s.code()) + " line " +
         std::to_string(r->error().line) + " " + r->error().reason;
  return out;
}

std::string ManyLines(int n) {
  std::string text;
  for (int i = 0; i < n; ++i) text += "line " + std::to_string(i) + (i % 7 ? "\n" : " \r\n");
  return text;
}

std::string GzipBytes(const std::string& text) {
  const std::string path = TempPath("text_source.gz");
  WriteGz(path, text);
  std::string bytes = ReadAll(path);
  ::unlink(path.c_str());
  return bytes;
}

}  // namespace

TEST_CASE("TextSource: a memory text reads as the file with the same bytes, plain and gzip") {
  const std::string over(LineReader::kMaxLineBytes, 'o');
  const std::string texts[] = {
      "",
      "one\ntwo\n",
      "crlf\r\nlast without newline",
      "\n\n  indented\n",
      std::string("ab\n") + '\0' + "cd\n",
      "ok\n" + over + "\nafter\n",
      std::string(LineReader::kMaxLineBytes - 1, 'a') + "\nx\n",
      ManyLines(30000),  // ~300 KB: beyond zlib's 128 KB buffer
  };
  auto r = std::make_unique<LineReader>();
  const std::string path = TempPath("text_source.txt");
  for (const std::string& plain : texts) {
    const std::string gz = GzipBytes(plain);
    for (const std::string* bytes : {&plain, &gz}) {
      WriteText(path, *bytes);
      const std::string from_file = Transcript(r.get(), path.c_str());
      const std::string from_memory =
          Transcript(r.get(), TextSource::Memory(bytes->data(), bytes->size(), "mem.txt"));
      CAPTURE(from_file);
      CHECK(from_memory == from_file);
      CHECK(std::string(r->error().file) == "mem.txt");
    }
  }
  // Corrupt and truncated gzip: the same errors as from a file.
  const std::string gz = GzipBytes("alpha\nbeta\ngamma\n");
  std::string corrupt = gz;
  corrupt[corrupt.size() / 2] = static_cast<char>(corrupt[corrupt.size() / 2] ^ 0x55);
  const std::string broken[] = {gz.substr(0, gz.size() - 6), corrupt, gz.substr(0, 2)};
  for (const std::string& bytes : broken) {
    WriteText(path, bytes);
    const std::string from_file = Transcript(r.get(), path.c_str());
    CHECK(from_file.find("end NOT_FOUND") == std::string::npos);  // the file itself fails
    CHECK(Transcript(r.get(), TextSource::Memory(bytes.data(), bytes.size())) == from_file);
  }
  ::unlink(path.c_str());
}

TEST_CASE("TextSource: an empty memory text (null data) is a clean end of file") {
  auto r = std::make_unique<LineReader>();
  REQUIRE(r->Open(TextSource::Memory(nullptr, 0, "empty")).ok());
  CHECK(r->Next() == Status::NotFound());
  CHECK(r->line_number() == 0);
  // A path converts implicitly and keeps the file behaviour.
  const TextSource file("/nonexistent_dir/x.txt");
  CHECK_FALSE(file.in_memory());
  CHECK(r->Open(file) == Status::Unavailable());
  CHECK(std::string(r->error().file) == "/nonexistent_dir/x.txt");
}

TEST_CASE("TextSource: every reader takes memory and names it in its errors") {
  // LogScanStream: the name's ".dat" picks BreezySLAM, as a path's does.
  auto stream = std::make_unique<LogScanStream>();
  const std::string carmen = Flaser(3, 1.0, 0, 0, 0) + "\n" + Flaser(3, 1.0, 1, 0, 0, 2.0) + "\n";
  REQUIRE(stream->Open(TextSource::Memory(carmen.data(), carmen.size(), "unit.log")).ok());
  CHECK(stream->format() == LogFormat::kCarmen);
  auto scan = std::make_unique<LogScan>();
  REQUIRE(stream->Next(scan.get()).ok());
  REQUIRE(stream->Next(scan.get()).ok());
  CHECK(scan->num_beams == 3);
  CHECK(scan->reference_pose.x == doctest::Approx(1.0));
  CHECK(stream->Next(scan.get()) == Status::NotFound());
  const std::string dat = "1 2 3\n";
  REQUIRE(stream->Open(TextSource::Memory(dat.data(), dat.size(), "unit.dat")).ok());
  CHECK(stream->Next(scan.get()) == Status::DataLoss());  // a 3-field BreezySLAM line
  CHECK(stream->format() == LogFormat::kBreezy);
  CHECK(std::string(stream->error().file) == "unit.dat");
  CHECK(stream->error().line == 1);

  // TUM trajectory: a good file, then a bad row named name:line.
  std::vector<StampedPose> poses;
  ReadError error;
  const std::string tum = "# t x y z qx qy qz qw\n1.0 0 0 0 0 0 0 1\n2.0 1 0 0 0 0 0 1\n";
  REQUIRE(ReadTumTrajectory(TextSource::Memory(tum.data(), tum.size(), "gt.txt"), &poses, &error)
              .ok());
  REQUIRE(poses.size() == 2);
  CHECK(poses[1].world_T_camera.translation().x() == doctest::Approx(1.0));
  CHECK(poses[1].line == 3);
  const std::string bad = tum + "3.0 1 0 0 0 0 0\n";
  CHECK(ReadTumTrajectory(TextSource::Memory(bad.data(), bad.size(), "bad.txt"), &poses, &error) ==
        Status::DataLoss());
  CHECK(std::string(error.file) == "bad.txt");
  CHECK(error.line == 4);

  // Matches and the EuRoC IMU csv.
  std::vector<PixelMatch> matches;
  const std::string m = "1 2 3 4\n5 6 7 nan\n";
  CHECK_FALSE(
      ReadMatches(TextSource::Memory(m.data(), m.size(), "m.txt"), MatchesReaderOptions{},
                  &matches, &error)
          .ok());
  CHECK(std::string(error.file) == "m.txt");
  CHECK(error.line == 2);
  std::vector<ImuSample> imu;
  const std::string csv = "#t,wx,wy,wz,ax,ay,az\n10,0,0,0,0,0,9.8\n20,0,0,0,0,0,9.8\n";
  REQUIRE(ReadEurocImu(TextSource::Memory(csv.data(), csv.size(), "imu.csv"), &imu, &error).ok());
  REQUIRE(imu.size() == 2);
  CHECK(imu[1].timestamp_ns == 20);
  CHECK(imu[1].line == 3);
}
