// LineReader: reads a text one line at a time into a fixed buffer, through zlib's gz* functions,
// so gzip-compressed and plain text are read the same way, from a file or from memory
// (TextSource::Memory: the bytes go into an anonymous in-memory file, read as a file is). Counts
// lines (1-based).
// Limit: a line may hold up to kMaxLineBytes bytes including its '\n' (so kMaxLineBytes - 1
// characters, a trailing '\r' among them); a longer line is kDataLoss "line longer than ...".
// A NUL byte anywhere in a line is kDataLoss "NUL byte at column c" (a binary file, /dev/zero):
// the length is what zlib read, never strlen().
// Size: ~16 KB (the line buffer) + a few pointers; zlib allocates its own buffers and inflate
// state on Open (the buffers are 128 KB for a file, no larger than needed for a memory source).
#pragma once

#include <cstddef>
#include <cstdint>

#include "rbslam/port_file/read_error.h"
#include "rbslam/port_file/text_source.h"

namespace rbslam::port_file {

class LineReader {
 public:
  static constexpr std::size_t kMaxLineBytes = 16384;  ///< Longest accepted line incl. '\n' [B].

  LineReader() = default;
  ~LineReader();
  LineReader(const LineReader&) = delete;
  LineReader& operator=(const LineReader&) = delete;

  /// Opens a file path or memory bytes (gzip or plain text); error().file is source.name().
  /// On failure fills `error()` with kUnavailable ("cannot open file", or for memory "cannot
  /// create an in-memory file").
  Status Open(const TextSource& source);
  void Close();
  [[nodiscard]] bool is_open() const { return file_ != nullptr; }

  /// Reads the next line (without the trailing newline / CR) into line().
  /// kNotFound at end of file; kDataLoss for an over-long line, a NUL byte or a corrupt gzip
  /// stream (error() has the line and the reason).
  Status Next();

  [[nodiscard]] const char* line() const { return buffer_; }
  [[nodiscard]] std::size_t length() const { return length_; }
  [[nodiscard]] std::uint32_t line_number() const { return line_number_; }
  /// True if the last line read ended at end of file without a newline (possibly truncated).
  [[nodiscard]] bool last_line_unterminated() const { return unterminated_; }
  ReadError& error() { return error_; }
  [[nodiscard]] const ReadError& error() const { return error_; }

 private:
  void* file_ = nullptr;  ///< gzFile (kept opaque so zlib.h stays out of the header).
  char buffer_[kMaxLineBytes + 1] = {};  ///< The line and its NUL terminator.
  std::size_t length_ = 0;
  std::uint32_t line_number_ = 0;
  bool unterminated_ = false;
  ReadError error_;
};

}  // namespace rbslam::port_file
