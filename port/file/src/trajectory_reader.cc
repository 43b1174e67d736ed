#include "rbslam/port_file/trajectory_reader.h"

#include <cfloat>
#include <cmath>

#include "text_table.h"

namespace rbslam::port_file {
namespace {

using internal::Fields;
using internal::ForEachDataLine;
using internal::ParseInt64;

/// Parses fields [first, first + n) as doubles; DataLoss naming the field and why otherwise
/// ("is not a number", "is not finite", "is out of range" for a double: beyond 1.8e308 or a
/// denormal).
Status Numbers(const Fields& f, std::size_t first, std::size_t n, double* out,
               std::uint32_t line, ReadError* error) {
  for (std::size_t i = 0; i < n; ++i) {
    const NumberError r = port_file::ParseDouble(f[first + i], -DBL_MAX, DBL_MAX, &out[i]);
    if (r != NumberError::kOk) {
      return error->Set(Status::DataLoss(), line, "field %zu ('%.24s') %s", first + i + 1,
                        f[first + i], NumberErrorName(r));
    }
  }
  return Status::Ok();
}

Status QuaternionRotation(double w, double x, double y, double z, std::uint32_t line,
                          ReadError* error, So3<double>* out) {
  const double norm = std::sqrt(w * w + x * x + y * y + z * z);
  if (!(std::fabs(norm - 1.0) <= 1e-2)) {
    return error->Set(Status::DataLoss(), line, "quaternion norm %.6g is not 1", norm);
  }
  *out = So3<double>(Eigen::Quaterniond(w, x, y, z));
  return Status::Ok();
}

Status Append(std::vector<StampedPose>* poses, const StampedPose& p, ReadError* error) {
  if (!poses->empty() && p.timestamp_s < poses->back().timestamp_s) {
    return error->Set(Status::DataLoss(), p.line, "timestamp %.9f before the previous %.9f",
                      p.timestamp_s, poses->back().timestamp_s);
  }
  poses->push_back(p);
  return Status::Ok();
}

Status Finish(const TextSource& source, const std::vector<StampedPose>& poses, ReadError* error) {
  if (poses.empty()) return error->Set(Status::NotFound(), 0, "no pose in %s", source.name());
  return Status::Ok();
}

}  // namespace

Se3d TsukubaToWorldTCamera(const TsukubaRawPose& raw) {
  const Mat3d s = Vec3d(1.0, -1.0, -1.0).asDiagonal();
  const Mat3d r_wc = s * raw.r * s;
  return Se3d(So3<double>::FromMatrix(r_wc), raw.t_cm / 100.0);
}

Status ReadTumTrajectory(const TextSource& source, std::vector<StampedPose>* poses,
                         ReadError* error) {
  ReadError local;
  if (error == nullptr) error = &local;
  std::vector<StampedPose> out;
  const Status listed = ForEachDataLine(source, error, [&](const char* line, std::uint32_t n, ReadError* e) {
    const Fields f(line, '\0');
    if (f.size() != 8) {
      return e->Set(Status::DataLoss(), n, "%zu fields, want 8 (timestamp tx ty tz qx qy qz qw)",
                    f.size());
    }
    double v[8] = {};
    RBSLAM_TRY(Numbers(f, 0, 8, v, n, e));
    StampedPose p;
    p.timestamp_s = v[0];
    p.line = n;
    So3<double> r;
    RBSLAM_TRY(QuaternionRotation(v[7], v[4], v[5], v[6], n, e, &r));
    p.world_T_camera = Se3d(r, Vec3d(v[1], v[2], v[3]));
    return Append(&out, p, e);
  });
  if (!listed.ok()) return listed;
  RBSLAM_TRY(Finish(source, out, error));
  *poses = std::move(out);
  return Status::Ok();
}

Status ReadEurocGroundTruth(const TextSource& source, std::vector<StampedPose>* poses,
                            ReadError* error) {
  ReadError local;
  if (error == nullptr) error = &local;
  std::vector<StampedPose> out;
  const Status listed = ForEachDataLine(source, error, [&](const char* line, std::uint32_t n, ReadError* e) {
    const Fields f(line, ',');
    if (f.size() < 8) {
      return e->Set(Status::DataLoss(), n,
                    "%zu fields, want >= 8 (timestamp, p xyz, q wxyz, ...)", f.size());
    }
    std::int64_t ns = 0;
    if (!ParseInt64(f[0], &ns) || ns < 0) {
      return e->Set(Status::DataLoss(), n, "timestamp '%.24s' is not a count of ns", f[0]);
    }
    double v[7] = {};
    RBSLAM_TRY(Numbers(f, 1, 7, v, n, e));
    StampedPose p;
    p.timestamp_s = static_cast<double>(ns) * 1e-9;
    p.line = n;
    So3<double> r;
    RBSLAM_TRY(QuaternionRotation(v[3], v[4], v[5], v[6], n, e, &r));
    p.world_T_camera = Se3d(r, Vec3d(v[0], v[1], v[2]));
    return Append(&out, p, e);
  });
  if (!listed.ok()) return listed;
  RBSLAM_TRY(Finish(source, out, error));
  *poses = std::move(out);
  return Status::Ok();
}

Status ReadTsukubaGroundTruth(const TextSource& source, std::vector<StampedPose>* poses,
                              ReadError* error, double frame_period_s, std::vector<TsukubaRawPose>* raw) {
  ReadError local;
  if (error == nullptr) error = &local;
  if (!(frame_period_s > 0.0) || !std::isfinite(frame_period_s)) {
    error->Clear();
    return error->Set(Status::InvalidArgument(), 0, "frame period %g s", frame_period_s);
  }
  std::vector<StampedPose> out;
  std::vector<TsukubaRawPose> raws;
  const Status listed = ForEachDataLine(source, error, [&](const char* line, std::uint32_t n, ReadError* e) {
    const Fields f(line, '\0');
    if (f.size() != 12) {
      return e->Set(Status::DataLoss(), n, "%zu fields, want 12 (tx ty tz r11 .. r33)",
                    f.size());
    }
    double v[12] = {};
    RBSLAM_TRY(Numbers(f, 0, 12, v, n, e));
    TsukubaRawPose rp;
    rp.t_cm = Vec3d(v[0], v[1], v[2]);
    for (int i = 0; i < 9; ++i) rp.r(i / 3, i % 3) = v[3 + i];
    const double orth = (rp.r * rp.r.transpose() - Mat3d::Identity()).cwiseAbs().maxCoeff();
    const double det = rp.r.determinant();
    if (!(orth <= 1e-3) || !(std::fabs(det - 1.0) <= 1e-3)) {
      return e->Set(Status::DataLoss(), n, "R is not a rotation (|R R^T - I| %.3g, det %.4g)",
                    orth, det);
    }
    StampedPose p;
    p.timestamp_s = static_cast<double>(out.size()) * frame_period_s;
    p.line = n;
    p.world_T_camera = TsukubaToWorldTCamera(rp);
    out.push_back(p);
    raws.push_back(rp);
    return Status::Ok();
  });
  if (!listed.ok()) return listed;
  RBSLAM_TRY(Finish(source, out, error));
  *poses = std::move(out);
  if (raw != nullptr) *raw = std::move(raws);
  return Status::Ok();
}

}  // namespace rbslam::port_file
