// EuRoC side files: the first byte picks the IMU csv (ReadEurocImu) or a camera sensor.yaml
// (ReadEurocSensorYaml); the rest is the file.
#include <cmath>
#include <vector>

#include "fuzz_support.h"
#include "rbslam/port_file/euroc_source.h"

using namespace rbslam::port_file;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::vector<ImuSample> samples;
  if (size == 0) return 0;
  const auto text = rbslam::fuzz::Text(data + 1, size - 1, "fuzz.txt");
  ReadError error;
  rbslam::Status s;
  if (data[0] & 1) {
    samples.clear();
    s = ReadEurocImu(text, &samples, &error);
  } else {
    EurocCameraInfo info;
    s = ReadEurocSensorYaml(text, &info, &error);
    if (s.ok() && !(info.camera.fx() > 0.0f)) std::abort();
  }
  if (!s.ok() && error.reason[0] == '\0') std::abort();
  return 0;
}
