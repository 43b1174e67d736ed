// BreezySLAM .dat logs through LogScanStream. The first byte picks the beams per line (682, the
// data set's, or a few, so that short inputs reach the range and encoder fields).
#include <cmath>
#include <memory>

#include "fuzz_support.h"
#include "rbslam/port_file/log_scan_stream.h"

using namespace rbslam::port_file;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto stream = std::make_unique<LogScanStream>();
  static auto scan = std::make_unique<LogScan>();
  if (size == 0) return 0;
  static const std::uint16_t kBeams[4] = {682, 1, 3, 8};
  LogScanStream::Options o;
  o.format = LogFormat::kBreezy;
  o.breezy.num_beams = kBeams[data[0] & 3];
  if (o.breezy.num_beams != 682) o.breezy.detection_margin = 0;
  if (!stream->Open(rbslam::fuzz::Text(data + 1, size - 1, "fuzz.dat"), o).ok()) return 0;
  while (stream->Next(scan.get()).ok()) {
    if (!std::isfinite(scan->odometry_increment.x) || !std::isfinite(scan->odometry_pose.theta)) {
      std::abort();
    }
  }
  return 0;
}
