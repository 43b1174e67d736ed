#include "rbslam/port_file/matches_reader.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

#include "rbslam/port_file/line_reader.h"
#include "rbslam/port_file/parse_number.h"
#include "tokenizer.h"

namespace rbslam::port_file {
namespace {

bool FiniteOrdered(float lo, float hi) { return std::isfinite(lo) && std::isfinite(hi) && lo <= hi; }

/// Parses value k (0..3) of a match into *v; on failure fills *error and returns its status.
Status ParseValue(const char* begin, std::size_t len, int k, float lo, float hi,
                  std::uint32_t line, float* v, ReadError* error) {
  const NumberError e = ParseFloat(begin, len, lo, hi, v);
  if (e == NumberError::kOk) return Status::Ok();
  const int shown = static_cast<int>(len < 24 ? len : 24);
  static const char* const kNames[4] = {"x1", "y1", "x2", "y2"};
  if (e == NumberError::kOutOfRange) {
    double d = 0.0;
    const bool tiny = ParseDouble(begin, len, static_cast<double>(lo), static_cast<double>(hi),
                                  &d) == NumberError::kOk;
    if (tiny) {
      return error->Set(Status::OutOfRange(), line, "%s '%.*s' is too tiny for a float", kNames[k],
                        shown, begin);
    }
    return error->Set(Status::OutOfRange(), line, "%s '%.*s' is out of range [%g, %g] px",
                      kNames[k], shown, begin, static_cast<double>(lo), static_cast<double>(hi));
  }
  return error->Set(Status::InvalidArgument(), line, "%s '%.*s' %s", kNames[k], shown, begin,
                    NumberErrorName(e));
}

}  // namespace

Status ReadMatches(const TextSource& source, const MatchesReaderOptions& options,
                   std::vector<PixelMatch>* out, ReadError* error) {
  out->clear();
  error->Clear();
  error->file = source.name();
  if (!FiniteOrdered(options.x_min, options.x_max) ||
      !FiniteOrdered(options.y_min, options.y_max) || options.max_matches == 0 ||
      options.min_matches > options.max_matches || options.max_matches > (1U << 24)) {
    return error->Set(Status::InvalidArgument(), 0, "bad matches reader options");
  }
  out->reserve(options.max_matches);
  auto lines = std::make_unique<LineReader>();  // 16 KB: not on the stack
  if (!lines->Open(source).ok()) {
    *error = lines->error();
    return error->status;
  }
  std::string text;
  for (;;) {
    const Status s = lines->Next();
    if (s == Status::NotFound()) break;
    if (!s.ok()) {
      *error = lines->error();
      return s;
    }
    const std::uint32_t line = lines->line_number();
    text.assign(lines->line(), lines->length());
    const std::size_t hash = text.find('#');
    if (hash != std::string::npos) text.resize(hash);
    internal::Tokenizer tok(text.c_str());
    if (tok.AtEnd()) continue;  // blank or comment
    float v[4] = {};
    for (int k = 0; k < 4; ++k) {
      const char* begin = nullptr;
      std::size_t len = 0;
      if (!tok.Token(&begin, &len)) {
        return error->Set(Status::InvalidArgument(), line,
                          "expected 4 numbers 'x1 y1 x2 y2', found %d", k);
      }
      const bool is_x = (k % 2) == 0;
      RBSLAM_TRY(ParseValue(begin, len, k, is_x ? options.x_min : options.y_min,
                            is_x ? options.x_max : options.y_max, line, &v[k], error));
    }
    const char* extra = nullptr;
    std::size_t extra_len = 0;
    if (tok.Token(&extra, &extra_len)) {
      return error->Set(Status::InvalidArgument(), line, "unexpected text after 4 numbers: '%.*s'",
                        static_cast<int>(extra_len < 20 ? extra_len : 20), extra);
    }
    if (out->size() == options.max_matches) {
      return error->Set(Status::OutOfRange(), line, "too many matches (at most %zu)",
                        options.max_matches);
    }
    out->push_back(PixelMatch{v[0], v[1], v[2], v[3], line});
  }
  if (out->size() < options.min_matches) {
    return error->Set(Status::FailedPrecondition(), 0, "too few matches: %zu (at least %zu)",
                      out->size(), options.min_matches);
  }
  return Status::Ok();
}

}  // namespace rbslam::port_file
