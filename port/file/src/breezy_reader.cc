#include "rbslam/port_file/breezy_reader.h"

#include <cmath>

#include "tokenizer.h"

namespace rbslam::port_file {

using internal::ParseResult;
using internal::ParseResultName;
using internal::Tokenizer;

Status BreezyReader::Open(const TextSource& source, const Options& options) {
  options_ = options;
  count_ = 0;
  last_timestamp_us_ = INT64_MIN;
  if (options.expected_beams == 0 || options.expected_beams > kMaxBreezyBeams) {
    return lines_.error().Set(Status::OutOfRange(), 0, "expected_beams %u outside 1..%u",
                              static_cast<unsigned>(options.expected_beams),
                              static_cast<unsigned>(kMaxBreezyBeams));
  }
  return lines_.Open(source);
}

Status BreezyReader::Next(BreezyRecord* out) {
  for (;;) {
    RBSLAM_TRY(lines_.Next());
    Tokenizer probe(lines_.line());
    if (probe.AtEnd()) continue;  // blank line
    RBSLAM_TRY(ParseLine(lines_.line(), lines_.line_number(), out));
    if (out->timestamp_us <= last_timestamp_us_) {
      return lines_.error().Set(Status::InvalidArgument(), out->line,
                                "timestamp %lld us not after previous %lld us",
                                static_cast<long long>(out->timestamp_us),
                                static_cast<long long>(last_timestamp_us_));
    }
    last_timestamp_us_ = out->timestamp_us;
    ++count_;
    return Status::Ok();
  }
}

Status BreezyReader::ParseLine(const char* line, std::uint32_t line_number, BreezyRecord* out) {
  ReadError& err = lines_.error();
  Tokenizer tok(line);
  const std::uint32_t n = options_.expected_beams;
  for (std::uint32_t field = 0; field < 24U + n; ++field) {
    ParseResult r = ParseResult::kOk;
    std::int64_t v = 0;
    if (field == 0 || field == 2 || field == 3 || field >= 24) {
      r = tok.Int64(&v);
    } else {
      double ignored = 0.0;
      r = tok.Double(&ignored);
    }
    if (r != ParseResult::kOk) {
      const Status s = (r == ParseResult::kMissing)      ? Status::DataLoss()
                       : (r == ParseResult::kOutOfRange) ? Status::OutOfRange()
                                                         : Status::InvalidArgument();
      return err.Set(s, line_number, "field %u of %u: %s", field, 24U + n, ParseResultName(r));
    }
    if ((field == 2 || field == 3) &&
        (v > kMaxBreezyEncoderCounts || v < -kMaxBreezyEncoderCounts)) {
      return err.Set(Status::OutOfRange(), line_number, "%s encoder (field %u) = %lld counts, beyond +-2^53",
                     field == 2 ? "left" : "right", field, static_cast<long long>(v));
    }
    if (field == 0) {
      out->timestamp_us = v;
    } else if (field == 2) {
      out->left_counts = v;
    } else if (field == 3) {
      out->right_counts = v;
    } else if (field >= 24) {
      if (v < 0 || v > 1000000) {
        return err.Set(Status::InvalidArgument(), line_number, "range field %u = %lld mm out of 0..1e6",
                       field, static_cast<long long>(v));
      }
      out->ranges_mm[field - 24] = static_cast<std::int32_t>(v);
    }
  }
  // Extra trailing fields are tolerated only if they are numbers (the data has one trailing 0).
  for (std::uint32_t extra = 0; !tok.AtEnd(); ++extra) {
    double ignored = 0.0;
    const ParseResult r = tok.Double(&ignored);
    if (r != ParseResult::kOk || extra >= 8) {
      return err.Set(r == ParseResult::kOk ? Status::OutOfRange() : Status::InvalidArgument(),
                     line_number, "unexpected trailing field %u (more than %u beams?)",
                     24U + n + extra, static_cast<unsigned>(n));
    }
  }
  out->line = line_number;
  out->num_beams = static_cast<std::uint16_t>(n);
  return Status::Ok();
}

Status ValidateBreezyGeometry(const BreezyGeometry& g, const char** why) {
  const auto bad = [why](const char* what) {
    *why = what;
    return Status::InvalidArgument();
  };
  *why = "";
  if (g.num_beams == 0 || g.num_beams > kMaxBreezyBeams) return bad("num_beams outside 1..1081");
  if (2U * g.detection_margin >= g.num_beams) return bad("detection_margin masks every beam");
  if (!(g.field_of_view_deg > 0.0 && g.field_of_view_deg <= 360.0)) {
    return bad("field_of_view_deg outside (0, 360]");
  }
  if (!(g.max_range_m > 0.0 && g.max_range_m <= 1e3)) return bad("max_range_m outside (0, 1000]");
  if (!(std::isfinite(g.laser_offset_m) && std::fabs(g.laser_offset_m) <= 100.0)) {
    return bad("laser_offset_m not within +-100 m");
  }
  if (!(g.wheel_radius_m > 0.0 && g.wheel_radius_m <= 100.0)) {
    return bad("wheel_radius_m outside (0, 100]");
  }
  if (!(g.half_axle_m > 0.0 && g.half_axle_m <= 100.0)) return bad("half_axle_m outside (0, 100]");
  if (!(g.counts_per_half_turn >= 1.0 && g.counts_per_half_turn <= 1e12)) {
    return bad("counts_per_half_turn outside [1, 1e12]");
  }
  if (!(g.arc_scale > 0.0 && g.arc_scale <= 100.0)) return bad("arc_scale outside (0, 100]");
  return Status::Ok();
}

Pose2d BreezyOdometryIncrement(const BreezyGeometry& g, std::int64_t d_left_counts,
                               std::int64_t d_right_counts) {
  constexpr double kPi = 3.14159265358979323846;
  const double rad_per_count = g.arc_scale * kPi / g.counts_per_half_turn;
  const double s_left = static_cast<double>(d_left_counts) * rad_per_count * g.wheel_radius_m;
  const double s_right = static_cast<double>(d_right_counts) * rad_per_count * g.wheel_radius_m;
  const double ds = 0.5 * (s_left + s_right);                  // arc length of the axle centre
  const double dtheta = (s_right - s_left) / (2.0 * g.half_axle_m);
  // Chord of the arc: length 2 R sin(dtheta/2) = ds * sinc(dtheta/2), heading dtheta/2.
  const double half = 0.5 * dtheta;
  const double chord = std::fabs(half) < 1e-9 ? ds : ds * std::sin(half) / half;
  return {chord * std::cos(half), chord * std::sin(half), NormalizeAngle(dtheta)};
}

}  // namespace rbslam::port_file
