// Landmark text files for plots: one landmark per line, '#' comments and blank lines ignored,
//   x y z                                   (position [m])
//   x y z c11 c12 c13 c21 c22 c23 c31 c32 c33   (position [m] + 3x3 covariance [m^2], row-major)
// Read through port_file's LineReader (plain or gzip, a file or TextSource::Memory), every number
// through its checked parser (parse_number.h). Hosted (std::vector, std::string). Errors carry
// "file:line: reason".
#pragma once

#include <string>
#include <vector>

#include "rbslam/base/status.h"
#include "rbslam/geometry/types.h"
#include "rbslam/port_file/text_source.h"

namespace rbslam::mono_eval {

struct Landmark {
  Vec3d position = Vec3d::Zero();      ///< [m]
  Mat3d covariance = Mat3d::Zero();    ///< [m^2] (valid when has_covariance)
  bool has_covariance = false;         ///< the row had 12 numbers
};

/// kUnavailable: cannot open ("name: cannot open file"). kDataLoss ("name:line: reason"): a row
/// without 3 or 12 numbers, a value that is not a number / not finite / out of range for a
/// double, a covariance that is not symmetric (|c_ij - c_ji| > 1e-9 (1 + |c_ij|)), a line over
/// 16383 characters, a NUL byte, a corrupt gzip stream. *landmarks unchanged on error.
Status ReadLandmarks(const port_file::TextSource& source, std::vector<Landmark>* landmarks,
                     std::string* error);

/// Writes the 3- or 12-number rows (12 when has_covariance), with an optional comment line.
Status WriteLandmarks(const char* path, const std::vector<Landmark>& landmarks,
                      const char* comment = nullptr);

}  // namespace rbslam::mono_eval
