// Trajectory files for the evaluator: TUM RGB-D (Sturm et al., IROS 2012), one pose per line,
//   timestamp tx ty tz qx qy qz qw
// (seconds; the position [m] and the Hamilton unit quaternion of world_T_body, scalar last),
// separated by spaces or tabs; blank lines and lines starting with '#' are ignored. The EuRoC
// and New Tsukuba ground truths are read too (TrajectoryFormat).
// Reading goes through port_file (trajectory_reader.h: LineReader, so plain or gzip, a file or
// TextSource::Memory; every number through the checked parser of parse_number.h), with the
// evaluator's two rules on top, which port_file's readers do not have:
//  * timestamps strictly increase (association needs one pose per time and sweeps in order;
//    port_file accepts equal ones);
//  * a file without any pose is not an error (*poses empty; the evaluator then reports too few
//    associated poses), where port_file says NotFound.
// Hosted (std::vector, std::string). Errors carry "file:line: reason".
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/port_file/text_source.h"

namespace rbslam::mono_eval {

/// One timestamped pose.
struct StampedPose {
  double timestamp_s = 0.0;  ///< [s]
  Se3d world_T_body;         ///< body (camera) pose in the trajectory's world frame [m]
};

enum class TrajectoryFormat : std::uint8_t {
  kTum,      ///< timestamp tx ty tz qx qy qz qw
  kEuroc,    ///< EuRoC state_groundtruth_estimate0/data.csv (world_T_body, ns timestamps)
  kTsukuba,  ///< New Tsukuba groundtruth.txt (timestamps: frame index * frame period)
};

/// Reads a trajectory in `format` (rows as port_file/trajectory_reader.h describes: a TUM row
/// holds exactly 8 finite numbers and a quaternion of norm within 1e-2 of 1, then normalised).
/// Errors (then *poses is left unchanged and *error = "name:line: reason", or "name: reason"):
///  * kUnavailable: the file cannot be opened ("name: cannot open file");
///  * kDataLoss: a bad row (wrong field count, a value that is not a number / not finite / out
///    of range, not a unit quaternion or rotation, a timestamp not after the previous row's), a
///    line over 16383 characters, a NUL byte, a corrupt gzip stream;
///  * kInvalidArgument: frame_period_s not finite and > 0 (Tsukuba).
Status ReadTrajectory(const port_file::TextSource& source, TrajectoryFormat format,
                      std::vector<StampedPose>* poses, std::string* error,
                      double frame_period_s = 1.0);

/// ReadTrajectory(source, TrajectoryFormat::kTum, poses, error).
Status ReadTumTrajectory(const port_file::TextSource& source, std::vector<StampedPose>* poses,
                         std::string* error);

/// Writes a TUM trajectory (timestamps with 6 decimals, positions and quaternions with 9),
/// with an optional '#' comment line first. kUnavailable when the file cannot be written.
Status WriteTumTrajectory(const char* path, const std::vector<StampedPose>& poses,
                          const char* comment = nullptr);

}  // namespace rbslam::mono_eval
