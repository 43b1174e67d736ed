// CarmenReader: streams a CARMEN log (plain or gzip) one record at a time.
//
// Records read (all other lines — PARAM, NEFF, SYNC, TRUEPOS, comments '#', blank — are skipped
// and counted):
//   FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_timestamp hostname logger_timestamp
//     (old front-laser format; beams assumed to span 180 deg starting at -90 deg: 1 deg apart
//      for n = 180 or 181, else 180/(n-1) deg).
//   ROBOTLASER1 laser_type start_angle fov angular_res max_range accuracy remission_mode
//     n r1..rn m rem1..remm laser_x laser_y laser_theta robot_x robot_y robot_theta
//     tv rv forward_safety side_safety turn_axis ipc_timestamp hostname logger_timestamp
//   ODOM x y theta tv rv accel ipc_timestamp hostname logger_timestamp
// Units: metres, radians, seconds.
// Errors (truncated/malformed line, NaN/inf, negative range, too many beams) return a Status and
// fill error() with the file, the 1-based line and a reason. Timestamps are NOT required to be
// monotonic (the Intel log has jumps; order by line) unless require_monotonic_time is set.
// Size: ~22 KB (line buffer 16 KB + one laser record of kMaxCarmenBeams floats).
#pragma once

#include <cstdint>

#include "rbslam/port_file/line_reader.h"
#include "rbslam/port_file/pose2d.h"

namespace rbslam::port_file {

inline constexpr std::uint16_t kMaxCarmenBeams = 1081;  ///< Covers 180/181/361/541/721/1081.

struct CarmenLaser {
  std::uint16_t num_beams = 0;       ///< Valid entries of ranges_m.
  float start_angle_rad = 0.0f;      ///< [rad] bearing of beam 0 in the laser frame.
  float angular_resolution_rad = 0;  ///< [rad] bearing increment between beams.
  float max_range_m = 0.0f;          ///< [m] sensor limit (0 if the record does not say).
  float ranges_m[kMaxCarmenBeams];   ///< [m]
  Pose2d laser_pose;                 ///< [m, rad] pose of the laser in the log's world frame.
  Pose2d robot_pose;                 ///< [m, rad] odometry pose (FLASER odom_*, ROBOTLASER1 robot_*).
  double ipc_timestamp_s = 0.0;      ///< [s]
  double logger_timestamp_s = 0.0;   ///< [s]
};

struct CarmenOdom {
  Pose2d pose;                      ///< [m, rad]
  double tv_mps = 0.0;              ///< [m/s] translational velocity.
  double rv_radps = 0.0;            ///< [rad/s] rotational velocity.
  double accel_mps2 = 0.0;          ///< [m/s^2]
  double ipc_timestamp_s = 0.0;     ///< [s]
  double logger_timestamp_s = 0.0;  ///< [s]
};

enum class CarmenRecordType : std::uint8_t { kLaser, kOdom };

struct CarmenRecord {
  CarmenRecordType type = CarmenRecordType::kOdom;  ///< Which member below is valid.
  std::uint32_t line = 0;                           ///< 1-based line number in the file.
  CarmenLaser laser;                                ///< Valid when type == kLaser.
  CarmenOdom odom;                                  ///< Valid when type == kOdom.
};

class CarmenReader {
 public:
  struct Options {
    bool require_monotonic_time = false;  ///< Reject a record whose logger time goes backwards.
  };

  /// A file path, or TextSource::Memory(bytes, size, name) (text_source.h).
  Status Open(const TextSource& source) { return Open(source, Options{}); }
  Status Open(const TextSource& source, const Options& options);

  /// Reads the next FLASER/ROBOTLASER1/ODOM record into *out. kNotFound at end of file; any
  /// other error leaves *out unspecified and fills error().
  Status Next(CarmenRecord* out);

  /// Parses one line (exposed for tests). Returns kNotFound for a skipped record type.
  Status ParseLine(const char* line, std::uint32_t line_number, CarmenRecord* out);

  [[nodiscard]] const ReadError& error() const { return lines_.error(); }
  [[nodiscard]] std::uint32_t skipped_lines() const { return skipped_; }
  [[nodiscard]] std::uint32_t laser_count() const { return lasers_; }
  [[nodiscard]] std::uint32_t odom_count() const { return odoms_; }

 private:
  Status ParseFlaser(const char* rest, std::uint32_t line_number, CarmenRecord* out);
  Status ParseRobotLaser(const char* rest, std::uint32_t line_number, CarmenRecord* out);
  Status ParseOdom(const char* rest, std::uint32_t line_number, CarmenRecord* out);

  LineReader lines_;
  Options options_;
  std::uint32_t skipped_ = 0;
  std::uint32_t lasers_ = 0;
  std::uint32_t odoms_ = 0;
  double last_time_s_ = -1.0e300;
};

}  // namespace rbslam::port_file
