// LineReader over the input bytes as they are (gzip magic included: zlib decides).
#include <cstring>
#include <memory>

#include "fuzz_support.h"
#include "rbslam/port_file/line_reader.h"

using rbslam::port_file::LineReader;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto reader = std::make_unique<LineReader>();
  if (!reader->Open(rbslam::fuzz::Text(data, size, "lines.txt")).ok()) return 0;
  const bool gzip = size >= 2 && data[0] == 0x1f && data[1] == 0x8b;
  std::size_t total = 0;
  while (reader->Next().ok()) {
    // Invariants: the reported length is the string's, no NUL inside, within the limit.
    if (reader->length() >= LineReader::kMaxLineBytes) std::abort();
    if (std::strlen(reader->line()) != reader->length()) std::abort();
    total += reader->length() + 1;
    if (!gzip && total > size + 1) std::abort();  // never more text than plain input
  }
  reader->Close();
  return 0;
}
