// ReadMatches: the two-view correspondence file of rbslam_two_view (and the files
// rbslam_two_view_synth writes), read through LineReader (plain or gzip).
//
// Format: one match per line, "x1 y1 x2 y2" in pixels (image 1, then image 2), separated by
// spaces or tabs; '#' starts a comment (to the end of the line); blank lines are ignored.
// Every value goes through ParseFloat (parse_number.h) and must lie inside the options' pixel
// bounds; a NUL byte, an over-long line, a missing, extra, malformed, NaN/inf, too large or
// too tiny (float denormal) value, more than max_matches or fewer than min_matches matches is an
// error naming the file, the 1-based line (0 for the match count) and the value.
// Storage: the caller's std::vector (cleared first; reserved to max_matches); the reader's own
// ~16 KB line buffer lives on the heap for the duration of the call.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rbslam/port_file/read_error.h"
#include "rbslam/port_file/text_source.h"

namespace rbslam::port_file {

/// One correspondence [px] and the line it came from.
struct PixelMatch {
  float x1 = 0.0f;         ///< [px] image 1, column.
  float y1 = 0.0f;         ///< [px] image 1, row.
  float x2 = 0.0f;         ///< [px] image 2, column.
  float y2 = 0.0f;         ///< [px] image 2, row.
  std::uint32_t line = 0;  ///< 1-based line number in the file.
};

struct MatchesReaderOptions {
  std::size_t min_matches = 5;   ///< Fewer is an error (kFailedPrecondition).
  std::size_t max_matches = 64;  ///< More is an error (kOutOfRange).
  float x_min = -1e6f;           ///< [px] smallest accepted x1, x2.
  float x_max = 1e6f;            ///< [px] largest accepted x1, x2.
  float y_min = -1e6f;           ///< [px] smallest accepted y1, y2.
  float y_max = 1e6f;            ///< [px] largest accepted y1, y2.
};

/// Reads every match of `source` (a path, or TextSource::Memory) into *out. Ok, or an error with
/// *error filled (error->file is source.name(), not owned): kUnavailable (cannot open),
/// kDataLoss (NUL byte, over-long line, corrupt gzip), kInvalidArgument (malformed / missing / extra / non-finite value, bad options),
/// kOutOfRange (value outside the bounds or not representable as a float, too many matches),
/// kFailedPrecondition (too few matches). *out holds the matches read before the error.
Status ReadMatches(const TextSource& source, const MatchesReaderOptions& options,
                   std::vector<PixelMatch>* out, ReadError* error);

}  // namespace rbslam::port_file
