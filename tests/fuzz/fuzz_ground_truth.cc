// Ground-truth / trajectory readers: the first byte picks TUM, EuRoC or Tsukuba (with its raw
// lines); the rest is the file.
#include <cmath>
#include <vector>

#include "fuzz_support.h"
#include "rbslam/port_file/trajectory_reader.h"

using namespace rbslam::port_file;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::vector<StampedPose> poses;
  static std::vector<TsukubaRawPose> raw;
  if (size == 0) return 0;
  const auto text = rbslam::fuzz::Text(data + 1, size - 1, "groundtruth.txt");
  ReadError error;
  poses.clear();
  rbslam::Status s;
  switch (data[0] % 3) {
    case 0: s = ReadTumTrajectory(text, &poses, &error); break;
    case 1: s = ReadEurocGroundTruth(text, &poses, &error); break;
    default: s = ReadTsukubaGroundTruth(text, &poses, &error, 0.04, &raw); break;
  }
  double last = -INFINITY;
  for (const StampedPose& p : poses) {
    if (!std::isfinite(p.timestamp_s) || p.timestamp_s < last) std::abort();
    last = p.timestamp_s;
    if (!p.world_T_camera.translation().allFinite()) std::abort();
  }
  if (!s.ok() && error.reason[0] == '\0') std::abort();
  return 0;
}
