// LineReader over gzip input: an even first byte gzips the rest (valid streams: the line logic
// behind inflate); an odd one writes the gzip magic + the rest raw (corrupt / truncated streams).
#include <cstring>
#include <memory>
#include <vector>

#include "fuzz_support.h"
#include "rbslam/port_file/line_reader.h"

using rbslam::port_file::LineReader;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static auto reader = std::make_unique<LineReader>();
  if (size == 0) return 0;
  static std::vector<std::uint8_t> bytes;
  if ((data[0] & 1) == 0) {
    rbslam::fuzz::Gzip(data + 1, size - 1, &bytes);
  } else {
    bytes.assign({0x1f, 0x8b});
    bytes.insert(bytes.end(), data + 1, data + size);
  }
  if (!reader->Open(rbslam::fuzz::Text(bytes.data(), bytes.size(), "lines.txt.gz")).ok()) {
    return 0;
  }
  while (reader->Next().ok()) {
    if (reader->length() >= LineReader::kMaxLineBytes) std::abort();
    if (std::strlen(reader->line()) != reader->length()) std::abort();
  }
  reader->Close();
  return 0;
}
