#include "rbslam/port_file/carmen_reader.h"

#include <cstring>

#include "tokenizer.h"

namespace rbslam::port_file {
namespace {

using internal::ParseResult;
using internal::ParseResultName;
using internal::Tokenizer;

constexpr double kPi = 3.14159265358979323846;

/// Error helper: reports which field failed and why.
Status FieldError(ReadError& err, std::uint32_t line, const char* record, const char* field,
                  ParseResult r) {
  const Status s = (r == ParseResult::kMissing) ? Status::DataLoss() : Status::InvalidArgument();
  return err.Set(s, line, "%s: %s: %s", record, field, ParseResultName(r));
}

bool StartsWithWord(const char* line, const char* word, const char** rest) {
  const std::size_t n = std::strlen(word);
  if (std::strncmp(line, word, n) != 0) return false;
  if (line[n] != ' ' && line[n] != '\t' && line[n] != '\0') return false;
  *rest = line + n;
  return true;
}

}  // namespace

#define RBSLAM_CARMEN_FIELD(call, record, field)                                  \
  do {                                                                            \
    const ParseResult r_ = (call);                                                \
    if (r_ != ParseResult::kOk) return FieldError(err, line_number, record, field, r_); \
  } while (0)

Status CarmenReader::Open(const TextSource& source, const Options& options) {
  options_ = options;
  skipped_ = lasers_ = odoms_ = 0;
  last_time_s_ = -1.0e300;
  return lines_.Open(source);
}

Status CarmenReader::Next(CarmenRecord* out) {
  for (;;) {
    const Status s = lines_.Next();
    if (!s.ok()) return s;
    const Status p = ParseLine(lines_.line(), lines_.line_number(), out);
    if (p == Status::NotFound()) {
      ++skipped_;
      continue;
    }
    if (!p.ok()) return p;
    if (options_.require_monotonic_time) {
      const double t = out->type == CarmenRecordType::kLaser ? out->laser.logger_timestamp_s
                                                               : out->odom.logger_timestamp_s;
      if (t < last_time_s_) {
        return lines_.error().Set(Status::InvalidArgument(), out->line,
                                  "timestamp %.6f s goes back from %.6f s", t, last_time_s_);
      }
      last_time_s_ = t;
    }
    if (out->type == CarmenRecordType::kLaser) ++lasers_; else ++odoms_;
    return Status::Ok();
  }
}

Status CarmenReader::ParseLine(const char* line, std::uint32_t line_number, CarmenRecord* out) {
  const char* rest = nullptr;
  while (*line == ' ' || *line == '\t') ++line;
  out->line = line_number;
  if (StartsWithWord(line, "FLASER", &rest)) return ParseFlaser(rest, line_number, out);
  if (StartsWithWord(line, "ROBOTLASER1", &rest)) return ParseRobotLaser(rest, line_number, out);
  if (StartsWithWord(line, "ODOM", &rest)) return ParseOdom(rest, line_number, out);
  return Status::NotFound();
}

namespace {
/// Reads n ranges, rejecting negative values. Shared by both laser formats.
Status ReadRanges(Tokenizer& tok, ReadError& err, std::uint32_t line_number, const char* record,
                  std::int64_t n, float* ranges) {
  for (std::int64_t i = 0; i < n; ++i) {
    float r = 0.0f;
    const ParseResult pr = tok.Float(&r);
    if (pr != ParseResult::kOk) {
      const Status s = (pr == ParseResult::kMissing) ? Status::DataLoss() : Status::InvalidArgument();
      return err.Set(s, line_number, "%s: range %lld of %lld: %s", record,
                     static_cast<long long>(i), static_cast<long long>(n), ParseResultName(pr));
    }
    if (r < 0.0f) {
      return err.Set(Status::InvalidArgument(), line_number, "%s: range %lld is negative (%g)",
                     record, static_cast<long long>(i), static_cast<double>(r));
    }
    ranges[i] = r;
  }
  return Status::Ok();
}
}  // namespace

Status CarmenReader::ParseFlaser(const char* rest, std::uint32_t line_number, CarmenRecord* out) {
  ReadError& err = lines_.error();
  Tokenizer tok(rest);
  std::int64_t n = 0;
  RBSLAM_CARMEN_FIELD(tok.Int64(&n), "FLASER", "beam count");
  if (n <= 0) return err.Set(Status::InvalidArgument(), line_number, "FLASER: beam count %lld", static_cast<long long>(n));
  if (n > kMaxCarmenBeams) {
    return err.Set(Status::OutOfRange(), line_number, "FLASER: %lld beams exceed capacity %u",
                   static_cast<long long>(n), static_cast<unsigned>(kMaxCarmenBeams));
  }
  CarmenLaser& l = out->laser;
  RBSLAM_TRY(ReadRanges(tok, err, line_number, "FLASER", n, l.ranges_m));
  RBSLAM_CARMEN_FIELD(tok.Double(&l.laser_pose.x), "FLASER", "x");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.laser_pose.y), "FLASER", "y");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.laser_pose.theta), "FLASER", "theta");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.robot_pose.x), "FLASER", "odom_x");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.robot_pose.y), "FLASER", "odom_y");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.robot_pose.theta), "FLASER", "odom_theta");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.ipc_timestamp_s), "FLASER", "ipc_timestamp");
  const char* b = nullptr;
  std::size_t len = 0;
  if (!tok.Token(&b, &len)) return err.Set(Status::DataLoss(), line_number, "FLASER: hostname: missing field (truncated line)");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.logger_timestamp_s), "FLASER", "logger_timestamp");
  l.num_beams = static_cast<std::uint16_t>(n);
  l.start_angle_rad = static_cast<float>(-kPi / 2.0);
  l.angular_resolution_rad =
      (n == 180 || n == 181) ? static_cast<float>(kPi / 180.0)
                             : static_cast<float>(kPi / static_cast<double>(n > 1 ? n - 1 : 1));
  l.max_range_m = 0.0f;
  out->type = CarmenRecordType::kLaser;
  return Status::Ok();
}

Status CarmenReader::ParseRobotLaser(const char* rest, std::uint32_t line_number,
                                     CarmenRecord* out) {
  ReadError& err = lines_.error();
  Tokenizer tok(rest);
  CarmenLaser& l = out->laser;
  std::int64_t laser_type = 0, remission_mode = 0, n = 0, m = 0;
  double start = 0, fov = 0, res = 0, max_range = 0, accuracy = 0;
  RBSLAM_CARMEN_FIELD(tok.Int64(&laser_type), "ROBOTLASER1", "laser_type");
  RBSLAM_CARMEN_FIELD(tok.Double(&start), "ROBOTLASER1", "start_angle");
  RBSLAM_CARMEN_FIELD(tok.Double(&fov), "ROBOTLASER1", "field_of_view");
  RBSLAM_CARMEN_FIELD(tok.Double(&res), "ROBOTLASER1", "angular_resolution");
  RBSLAM_CARMEN_FIELD(tok.Double(&max_range), "ROBOTLASER1", "maximum_range");
  RBSLAM_CARMEN_FIELD(tok.Double(&accuracy), "ROBOTLASER1", "accuracy");
  RBSLAM_CARMEN_FIELD(tok.Int64(&remission_mode), "ROBOTLASER1", "remission_mode");
  RBSLAM_CARMEN_FIELD(tok.Int64(&n), "ROBOTLASER1", "beam count");
  if (n <= 0) return err.Set(Status::InvalidArgument(), line_number, "ROBOTLASER1: beam count %lld", static_cast<long long>(n));
  if (n > kMaxCarmenBeams) {
    return err.Set(Status::OutOfRange(), line_number, "ROBOTLASER1: %lld beams exceed capacity %u",
                   static_cast<long long>(n), static_cast<unsigned>(kMaxCarmenBeams));
  }
  if (res <= 0.0 || max_range <= 0.0) {
    return err.Set(Status::InvalidArgument(), line_number,
                   "ROBOTLASER1: angular_resolution %g / maximum_range %g must be > 0", res, max_range);
  }
  RBSLAM_TRY(ReadRanges(tok, err, line_number, "ROBOTLASER1", n, l.ranges_m));
  RBSLAM_CARMEN_FIELD(tok.Int64(&m), "ROBOTLASER1", "remission count");
  if (m < 0 || m > 100000) return err.Set(Status::InvalidArgument(), line_number, "ROBOTLASER1: remission count %lld", static_cast<long long>(m));
  for (std::int64_t i = 0; i < m; ++i) {
    double ignored = 0;
    RBSLAM_CARMEN_FIELD(tok.Double(&ignored), "ROBOTLASER1", "remission");
  }
  RBSLAM_CARMEN_FIELD(tok.Double(&l.laser_pose.x), "ROBOTLASER1", "laser_pose_x");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.laser_pose.y), "ROBOTLASER1", "laser_pose_y");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.laser_pose.theta), "ROBOTLASER1", "laser_pose_theta");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.robot_pose.x), "ROBOTLASER1", "robot_pose_x");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.robot_pose.y), "ROBOTLASER1", "robot_pose_y");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.robot_pose.theta), "ROBOTLASER1", "robot_pose_theta");
  double ignored = 0;
  RBSLAM_CARMEN_FIELD(tok.Double(&ignored), "ROBOTLASER1", "laser_tv");
  RBSLAM_CARMEN_FIELD(tok.Double(&ignored), "ROBOTLASER1", "laser_rv");
  RBSLAM_CARMEN_FIELD(tok.Double(&ignored), "ROBOTLASER1", "forward_safety_dist");
  RBSLAM_CARMEN_FIELD(tok.Double(&ignored), "ROBOTLASER1", "side_safety_dist");
  RBSLAM_CARMEN_FIELD(tok.Double(&ignored), "ROBOTLASER1", "turn_axis");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.ipc_timestamp_s), "ROBOTLASER1", "ipc_timestamp");
  const char* b = nullptr;
  std::size_t len = 0;
  if (!tok.Token(&b, &len)) return err.Set(Status::DataLoss(), line_number, "ROBOTLASER1: hostname: missing field (truncated line)");
  RBSLAM_CARMEN_FIELD(tok.Double(&l.logger_timestamp_s), "ROBOTLASER1", "logger_timestamp");
  l.num_beams = static_cast<std::uint16_t>(n);
  l.start_angle_rad = static_cast<float>(start);
  l.angular_resolution_rad = static_cast<float>(res);
  l.max_range_m = static_cast<float>(max_range);
  out->type = CarmenRecordType::kLaser;
  return Status::Ok();
}

Status CarmenReader::ParseOdom(const char* rest, std::uint32_t line_number, CarmenRecord* out) {
  ReadError& err = lines_.error();
  Tokenizer tok(rest);
  CarmenOdom& o = out->odom;
  RBSLAM_CARMEN_FIELD(tok.Double(&o.pose.x), "ODOM", "x");
  RBSLAM_CARMEN_FIELD(tok.Double(&o.pose.y), "ODOM", "y");
  RBSLAM_CARMEN_FIELD(tok.Double(&o.pose.theta), "ODOM", "theta");
  RBSLAM_CARMEN_FIELD(tok.Double(&o.tv_mps), "ODOM", "tv");
  RBSLAM_CARMEN_FIELD(tok.Double(&o.rv_radps), "ODOM", "rv");
  RBSLAM_CARMEN_FIELD(tok.Double(&o.accel_mps2), "ODOM", "accel");
  RBSLAM_CARMEN_FIELD(tok.Double(&o.ipc_timestamp_s), "ODOM", "ipc_timestamp");
  const char* b = nullptr;
  std::size_t len = 0;
  if (!tok.Token(&b, &len)) return err.Set(Status::DataLoss(), line_number, "ODOM: hostname: missing field (truncated line)");
  RBSLAM_CARMEN_FIELD(tok.Double(&o.logger_timestamp_s), "ODOM", "logger_timestamp");
  out->type = CarmenRecordType::kOdom;
  return Status::Ok();
}

#undef RBSLAM_CARMEN_FIELD

}  // namespace rbslam::port_file
