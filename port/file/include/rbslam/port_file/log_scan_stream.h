// LogScanStream: one laser scan at a time from a CARMEN or BreezySLAM log, with the odometry
// increment of the LASER frame since the previous scan, ready for a grid SLAM filter.
//
// CARMEN odometry (CarmenOdometry):
//  * kOdomChain (default): increment_k = inverse(laser_pose_{k-1}) (+) last ODOM pose before
//    scan k. This recovers the raw odometry from "corrected" logs such as the Intel log, whose
//    ODOM chain restarts at each scan's corrected pose (see the data README); for raw logs it is
//    the usual odometry difference. With no ODOM line in between, the FLASER odom fields are used.
//  * kLaserOdomFields: increment_k = inverse(odom_{k-1}) (+) odom_k from the laser records.
//  The laser record's x y theta is kept as the reference pose (for Intel: the corrected pose).
// BreezySLAM: encoder counts -> axle motion (BreezyOdometryIncrement) -> laser frame
//  (inverse(O) * axle_increment * O, O = laser mount offset). Ranges of 0 (no return) and the
//  detection margins become "invalid" beams (range 0). Beam i bearing = -fov/2 + i fov/(n-1).
// Size: ~45 KB (both readers + one scan); keep it in static storage or on the heap of a host.
#pragma once

#include <cstdint>

#include "rbslam/port_file/breezy_reader.h"
#include "rbslam/port_file/carmen_reader.h"

namespace rbslam::port_file {

inline constexpr std::uint16_t kMaxLogBeams = 1081;

struct LogScan {
  std::uint32_t index = 0;             ///< 0-based scan number in the file.
  std::uint32_t line = 0;              ///< 1-based line of the laser record.
  double timestamp_s = 0.0;            ///< [s] logger time (CARMEN) or sensor time (BreezySLAM).
  std::uint16_t num_beams = 0;         ///< Valid entries of ranges_m.
  float start_angle_rad = 0.0f;        ///< [rad] bearing of beam 0 in the laser frame.
  float angular_resolution_rad = 0.0f; ///< [rad] bearing step.
  float max_range_m = 0.0f;            ///< [m] sensor limit (0 = unknown).
  float ranges_m[kMaxLogBeams];        ///< [m]; 0 marks an invalid beam (no return / masked).
  Pose2d odometry_increment;           ///< [m, rad] laser motion since the previous scan.
  Pose2d odometry_pose;                ///< [m, rad] increments accumulated from the first scan.
  bool has_reference = false;          ///< reference_pose valid (CARMEN).
  Pose2d reference_pose;               ///< [m, rad] the log's own pose estimate (CARMEN x y theta).
};

enum class LogFormat : std::uint8_t { kAuto, kCarmen, kBreezy };
enum class CarmenOdometry : std::uint8_t { kOdomChain, kLaserOdomFields };

class LogScanStream {
 public:
  struct Options {
    LogFormat format = LogFormat::kAuto;  ///< kAuto: ".dat" -> BreezySLAM, else CARMEN.
    CarmenOdometry carmen_odometry = CarmenOdometry::kOdomChain;
    BreezyGeometry breezy;                ///< Robot and sensor geometry for BreezySLAM logs.
  };

  /// A file path, or TextSource::Memory(bytes, size, name) (text_source.h).
  Status Open(const TextSource& source) { return Open(source, Options{}); }
  Status Open(const TextSource& source, const Options& options);
  /// Next scan; kNotFound at end of file; other errors fill error().
  Status Next(LogScan* out);

  [[nodiscard]] LogFormat format() const { return format_; }
  [[nodiscard]] const ReadError& error() const;
  [[nodiscard]] std::uint32_t scans_read() const { return scans_; }

 private:
  Status NextCarmen(LogScan* out);
  Status NextBreezy(LogScan* out);

  Options options_;
  LogFormat format_ = LogFormat::kCarmen;
  CarmenReader carmen_;
  BreezyReader breezy_;
  CarmenRecord carmen_record_;
  BreezyRecord breezy_record_;
  std::uint32_t scans_ = 0;
  bool have_previous_ = false;
  Pose2d previous_laser_pose_;   ///< CARMEN: x y theta of the previous laser record.
  Pose2d previous_odom_field_;   ///< CARMEN: odom fields of the previous laser record.
  bool odom_since_laser_ = false;
  Pose2d last_odom_;             ///< CARMEN: last ODOM pose since the previous laser record.
  std::int64_t previous_left_ = 0;
  std::int64_t previous_right_ = 0;
  Pose2d accumulated_;
};

}  // namespace rbslam::port_file
