#include "rbslam/port_file/log_scan_stream.h"

#include <cstring>

namespace rbslam::port_file {

Status LogScanStream::Open(const TextSource& source, const Options& options) {
  options_ = options;
  format_ = options.format;
  if (format_ == LogFormat::kAuto) {
    const char* name = source.name();
    const std::size_t n = std::strlen(name);
    format_ = (n >= 4 && std::strcmp(name + n - 4, ".dat") == 0) ? LogFormat::kBreezy
                                                                 : LogFormat::kCarmen;
  }
  scans_ = 0;
  have_previous_ = false;
  odom_since_laser_ = false;
  accumulated_ = Pose2d{};
  if (format_ == LogFormat::kBreezy) {
    BreezyReader::Options o;
    o.expected_beams = options.breezy.num_beams;
    RBSLAM_TRY(breezy_.Open(source, o));
    const char* why = "";
    const Status geometry = ValidateBreezyGeometry(options.breezy, &why);
    if (!geometry.ok()) return breezy_.error().Set(geometry, 0, "BreezySLAM geometry: %s", why);
    return Status::Ok();
  }
  return carmen_.Open(source);
}

const ReadError& LogScanStream::error() const {
  return format_ == LogFormat::kBreezy ? breezy_.error() : carmen_.error();
}

Status LogScanStream::Next(LogScan* out) {
  const Status s = format_ == LogFormat::kBreezy ? NextBreezy(out) : NextCarmen(out);
  if (s.ok()) {
    accumulated_ = Compose(accumulated_, out->odometry_increment);
    out->odometry_pose = accumulated_;
    out->index = scans_++;
  }
  return s;
}

Status LogScanStream::NextCarmen(LogScan* out) {
  CarmenRecord& rec = carmen_record_;
  for (;;) {
    RBSLAM_TRY(carmen_.Next(&rec));
    if (rec.type == CarmenRecordType::kOdom) {
      last_odom_ = rec.odom.pose;
      odom_since_laser_ = true;
      continue;
    }
    const CarmenLaser& l = rec.laser;
    if (l.num_beams > kMaxLogBeams) return Status::OutOfRange();
    Pose2d inc;
    if (have_previous_) {
      if (options_.carmen_odometry == CarmenOdometry::kOdomChain && odom_since_laser_) {
        inc = Between(previous_laser_pose_, last_odom_);
      } else {
        inc = Between(previous_odom_field_, l.robot_pose);
      }
    }
    previous_laser_pose_ = l.laser_pose;
    previous_odom_field_ = l.robot_pose;
    have_previous_ = true;
    odom_since_laser_ = false;
    out->line = rec.line;
    out->timestamp_s = l.logger_timestamp_s;
    out->num_beams = l.num_beams;
    out->start_angle_rad = l.start_angle_rad;
    out->angular_resolution_rad = l.angular_resolution_rad;
    out->max_range_m = l.max_range_m;
    std::memcpy(out->ranges_m, l.ranges_m, sizeof(float) * l.num_beams);
    out->odometry_increment = inc;
    out->has_reference = true;
    out->reference_pose = l.laser_pose;
    return Status::Ok();
  }
}

Status LogScanStream::NextBreezy(LogScan* out) {
  BreezyRecord& rec = breezy_record_;
  RBSLAM_TRY(breezy_.Next(&rec));
  const BreezyGeometry& g = options_.breezy;
  Pose2d inc;
  if (have_previous_) {
    // Counts are within +-2^53 (BreezyReader), so these cannot overflow; checked all the same.
    std::int64_t d_left = 0;
    std::int64_t d_right = 0;
    if (__builtin_sub_overflow(rec.left_counts, previous_left_, &d_left) ||
        __builtin_sub_overflow(rec.right_counts, previous_right_, &d_right)) {
      return breezy_.error().Set(Status::OutOfRange(), rec.line,
                                 "encoder step from the previous scan overflows int64");
    }
    const Pose2d axle = BreezyOdometryIncrement(g, d_left, d_right);
    const Pose2d mount{g.laser_offset_m, 0.0, 0.0};
    inc = Compose(Compose(Inverse(mount), axle), mount);
  }
  previous_left_ = rec.left_counts;
  previous_right_ = rec.right_counts;
  have_previous_ = true;
  constexpr double kPi = 3.14159265358979323846;
  const double fov = g.field_of_view_deg * kPi / 180.0;
  out->line = rec.line;
  out->timestamp_s = static_cast<double>(rec.timestamp_us) * 1e-6;
  out->num_beams = rec.num_beams;
  out->start_angle_rad = static_cast<float>(-0.5 * fov);
  out->angular_resolution_rad =
      static_cast<float>(rec.num_beams > 1 ? fov / static_cast<double>(rec.num_beams - 1) : 0.0);
  out->max_range_m = static_cast<float>(g.max_range_m);
  for (std::uint16_t i = 0; i < rec.num_beams; ++i) {
    const bool masked = i <= g.detection_margin || i + g.detection_margin >= rec.num_beams;
    const std::uint16_t src = g.clockwise_beams ? static_cast<std::uint16_t>(rec.num_beams - 1 - i) : i;
    out->ranges_m[i] = masked ? 0.0f : static_cast<float>(rec.ranges_mm[src]) * 1e-3f;
  }
  out->odometry_increment = inc;
  out->has_reference = false;
  out->reference_pose = Pose2d{};
  return Status::Ok();
}

}  // namespace rbslam::port_file
