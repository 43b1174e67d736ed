// The two-view correspondence file (ReadMatches), default and image-sized bounds.
#include <cmath>
#include <vector>

#include "fuzz_support.h"
#include "rbslam/port_file/matches_reader.h"

using namespace rbslam::port_file;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static std::vector<PixelMatch> matches;
  MatchesReaderOptions o;
  if (size > 0 && (data[size - 1] & 1)) {
    o.x_min = -10.0f;
    o.x_max = 330.0f;
    o.y_min = -10.0f;
    o.y_max = 250.0f;
    o.min_matches = 1;
  }
  ReadError error;
  const rbslam::Status s = ReadMatches(rbslam::fuzz::Text(data, size, "matches.txt"), o, &matches, &error);
  if (matches.size() > o.max_matches) std::abort();
  for (const PixelMatch& m : matches) {
    if (!(m.x1 >= o.x_min && m.x1 <= o.x_max && m.x2 >= o.x_min && m.x2 <= o.x_max &&
          m.y1 >= o.y_min && m.y1 <= o.y_max && m.y2 >= o.y_min && m.y2 <= o.y_max)) {
      std::abort();  // NaN included
    }
  }
  if (!s.ok() && error.reason[0] == '\0') std::abort();  // every error says why
  return 0;
}
