// Helpers shared by the libFuzzer targets. Every target reads its input from memory
// (TextSource::Memory: the readers' own code, as for a file, without a file system round trip).
#pragma once

#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "rbslam/port_file/text_source.h"

namespace rbslam::fuzz {

/// The input as a text source called `name` (the name picks formats by extension, e.g. ".dat").
inline port_file::TextSource Text(const std::uint8_t* data, std::size_t size, const char* name) {
  return port_file::TextSource::Memory(data, size, name);
}

/// The bytes gzip-compressed into *out (a valid gzip stream whose content is the input); aborts
/// if zlib fails (a broken harness, not a finding). One deflate state per process, reset per
/// input (its 256 KB are not allocated again for every run).
inline void Gzip(const std::uint8_t* data, std::size_t size, std::vector<std::uint8_t>* out) {
  static z_stream* const z = [] {
    auto* s = new z_stream{};
    if (deflateInit2(s, 1, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) std::abort();
    return s;
  }();
  if (deflateReset(z) != Z_OK) std::abort();
  out->resize(deflateBound(z, static_cast<uLong>(size)) + 32);
  z->next_in = const_cast<Bytef*>(data);
  z->avail_in = static_cast<uInt>(size);
  z->next_out = out->data();
  z->avail_out = static_cast<uInt>(out->size());
  if (deflate(z, Z_FINISH) != Z_STREAM_END) std::abort();
  out->resize(z->total_out);
}

}  // namespace rbslam::fuzz
