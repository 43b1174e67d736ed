#include "mono_eval/report.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sys/stat.h>

namespace rbslam::mono_eval {

void PrintAteRpe(std::FILE* out, const EvalResult& r, const char* what) {
  std::fprintf(out,
               "ATE (Sim(3), %zu %s): rmse %.2f cm = %.2f %% of the %.3f m path (mean %.2f cm, "
               "max %.2f cm), scale %.4f\n",
               r.ate.count, what, 100 * r.ate.rmse_m, r.ate.rmse_percent, r.ate.path_length_m,
               100 * r.ate.mean_m, 100 * r.ate.max_m, r.alignment.gt_S_est.scale);
  std::fprintf(out, "RPE (consecutive %s, %zu pairs): trans rmse %.2f cm, rot rmse %.2f deg\n", what,
               r.rpe.count, 100 * r.rpe.trans_rmse_m, r.rpe.rot_rmse_rad * 180.0 / M_PI);
}

std::string AteCaption(const EvalResult& r, const char* what) {
  char cap[256];
  std::snprintf(cap, sizeof cap, "ATE %.2f cm = %.2f %% of %.2f m (Sim(3), %zu %s)",
                100 * r.ate.rmse_m, r.ate.rmse_percent, r.ate.path_length_m, r.ate.count, what);
  return cap;
}

bool ParseDouble(const char* s, double lo, double hi, double* v) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !std::isfinite(d) || d < lo || d > hi) return false;
  *v = d;
  return true;
}

bool ParseLong(const char* s, long lo, long hi, long* v) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  errno = 0;
  const long d = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || d < lo || d > hi) return false;
  *v = d;
  return true;
}

bool MakeDirs(const std::string& dir) {
  for (std::size_t pos = 1; pos <= dir.size(); ++pos) {
    if (pos < dir.size() && dir[pos] != '/') continue;
    const std::string part = dir.substr(0, pos);
    struct stat st;
    if (stat(part.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) return false;
    } else if (mkdir(part.c_str(), 0755) != 0 && errno != EEXIST) {
      return false;
    }
  }
  return true;
}

}  // namespace rbslam::mono_eval
