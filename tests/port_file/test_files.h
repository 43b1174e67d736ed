// Temp-file helpers for the port_file tests (plain and gzip).
#pragma once

#include <zlib.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include <unistd.h>

namespace rbslam::test {

/// `rel` under the shared data folder (RBSLAM_DATA_DIR, else ../shared/data seen from the
/// source or build tree), or "" when it is not there (the caller skips with a message).
inline std::string SharedDataPath(const char* rel) {
  const char* env = std::getenv("RBSLAM_DATA_DIR");
  const std::string candidates[] = {env ? std::string(env) : std::string(), "/work/shared/data",
                                    "../shared/data", "../../shared/data", "../../../shared/data"};
  for (const std::string& dir : candidates) {
    if (dir.empty()) continue;
    const std::string p = dir + "/" + rel;
    if (::access(p.c_str(), R_OK) == 0) return p;
  }
  return std::string();
}

inline std::string TempPath(const char* name) {
  const char* dir = std::getenv("TMPDIR");
  std::string p = (dir && *dir) ? dir : "/tmp";
  p += "/rbslam_port_file_";
  p += std::to_string(static_cast<long>(::getpid()));
  p += "_";
  p += name;
  return p;
}

inline void WriteText(const std::string& path, const std::string& text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  std::fwrite(text.data(), 1, text.size(), f);
  std::fclose(f);
}

inline void WriteGz(const std::string& path, const std::string& text) {
  gzFile f = gzopen(path.c_str(), "wb");
  gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
  gzclose(f);
}

inline std::string ReadAll(const std::string& path) {
  std::string out;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return out;
  char buf[4096];
  size_t n;
  while ((n = std::fread(buf, 1, sizeof(buf), f)) > 0) out.append(buf, n);
  std::fclose(f);
  return out;
}

/// "FLASER n r.. x y th ox oy oth ts host lts" with n equal ranges.
inline std::string Flaser(int n, double r, double x, double y, double th, double ts = 1.0) {
  std::string s = "FLASER " + std::to_string(n);
  char b[64];
  for (int i = 0; i < n; ++i) {
    std::snprintf(b, sizeof(b), " %g", r);
    s += b;
  }
  std::snprintf(b, sizeof(b), " %g %g %g %g %g %g", x, y, th, x, y, th);
  s += b;
  std::snprintf(b, sizeof(b), " %g host %g", ts, ts);
  s += b;
  return s;
}

inline std::string Odom(double x, double y, double th, double ts = 1.0) {
  char b[160];
  std::snprintf(b, sizeof(b), "ODOM %g %g %g 0 0 0 %g host %g", x, y, th, ts, ts);
  return b;
}

}  // namespace rbslam::test
