#include "mono_eval/landmark_io.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace rbslam::mono_eval {

Status ReadLandmarks(const char* path, std::vector<Landmark>* landmarks, std::string* error) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) {
    *error = std::string(path) + ": cannot open (" + std::strerror(errno) + ")";
    return Status::Unavailable();
  }
  std::vector<Landmark> out;
  char line[4096];
  int number = 0;
  Status status;
  char reason[128] = {};
  while (status.ok() && std::fgets(line, sizeof(line), f) != nullptr) {
    ++number;
    const char* p = line;
    while (*p == ' ' || *p == '\t') ++p;
    if (*p == '\0' || *p == '\n' || *p == '\r' || *p == '#') continue;
    double v[12];
    int count = 0;
    while (true) {
      while (*p == ' ' || *p == '\t' || *p == '\r' || *p == '\n') ++p;
      if (*p == '\0') break;
      char* end = nullptr;
      const double x = std::strtod(p, &end);
      if (end == p || !std::isfinite(x) || count == 12) {
        count = -1;
        break;
      }
      v[count++] = x;
      p = end;
    }
    if (count != 3 && count != 12) {
      std::snprintf(reason, sizeof(reason), "expected 3 or 12 finite numbers (x y z [covariance])");
      status = Status::InvalidArgument();
      break;
    }
    Landmark l;
    l.position = Vec3d(v[0], v[1], v[2]);
    if (count == 12) {
      for (int k = 0; k < 9; ++k) l.covariance(k / 3, k % 3) = v[3 + k];
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < i; ++j) {
          if (std::fabs(l.covariance(i, j) - l.covariance(j, i)) >
              1e-9 * (1.0 + std::fabs(l.covariance(i, j)))) {
            std::snprintf(reason, sizeof(reason), "covariance is not symmetric");
            status = Status::InvalidArgument();
          }
        }
      }
      l.has_covariance = true;
    }
    if (status.ok()) out.push_back(l);
  }
  std::fclose(f);
  if (!status.ok()) {
    *error = std::string(path) + ":" + std::to_string(number) + ": " + reason;
    return status;
  }
  *landmarks = std::move(out);
  return Status::Ok();
}

Status WriteLandmarks(const char* path, const std::vector<Landmark>& landmarks,
                      const char* comment) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return Status::Unavailable();
  if (comment != nullptr) std::fprintf(f, "# %s\n", comment);
  std::fprintf(f, "# x y z [c11 c12 c13 c21 c22 c23 c31 c32 c33]\n");
  for (const Landmark& l : landmarks) {
    std::fprintf(f, "%.9f %.9f %.9f", l.position.x(), l.position.y(), l.position.z());
    if (l.has_covariance) {
      for (int k = 0; k < 9; ++k) std::fprintf(f, " %.9g", l.covariance(k / 3, k % 3));
    }
    std::fprintf(f, "\n");
  }
  const bool ok = std::ferror(f) == 0;
  return (std::fclose(f) == 0 && ok) ? Status::Ok() : Status::Unavailable();
}

}  // namespace rbslam::mono_eval
