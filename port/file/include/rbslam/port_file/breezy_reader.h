// BreezyReader: streams a BreezySLAM / CoreSLAM `.dat` log one scan at a time.
//
// Line layout (whitespace-separated, 0-based fields): 0 timestamp [us]; 2, 3 left and right wheel
// encoder counts; 24..(24+n-1) ranges in millimetres (n = 682 for the Hokuyo URG-04LX; 0 = no
// return); other fields are ignored. Timestamps must strictly increase (a jump back is an error).
// Encoder counts must lie within +-kMaxBreezyEncoderCounts, ranges within 0..10^6 mm.
// Errors name the file, the 1-based line and the field.
//
// BreezyOdometry converts encoder counts to a planar motion of the wheel-axle frame
// (differential drive, arc model: the chord of a constant-curvature arc), by default with
// BreezySLAM's own scale (BreezyGeometry::arc_scale).
// Size: BreezyReader ~19 KB (16 KB line buffer + one record).
#pragma once

#include <cstdint>

#include "rbslam/port_file/line_reader.h"
#include "rbslam/port_file/pose2d.h"

namespace rbslam::port_file {

inline constexpr std::uint16_t kMaxBreezyBeams = 1081;
/// Largest |encoder count| accepted (2^53): exact in a double, and the difference of two counts
/// cannot overflow int64. Real counters are 16-32 bits.
inline constexpr std::int64_t kMaxBreezyEncoderCounts = std::int64_t{1} << 53;

struct BreezyRecord {
  std::uint32_t line = 0;              ///< 1-based line number.
  std::int64_t timestamp_us = 0;       ///< [us]
  std::int64_t left_counts = 0;        ///< Left wheel encoder [counts].
  std::int64_t right_counts = 0;       ///< Right wheel encoder [counts].
  std::uint16_t num_beams = 0;         ///< Valid entries of ranges_mm.
  std::int32_t ranges_mm[kMaxBreezyBeams];  ///< [mm]; 0 = no return.
};

/// URG-04LX and robot geometry as stated by the data set (BreezySLAM's "Rover").
struct BreezyGeometry {
  std::uint16_t num_beams = 682;            ///< Beams per scan.
  double field_of_view_deg = 240.0;         ///< [deg] beam 0 at -fov/2, last beam at +fov/2.
  double max_range_m = 4.0;                 ///< [m] no-detection distance.
  std::uint16_t detection_margin = 70;      ///< Beams dropped at each end (robot body).
  double laser_offset_m = 0.145;            ///< [m] laser ahead of the wheel axle.
  double wheel_radius_m = 0.077;            ///< [m]
  double half_axle_m = 0.165;               ///< [m] half the wheel separation.
  double counts_per_half_turn = 2000.0;     ///< Encoder counts per 180 deg of wheel rotation.
  /// Scale of both wheel arcs. 2 (default) = BreezySLAM's own conversion: its WheeledVehicle
  /// takes the forward distance as r * (phi_l + phi_r) (the sum, not the mean, of the arcs) and
  /// the turn as r * (phi_r - phi_l) / half_axle, twice the textbook increments for these
  /// constants. The laser agrees: on exp2 the scan-matched path is 44 m, the textbook encoder
  /// path 22.3 m, the doubled one 44.5 m. 1 = textbook differential drive.
  double arc_scale = 2.0;
  bool clockwise_beams = false;             ///< Beam 0 at +fov/2 instead of -fov/2 (mirrored).
};

class BreezyReader {
 public:
  struct Options {
    std::uint16_t expected_beams = 682;  ///< Number of range fields per line.
  };
  /// A file path, or TextSource::Memory(bytes, size, name) (text_source.h).
  Status Open(const TextSource& source) { return Open(source, Options{}); }
  Status Open(const TextSource& source, const Options& options);

  /// Next scan; kNotFound at end of file; other errors fill error().
  Status Next(BreezyRecord* out);
  /// Parses one line (exposed for tests).
  Status ParseLine(const char* line, std::uint32_t line_number, BreezyRecord* out);

  [[nodiscard]] const ReadError& error() const { return lines_.error(); }
  ReadError& error() { return lines_.error(); }
  [[nodiscard]] std::uint32_t count() const { return count_; }

 private:
  LineReader lines_;
  Options options_;
  std::uint32_t count_ = 0;
  std::int64_t last_timestamp_us_ = INT64_MIN;
};

/// Ok, or InvalidArgument naming the first bad field in `why` (a static string): beams 1..
/// kMaxBreezyBeams, margin below half the beams, and finite positive fov (<= 360 deg), max
/// range, wheel radius, half axle, counts per half turn and arc scale.
Status ValidateBreezyGeometry(const BreezyGeometry& g, const char** why);

/// Motion of the wheel-axle frame between two encoder readings (arc model).
Pose2d BreezyOdometryIncrement(const BreezyGeometry& g, std::int64_t d_left_counts,
                               std::int64_t d_right_counts);

}  // namespace rbslam::port_file
