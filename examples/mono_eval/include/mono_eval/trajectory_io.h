// TUM RGB-D benchmark trajectory files (Sturm et al., IROS 2012): one pose per line,
//   timestamp tx ty tz qx qy qz qw
// (seconds; the position [m] and the Hamilton unit quaternion of world_T_body, scalar last),
// separated by spaces or tabs; blank lines and lines starting with '#' are ignored.
// Hosted (std::vector, std::string). Errors carry "file:line: reason".
#pragma once

#include <string>
#include <vector>

#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"

namespace rbslam::mono_eval {

/// One timestamped pose.
struct StampedPose {
  double timestamp_s = 0.0;  ///< [s]
  Se3d world_T_body;         ///< body (camera) pose in the trajectory's world frame [m]
};

/// Reads a TUM trajectory. Every data row must hold exactly 8 finite numbers, a quaternion of
/// norm within 1e-2 of 1 (it is then normalised) and a timestamp greater than the previous
/// row's. Errors (then *poses is left unchanged and *error = "path:line: reason"):
///  * kUnavailable: the file cannot be opened ("path: cannot open");
///  * kInvalidArgument: a bad row (wrong count, not a number, trailing text, NaN/inf,
///    not a unit quaternion, timestamp not increasing);
///  * kDataLoss: a line of 4095 characters or more or a read error.
/// An empty file (no data rows) is not an error: *poses is empty.
Status ReadTumTrajectory(const char* path, std::vector<StampedPose>* poses, std::string* error);

/// Writes a TUM trajectory (timestamps with 6 decimals, positions and quaternions with 9),
/// with an optional '#' comment line first. kUnavailable when the file cannot be written.
Status WriteTumTrajectory(const char* path, const std::vector<StampedPose>& poses,
                          const char* comment = nullptr);

}  // namespace rbslam::mono_eval
