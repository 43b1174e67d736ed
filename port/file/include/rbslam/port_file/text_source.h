// TextSource: where a text reader reads from: a file, or bytes already in memory (a log baked
// into a unit test, a buffer received over a link, a fuzzer's input). Plain text and gzip are
// accepted in both cases and read by the same code (LineReader: zlib's gz* functions), so a
// memory source is parsed exactly as the file with the same bytes would be.
//
//   LogScanStream stream;
//   static const char kLog[] = "FLASER 3 1 1 1 0 0 0 0 0 0 1.0 host 1.0\n";
//   stream.Open(TextSource::Memory(kLog, sizeof(kLog) - 1, "unit.log"));
//
// Every reader that takes a path takes a TextSource (a `const char*` path converts implicitly).
// The name stands for the file in messages (ReadError::file, "name:line: ...") and in format
// choices made from the name (LogScanStream's ".dat" -> BreezySLAM). Neither the name nor the
// bytes are owned: both must outlive the reader's Open() (the bytes are copied there, into an
// anonymous in-memory file: memfd_create on Linux, tmpfile() elsewhere) and the name must
// outlive every ReadError that refers to it.
// Size: 32 bytes (two pointers, a size, a flag).
#pragma once

#include <cstddef>
#include <cstdint>

namespace rbslam::port_file {

class TextSource {
 public:
  /// A file (plain or gzip) at `path`. Implicit on purpose: every `Open(path)` keeps working.
  TextSource(const char* path) : name_(path) {}  // NOLINT(google-explicit-constructor)

  /// `size` bytes at `data` (plain text or a gzip stream), called `name` in messages.
  /// `data` may be null when `size` is 0 (an empty text).
  static TextSource Memory(const void* data, std::size_t size, const char* name = "<memory>") {
    TextSource s(name);
    s.data_ = static_cast<const std::uint8_t*>(data);
    s.size_ = size;
    s.in_memory_ = true;
    return s;
  }

  /// The path, or the memory source's name.
  [[nodiscard]] const char* name() const { return name_; }
  [[nodiscard]] bool in_memory() const { return in_memory_; }
  [[nodiscard]] const std::uint8_t* data() const { return data_; }  ///< Memory bytes.
  [[nodiscard]] std::size_t size() const { return size_; }          ///< [B] memory bytes.

 private:
  const char* name_ = "";                 ///< Path or name (not owned).
  const std::uint8_t* data_ = nullptr;    ///< Memory bytes (not owned; null for a file).
  std::size_t size_ = 0;                  ///< [B] number of memory bytes.
  bool in_memory_ = false;                ///< True for Memory(), false for a path.
};
static_assert(sizeof(TextSource) <= 32, "TextSource budget");

}  // namespace rbslam::port_file
