// CARMEN logs through LogScanStream (CarmenReader + the odometry chain), both odometry modes.
#include <cmath>
#include <memory>

#include "fuzz_support.h"
#include "rbslam/port_file/log_scan_stream.h"

using namespace rbslam::port_file;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto stream = std::make_unique<LogScanStream>();
  static auto scan = std::make_unique<LogScan>();
  LogScanStream::Options o;
  o.format = LogFormat::kCarmen;
  o.carmen_odometry = (size > 0 && (data[size - 1] & 1)) ? CarmenOdometry::kOdomChain
                                                        : CarmenOdometry::kLaserOdomFields;
  if (!stream->Open(rbslam::fuzz::Text(data, size, "fuzz.log"), o).ok()) return 0;
  while (stream->Next(scan.get()).ok()) {
    if (scan->num_beams > kMaxLogBeams) std::abort();
    for (std::uint16_t i = 0; i < scan->num_beams; ++i) {
      if (!std::isfinite(scan->ranges_m[i])) std::abort();  // the reader rejects NaN/inf
    }
  }
  return 0;
}
