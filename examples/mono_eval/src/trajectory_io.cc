#include "mono_eval/trajectory_io.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace rbslam::mono_eval {
namespace {

constexpr int kMaxLine = 4096;

std::string Where(const char* path, int line) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), ":%d: ", line);
  return std::string(path) + buf;
}

bool IsBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }

}  // namespace

Status ReadTumTrajectory(const char* path, std::vector<StampedPose>* poses, std::string* error) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) {
    *error = std::string(path) + ": cannot open (" + std::strerror(errno) + ")";
    return Status::Unavailable();
  }
  std::vector<StampedPose> out;
  char line[kMaxLine];
  int number = 0;
  Status status;
  while (std::fgets(line, sizeof(line), f) != nullptr) {
    ++number;
    const std::size_t len = std::strlen(line);
    if (len + 1 == sizeof(line) && line[len - 1] != '\n' && !std::feof(f)) {
      *error = Where(path, number) + "line of 4095 characters or more";
      status = Status::DataLoss();
      break;
    }
    const char* p = line;
    while (*p != '\0' && IsBlank(*p)) ++p;
    if (*p == '\0' || *p == '#') continue;
    double v[8];
    int count = 0;
    bool bad_text = false;
    while (true) {
      while (*p != '\0' && IsBlank(*p)) ++p;
      if (*p == '\0') break;
      char* end = nullptr;
      const double x = std::strtod(p, &end);
      if (end == p || (*end != '\0' && !IsBlank(*end))) {
        bad_text = true;
        break;
      }
      if (count < 8) {
        if (!std::isfinite(x)) {
          char buf[64];
          std::snprintf(buf, sizeof(buf), "value %d is not a finite number", count + 1);
          *error = Where(path, number) + buf;
          status = Status::InvalidArgument();
          break;
        }
        v[count] = x;
      }
      ++count;
      p = end;
    }
    if (!status.ok()) break;
    if (bad_text || count != 8) {
      char buf[128];
      if (bad_text) {
        std::snprintf(buf, sizeof(buf), "not a number after %d value(s) (expected: timestamp tx ty tz qx qy qz qw)", count);
      } else {
        std::snprintf(buf, sizeof(buf), "expected 8 numbers (timestamp tx ty tz qx qy qz qw), got %d", count);
      }
      *error = Where(path, number) + buf;
      status = Status::InvalidArgument();
      break;
    }
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (!(std::fabs(norm - 1.0) <= 1e-2)) {
      char buf[96];
      std::snprintf(buf, sizeof(buf), "quaternion norm %.6g is not 1", norm);
      *error = Where(path, number) + buf;
      status = Status::InvalidArgument();
      break;
    }
    if (!out.empty() && !(v[0] > out.back().timestamp_s)) {
      char buf[128];
      std::snprintf(buf, sizeof(buf), "timestamp %.6f is not after the previous one (%.6f)", v[0],
                    out.back().timestamp_s);
      *error = Where(path, number) + buf;
      status = Status::InvalidArgument();
      break;
    }
    StampedPose pose;
    pose.timestamp_s = v[0];
    pose.world_T_body = Se3d(So3<double>(q), Vec3d(v[1], v[2], v[3]));
    out.push_back(pose);
  }
  if (status.ok() && std::ferror(f) != 0) {
    *error = std::string(path) + ": read error";
    status = Status::DataLoss();
  }
  std::fclose(f);
  if (!status.ok()) return status;
  *poses = std::move(out);
  return Status::Ok();
}

Status WriteTumTrajectory(const char* path, const std::vector<StampedPose>& poses,
                          const char* comment) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return Status::Unavailable();
  if (comment != nullptr) std::fprintf(f, "# %s\n", comment);
  std::fprintf(f, "# timestamp tx ty tz qx qy qz qw\n");
  for (const StampedPose& p : poses) {
    const Eigen::Quaterniond& q = p.world_T_body.rotation().quaternion();
    const Vec3d& t = p.world_T_body.translation();
    std::fprintf(f, "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.timestamp_s, t.x(), t.y(),
                 t.z(), q.x(), q.y(), q.z(), q.w());
  }
  const bool ok = std::ferror(f) == 0;
  return (std::fclose(f) == 0 && ok) ? Status::Ok() : Status::Unavailable();
}

}  // namespace rbslam::mono_eval
