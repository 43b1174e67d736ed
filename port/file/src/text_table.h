// Helpers for the small text tables of the image data sets (internal to port_file): a line loop
// that skips blank and '#' lines, a field splitter (CSV or whitespace) with strict number
// parsing. Errors carry the file and the 1-based line (ReadError).
#pragma once

#include <cfloat>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "rbslam/base/status.h"
#include "rbslam/port_file/line_reader.h"
#include "rbslam/port_file/parse_number.h"
#include "rbslam/port_file/read_error.h"

namespace rbslam::port_file::internal {

/// Strict decimal / floating-point parse of a whole field (no trailing characters), finite only
/// (parse_number.h: also false for a magnitude beyond double, or a denormal).
inline bool ParseDouble(const char* s, double* out) {
  return port_file::ParseDouble(s, -DBL_MAX, DBL_MAX, out) == NumberError::kOk;
}

/// Strict base-10 integer parse of a whole field; false on overflow.
inline bool ParseInt64(const char* s, std::int64_t* out) {
  return port_file::ParseInt64(s, INT64_MIN, INT64_MAX, out) == NumberError::kOk;
}

/// Splits a line into fields: separated by `separator` (e.g. ',') and trimmed, or by runs of
/// whitespace when `separator` is '\0'. Fields point into an internal copy.
class Fields {
 public:
  Fields(const char* line, char separator) : copy_(line) {
    char* p = &copy_[0];
    if (separator == '\0') {
      for (;;) {
        while (*p == ' ' || *p == '\t' || *p == '\r') ++p;
        if (*p == '\0') break;
        fields_.push_back(p);
        while (*p != '\0' && *p != ' ' && *p != '\t' && *p != '\r') ++p;
        if (*p == '\0') break;
        *p++ = '\0';
      }
      return;
    }
    for (;;) {
      char* end = std::strchr(p, separator);
      if (end != nullptr) *end = '\0';
      fields_.push_back(Trim(p));
      if (end == nullptr) break;
      p = end + 1;
    }
  }
  [[nodiscard]] std::size_t size() const { return fields_.size(); }
  const char* operator[](std::size_t i) const { return fields_[i]; }

 private:
  static char* Trim(char* s) {
    while (*s == ' ' || *s == '\t') ++s;
    char* e = s + std::strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r')) *--e = '\0';
    return s;
  }
  std::string copy_;
  std::vector<char*> fields_;
};

/// Calls `fn(const char* line, std::uint32_t line_number, ReadError* error) -> Status` for every
/// line of `source` that is not blank and does not start with '#' (after spaces); `line` keeps its
/// leading spaces. Stops at the
/// first error. `error->file` is `source.name()` (which must outlive the error).
template <typename Fn>
Status ForEachDataLine(const TextSource& source, ReadError* error, Fn fn) {
  auto reader = std::make_unique<LineReader>();  // 16 KB: not on the stack
  Status s = reader->Open(source);
  if (!s.ok()) {
    *error = reader->error();
    return s;
  }
  for (;;) {
    s = reader->Next();
    if (s == Status::NotFound()) break;
    if (!s.ok()) {
      *error = reader->error();
      return s;
    }
    const char* first = reader->line();
    while (*first == ' ' || *first == '\t') ++first;
    if (*first == '\0' || *first == '#' || *first == '\r') continue;
    error->Clear();
    error->file = source.name();
    s = fn(reader->line(), reader->line_number(), error);  // with its indentation
    if (!s.ok()) return s;
  }
  error->Clear();
  error->file = source.name();
  return Status::Ok();
}

}  // namespace rbslam::port_file::internal
