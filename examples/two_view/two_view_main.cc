// rbslam_two_view: two-view motion hypotheses from pixel correspondences by exhaustive
// pose-space search (Tomono, ICRA 2007).
//
//   rbslam_two_view MATCHES.txt --fx F --fy F --cx C --cy C [options]
//
// MATCHES.txt: one match per line, "x1 y1 x2 y2" in pixels (image 1, then image 2);
// '#' starts a comment; blank lines are ignored. At most 64 matches, at least 5.
// Options:
//   --k1 --k2 --p1 --p2 --k3 V   radial-tangential distortion (OpenCV order), default 0
//   --range-deg D                half-range of roll, pitch, yaw around the centre (10)
//   --step-deg D                 grid step (1)
//   --coarse-to-fine             coarse-to-fine search instead of the full grid
//   --gyro RX RY RZ              integrated gyro rotation vector camera1_R_camera2 [deg]:
//                                the grid centre (use a tighter --range-deg with it)
//   --h1 V                       step-3 threshold relative to the best score (0.7)
//   --max-hypotheses N           at most N hypotheses (16)
//   --outlier-px PX              step-5 outlier threshold, pixels (1.5; uses fx)
//   --candidates                 also print the raw step-3 candidates (grid rotations)
//   --expect-rpy R P Y           check mode: exit 5 unless the best hypothesis has these
//   --expect-tol-deg D             roll, pitch, yaw [deg] within D (1); also prints which
//                                  hypotheses (of all, not only the best) are within D
// Exit status: 0 ok; 1 usage; 2 bad input file; 3 no hypothesis; 4 search error;
// 5 --expect-rpy not met (by the best hypothesis).
// Flags of a hypothesis (README.md): degenerate = pure rotation, t not estimated (printed 0);
// low-parallax = median inlier parallax < 1 deg, t poorly conditioned; at-edge = the grid
// rotation it came from lies on the search region's boundary (the truth may be outside:
// widen --range-deg or recentre with --gyro); refined = the nonlinear refinement converged.
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "rbslam/base/static_vector.h"
#include "rbslam/geometry/pinhole_camera.h"
#include "rbslam/mono/pose_search.h"

namespace {

using rbslam::So3f;
using rbslam::Vec2f;
using rbslam::Vec3f;
using rbslam::mono::MotionHypothesis;

constexpr std::size_t kMaxMatches = 64;
constexpr std::size_t kMinMatches = 5;
constexpr float kRadToDeg = 57.29577951308232f;

struct Options {
  const char* path = nullptr;
  float fx = NAN, fy = NAN, cx = NAN, cy = NAN;
  rbslam::RadTanDistortion<float> distortion;
  float range_deg = 10.0f;
  float step_deg = 1.0f;
  bool coarse_to_fine = false;
  bool gyro = false;
  Vec3f gyro_deg = Vec3f::Zero();
  float h1 = 0.7f;
  int max_hypotheses = 16;
  float outlier_px = 1.5f;
  bool candidates = false;
  bool expect = false;
  Vec3f expect_rpy_deg = Vec3f::Zero();
  float expect_tol_deg = 1.0f;
};

void Usage() {
  std::fprintf(stderr,
               "usage: rbslam_two_view MATCHES.txt --fx F --fy F --cx C --cy C\n"
               "         [--k1 V --k2 V --p1 V --p2 V --k3 V] [--range-deg D] [--step-deg D]\n"
               "         [--coarse-to-fine] [--gyro RX RY RZ (deg)] [--h1 V]\n"
               "         [--max-hypotheses N] [--outlier-px PX] [--candidates]\n"
               "         [--expect-rpy R P Y [--expect-tol-deg D]]\n"
               "MATCHES.txt: one 'x1 y1 x2 y2' pixel match per line, '#' comments, 5..64 lines\n"
               "Output: one line per hypothesis, best (lowest robust cost) first; flags:\n"
               "  degenerate    pure rotation: the inliers are explained by R alone, t is not\n"
               "                estimated (printed as 0)\n"
               "  low-parallax  median inlier parallax below 1 deg: t is poorly conditioned\n"
               "  at-edge       found on the boundary of the search region: the true rotation\n"
               "                may lie outside (widen --range-deg or recentre with --gyro)\n"
               "  refined       the nonlinear refinement ran and converged\n"
               "--expect-rpy: exit 5 unless the best hypothesis is within the tolerance; it also\n"
               "prints the hypotheses within it ('any within tolerance: 0 3' or 'none').\n");
}

/// Parses a whole argument as a finite float.
bool ParseFloat(const char* s, float* out) {
  char* end = nullptr;
  errno = 0;
  const float v = std::strtof(s, &end);
  if (end == s || *end != '\0' || errno == ERANGE || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

bool ParseArgs(int argc, char** argv, Options* o) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&](float* out) {
      if (i + 1 >= argc || !ParseFloat(argv[i + 1], out)) {
        std::fprintf(stderr, "rbslam_two_view: %s needs a finite number\n", a.c_str());
        return false;
      }
      ++i;
      return true;
    };
    bool ok = true;
    if (a == "--fx") ok = value(&o->fx);
    else if (a == "--fy") ok = value(&o->fy);
    else if (a == "--cx") ok = value(&o->cx);
    else if (a == "--cy") ok = value(&o->cy);
    else if (a == "--k1") ok = value(&o->distortion.k1);
    else if (a == "--k2") ok = value(&o->distortion.k2);
    else if (a == "--p1") ok = value(&o->distortion.p1);
    else if (a == "--p2") ok = value(&o->distortion.p2);
    else if (a == "--k3") ok = value(&o->distortion.k3);
    else if (a == "--range-deg") ok = value(&o->range_deg);
    else if (a == "--step-deg") ok = value(&o->step_deg);
    else if (a == "--h1") ok = value(&o->h1);
    else if (a == "--outlier-px") ok = value(&o->outlier_px);
    else if (a == "--expect-tol-deg") ok = value(&o->expect_tol_deg);
    else if (a == "--coarse-to-fine") o->coarse_to_fine = true;
    else if (a == "--candidates") o->candidates = true;
    else if (a == "--max-hypotheses") {
      float v = 0.0f;
      ok = value(&v) && v >= 1.0f && v <= 16.0f && v == std::floor(v);
      o->max_hypotheses = static_cast<int>(v);
      if (!ok) std::fprintf(stderr, "rbslam_two_view: --max-hypotheses must be 1..16\n");
    } else if (a == "--gyro" || a == "--expect-rpy") {
      Vec3f v;
      ok = value(&v.x()) && value(&v.y()) && value(&v.z());
      if (a == "--gyro") {
        o->gyro = true;
        o->gyro_deg = v;
      } else {
        o->expect = true;
        o->expect_rpy_deg = v;
      }
    } else if (a == "--help" || a == "-h") {
      Usage();
      std::exit(0);
    } else if (!a.empty() && a[0] == '-') {
      std::fprintf(stderr, "rbslam_two_view: unknown option '%s'\n", a.c_str());
      ok = false;
    } else if (o->path == nullptr) {
      o->path = argv[i];
    } else {
      std::fprintf(stderr, "rbslam_two_view: more than one input file ('%s')\n", argv[i]);
      ok = false;
    }
    if (!ok) return false;
  }
  if (o->path == nullptr) {
    std::fprintf(stderr, "rbslam_two_view: no input file\n");
    return false;
  }
  if (std::isnan(o->fx) || std::isnan(o->fy) || std::isnan(o->cx) || std::isnan(o->cy)) {
    std::fprintf(stderr, "rbslam_two_view: --fx, --fy, --cx and --cy are required\n");
    return false;
  }
  if (!(o->range_deg >= 0.0f) || !(o->step_deg > 0.0f) || !(o->outlier_px > 0.0f) ||
      !(o->h1 > 0.0f && o->h1 <= 1.0f) || !(o->expect_tol_deg > 0.0f)) {
    std::fprintf(stderr, "rbslam_two_view: option out of range\n");
    return false;
  }
  return true;
}

/// Reads "x1 y1 x2 y2" lines. On error prints "FILE:LINE: reason" and returns false.
bool ReadMatches(const char* path, Vec2f* p1, Vec2f* p2, std::size_t* count,
                 std::size_t* line_of) {
  std::FILE* f = std::fopen(path, "r");
  if (f == nullptr) {
    std::fprintf(stderr, "rbslam_two_view: %s: cannot open (%s)\n", path, std::strerror(errno));
    return false;
  }
  char line[512];
  std::size_t line_no = 0;
  std::size_t n = 0;
  bool ok = true;
  while (ok && std::fgets(line, sizeof(line), f) != nullptr) {
    ++line_no;
    const std::size_t len = std::strlen(line);
    if (len == sizeof(line) - 1 && line[len - 1] != '\n' && !std::feof(f)) {
      std::fprintf(stderr, "%s:%zu: line too long (over %zu characters)\n", path, line_no,
                   sizeof(line) - 2);
      ok = false;
      break;
    }
    if (char* hash = std::strchr(line, '#')) *hash = '\0';
    for (std::size_t e = std::strlen(line); e > 0 && std::strchr(" \t\r\n", line[e - 1]); --e) {
      line[e - 1] = '\0';
    }
    char* s = line;
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') ++s;
    if (*s == '\0') continue;  // blank or comment
    float v[4];
    for (int k = 0; k < 4 && ok; ++k) {
      char* end = nullptr;
      errno = 0;
      v[k] = std::strtof(s, &end);
      if (end == s) {
        std::fprintf(stderr,
                     "%s:%zu: expected 4 numbers 'x1 y1 x2 y2', could not parse value %d\n",
                     path, line_no, k + 1);
        ok = false;
      } else if (!std::isfinite(v[k]) || errno == ERANGE) {
        std::fprintf(stderr, "%s:%zu: value %d is not a finite number\n", path, line_no, k + 1);
        ok = false;
      }
      s = end;
    }
    if (!ok) break;
    while (*s == ' ' || *s == '\t' || *s == '\r' || *s == '\n') ++s;
    if (*s != '\0') {
      std::fprintf(stderr, "%s:%zu: unexpected text after 4 numbers: '%.20s'\n", path, line_no,
                   s);
      ok = false;
      break;
    }
    if (n == kMaxMatches) {
      std::fprintf(stderr, "%s:%zu: too many matches (at most %zu)\n", path, line_no,
                   kMaxMatches);
      ok = false;
      break;
    }
    p1[n] = Vec2f(v[0], v[1]);
    p2[n] = Vec2f(v[2], v[3]);
    line_of[n] = line_no;
    ++n;
  }
  if (ok && std::ferror(f)) {
    std::fprintf(stderr, "rbslam_two_view: %s: read error\n", path);
    ok = false;
  }
  std::fclose(f);
  if (ok && n < kMinMatches) {
    std::fprintf(stderr, "%s: too few matches: %zu (at least %zu)\n", path, n, kMinMatches);
    ok = false;
  }
  *count = n;
  return ok;
}

std::string FlagText(std::uint8_t flags) {
  using namespace rbslam::mono;
  std::string s;
  auto add = [&](MotionHypothesisFlag f, const char* name) {
    if ((flags & f) != 0) s += (s.empty() ? "" : ",") + std::string(name);
  };
  add(kHypothesisDegenerate, "degenerate");
  add(kHypothesisLowParallax, "low-parallax");
  add(kHypothesisRefined, "refined");
  add(kHypothesisCheiralityFailed, "cheirality-failed");
  add(kHypothesisAtRegionEdge, "at-edge");
  return s.empty() ? "-" : s;
}

// Large objects in static storage.
rbslam::mono::PoseSearch<64, 16> g_search;
rbslam::StaticVector<MotionHypothesis, 16> g_out;

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (!ParseArgs(argc, argv, &o)) {
    Usage();
    return 1;
  }
  const auto camera = rbslam::PinholeCamera<float>::Create(
      o.fx, o.fy, o.cx, o.cy, static_cast<std::int32_t>(std::ceil(2.0f * o.cx + 1.0f)),
      static_cast<std::int32_t>(std::ceil(2.0f * o.cy + 1.0f)), o.distortion);
  if (!camera.ok()) {
    std::fprintf(stderr, "rbslam_two_view: bad intrinsics (%s): need fx, fy > 0, cx, cy >= 0\n",
                 camera.status().str());
    return 1;
  }

  Vec2f pixel1[kMaxMatches];
  Vec2f pixel2[kMaxMatches];
  std::size_t line_of[kMaxMatches];
  std::size_t n = 0;
  if (!ReadMatches(o.path, pixel1, pixel2, &n, line_of)) return 2;
  Vec3f q1[kMaxMatches];
  Vec3f q2[kMaxMatches];
  for (std::size_t i = 0; i < n; ++i) {
    if (!camera.value().Unproject(pixel1[i], &q1[i]) ||
        !camera.value().Unproject(pixel2[i], &q2[i])) {
      std::fprintf(stderr, "%s:%zu: pixel cannot be unprojected with these intrinsics\n",
                   o.path, line_of[i]);
      return 2;
    }
  }

  rbslam::mono::RotationSearchRegion region =
      rbslam::mono::RotationSearchRegion::Identity(o.range_deg, o.step_deg);
  if (o.gyro) region.center = So3f::Exp(o.gyro_deg / kRadToDeg);
  rbslam::mono::PoseSearchConfig config;
  config.h1 = o.h1;
  config.max_hypotheses = static_cast<std::uint8_t>(o.max_hypotheses);
  config.outlier_threshold_rad = o.outlier_px / o.fx;

  const auto t0 = std::chrono::steady_clock::now();
  const rbslam::Span<const Vec3f> s1(q1, n);
  const rbslam::Span<const Vec3f> s2(q2, n);
  // The default's 2-step lattice covers at most ±11 steps (11³ level-0 cells); wider regions
  // take Balanced() (a 4-step lattice).
  const bool wide = o.range_deg / o.step_deg > 11.5f;
  const rbslam::mono::CoarseToFineConfig c2f =
      wide ? rbslam::mono::CoarseToFineConfig::Balanced() : rbslam::mono::CoarseToFineConfig();
  const rbslam::Status status = o.coarse_to_fine
                                    ? g_search.SearchCoarseToFine(s1, s2, region, config, c2f, &g_out)
                                    : g_search.Search(s1, s2, region, config, &g_out);
  const auto t1 = std::chrono::steady_clock::now();
  const Vec3f center_rpy = region.center.ToRollPitchYaw() * kRadToDeg;
  std::printf("# %s: %zu matches; grid centre rpy %+.2f %+.2f %+.2f deg, +-%.2f deg at %.2f deg;"
              " %s\n",
              o.path, n, static_cast<double>(center_rpy.x()), static_cast<double>(center_rpy.y()),
              static_cast<double>(center_rpy.z()), static_cast<double>(o.range_deg),
              static_cast<double>(o.step_deg),
              !o.coarse_to_fine ? "full grid"
                                : (wide ? "coarse-to-fine, Balanced()" : "coarse-to-fine"));
  if (status == rbslam::Status::NotFound()) {
    std::printf("# no hypothesis: no vote reached the minimum score, or no refined hypothesis "
                "kept %u inliers (all outliers?)\n", static_cast<unsigned>(config.min_inliers));
    return 3;
  }
  if (!status.ok()) {
    std::fprintf(stderr, "rbslam_two_view: search failed: %s\n", status.str());
    return 4;
  }
  std::printf("# rotations scored %u, step-3 candidates %zu, hypotheses %zu, %.3f ms\n",
              g_search.rotations_scored(), g_search.candidates().size(), g_out.size(),
              std::chrono::duration<double, std::milli>(t1 - t0).count());
  std::printf("# %3s %9s %9s %9s %8s %8s %8s %6s %7s %9s  %s\n", "hyp", "roll_deg", "pitch_deg",
              "yaw_deg", "tx", "ty", "tz", "score", "inliers", "rms_px", "flags");
  for (std::size_t k = 0; k < g_out.size(); ++k) {
    const MotionHypothesis& h = g_out[k];
    const Vec3f rpy = h.camera1_R_camera2.ToRollPitchYaw() * kRadToDeg;
    std::printf("  %3zu %+9.3f %+9.3f %+9.3f %+8.4f %+8.4f %+8.4f %6u %7u %9.3f  %s\n", k,
                static_cast<double>(rpy.x()), static_cast<double>(rpy.y()),
                static_cast<double>(rpy.z()), static_cast<double>(h.camera1_t_camera2.x()),
                static_cast<double>(h.camera1_t_camera2.y()),
                static_cast<double>(h.camera1_t_camera2.z()), static_cast<unsigned>(h.score),
                static_cast<unsigned>(h.inlier_count), static_cast<double>(h.rms_error * o.fx),
                FlagText(h.flags).c_str());
  }
  if (o.candidates) {
    std::printf("# step-3 candidates (grid rotations, before refinement)\n");
    std::printf("# %3s %9s %9s %9s %8s %8s %8s %6s\n", "cand", "roll_deg", "pitch_deg", "yaw_deg",
                "tx", "ty", "tz", "score");
    const auto candidates = g_search.candidates();
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const rbslam::mono::RotationCandidate& c = candidates[k];
      const Vec3f rpy = c.roll_pitch_yaw * kRadToDeg;
      std::printf("  %3zu %+9.3f %+9.3f %+9.3f %+8.4f %+8.4f %+8.4f %6u\n", k,
                  static_cast<double>(rpy.x()), static_cast<double>(rpy.y()),
                  static_cast<double>(rpy.z()), static_cast<double>(c.camera1_t_camera2.x()),
                  static_cast<double>(c.camera1_t_camera2.y()),
                  static_cast<double>(c.camera1_t_camera2.z()), static_cast<unsigned>(c.score));
    }
  }
  if (o.expect) {
    if (g_out.empty()) return 5;
    auto within_tolerance = [&o](const MotionHypothesis& h) {
      const Vec3f rpy = h.camera1_R_camera2.ToRollPitchYaw() * kRadToDeg;
      bool within = true;
      for (int k = 0; k < 3; ++k) {
        float d = std::fabs(rpy(k) - o.expect_rpy_deg(k));
        if (d > 180.0f) d = 360.0f - d;
        within = within && d <= o.expect_tol_deg;
      }
      return within;
    };
    const bool within = within_tolerance(g_out[0]);
    std::string any;
    for (std::size_t k = 0; k < g_out.size(); ++k) {
      if (within_tolerance(g_out[k])) any += " " + std::to_string(k);
    }
    std::printf("# expect rpy %+.2f %+.2f %+.2f +- %.2f deg: %s; any within tolerance:%s\n",
                static_cast<double>(o.expect_rpy_deg.x()),
                static_cast<double>(o.expect_rpy_deg.y()),
                static_cast<double>(o.expect_rpy_deg.z()), static_cast<double>(o.expect_tol_deg),
                within ? "ok" : "NOT MET", any.empty() ? " none" : any.c_str());
    if (!within) return 5;
  }
  return 0;
}
