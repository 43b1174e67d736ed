// The evaluator's landmark rows (examples/mono_eval: 3 or 12 numbers a line, the covariance
// symmetric); an error must say where and why, and what is read must be finite.
#include <cmath>
#include <cstdlib>
#include <string>
#include <vector>

#include "fuzz_support.h"
#include "mono_eval/landmark_io.h"

using rbslam::mono_eval::Landmark;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::vector<Landmark> landmarks;
  static std::string error;
  landmarks.clear();
  error.clear();
  const rbslam::Status s =
      rbslam::mono_eval::ReadLandmarks(rbslam::fuzz::Text(data, size, "landmarks.txt"), &landmarks, &error);
  if (!s.ok()) {
    if (error.empty() || !landmarks.empty()) std::abort();  // a message, and nothing kept
    return 0;
  }
  for (const Landmark& l : landmarks) {
    if (!l.position.allFinite() || !l.covariance.allFinite()) std::abort();
    if (!l.has_covariance && !l.covariance.isZero()) std::abort();
  }
  return 0;
}
