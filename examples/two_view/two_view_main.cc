// rbslam_two_view: two-view motion hypotheses from pixel correspondences by exhaustive
// pose-space search (Tomono, ICRA 2007).
//
//   rbslam_two_view MATCHES.txt --fx F --fy F --cx C --cy C [flags]
//
// MATCHES.txt: one match per line, "x1 y1 x2 y2" in pixels (image 1, then image 2);
// '#' starts a comment; blank lines are ignored. At most 64 matches, at least 5. Every flag,
// its range and default, the output's hypothesis flags and the exit codes: --help.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cli/flags.h"
#include "cli/report.h"
#include "rbslam/base/static_vector.h"
#include "rbslam/geometry/pinhole_camera.h"
#include "rbslam/mono/pose_search.h"
#include "rbslam/port_file/matches_reader.h"

namespace {

using rbslam::So3f;
using rbslam::Vec2f;
using rbslam::Vec3f;
using rbslam::mono::MotionHypothesis;
namespace cli = rbslam::cli;

constexpr const char* kProgram = "rbslam_two_view";
constexpr std::size_t kMaxMatches = 64;
constexpr std::size_t kMinMatches = 5;
constexpr float kRadToDeg = 57.29577951308232f;
/// Largest principal point accepted [px]: the image is taken as ceil(2 c + 1) pixels wide.
constexpr float kMaxPrincipalPoint = 100000.0f;

struct Options {
  std::string path;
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
  bool strict = false;
};

void DeclareFlags(cli::Flags& f, Options& o, std::vector<std::string>* files) {
  f.Positional("MATCHES.txt", files, 1, 1,
               "one 'x1 y1 x2 y2' pixel match per line, '#' comments, 5..64 matches");
  f.Float("--fx", &o.fx, 1e-3f, 1e6f, "px", "focal length x (required)").DefaultText("");
  f.Float("--fy", &o.fy, 1e-3f, 1e6f, "px", "focal length y (required)").DefaultText("");
  f.Float("--cx", &o.cx, 0.0f, kMaxPrincipalPoint, "px",
          "principal point x (required; image width taken as ceil(2 cx + 1))").DefaultText("");
  f.Float("--cy", &o.cy, 0.0f, kMaxPrincipalPoint, "px",
          "principal point y (required; image height taken as ceil(2 cy + 1))").DefaultText("");
  f.Float("--k1", &o.distortion.k1, -100.0f, 100.0f, "", "radial distortion (OpenCV order)");
  f.Float("--k2", &o.distortion.k2, -100.0f, 100.0f, "", "radial distortion");
  f.Float("--p1", &o.distortion.p1, -10.0f, 10.0f, "", "tangential distortion");
  f.Float("--p2", &o.distortion.p2, -10.0f, 10.0f, "", "tangential distortion");
  f.Float("--k3", &o.distortion.k3, -100.0f, 100.0f, "", "radial distortion");
  f.Float("--range-deg", &o.range_deg, 0.0f, 90.0f, "deg",
          "half-range of roll, pitch, yaw around the centre");
  f.Float("--step-deg", &o.step_deg, 0.01f, 30.0f, "deg", "grid step");
  f.Switch("--coarse-to-fine", &o.coarse_to_fine, "coarse-to-fine search instead of the full grid");
  f.Floats("--gyro", o.gyro_deg.data(), 3, -180.0f, 180.0f, "deg", "RX RY RZ",
           "integrated gyro rotation vector camera1_R_camera2: the grid centre (use a tighter "
           "--range-deg with it)", &o.gyro);
  f.Float("--h1", &o.h1, 0.01f, 1.0f, "", "step-3 threshold relative to the best score");
  f.Int("--max-hypotheses", &o.max_hypotheses, 1, 16, "at most N hypotheses");
  f.Float("--outlier-px", &o.outlier_px, 0.001f, 1000.0f, "px", "step-5 outlier threshold (uses fx)");
  f.Switch("--candidates", &o.candidates, "also print the raw step-3 candidates (grid rotations)");
  f.Floats("--expect-rpy", o.expect_rpy_deg.data(), 3, -180.0f, 180.0f, "deg", "R P Y",
           "check mode: exit 5 unless the best hypothesis has these roll, pitch, yaw; also "
           "prints which hypotheses (of all) are within the tolerance", &o.expect);
  f.Float("--expect-tol-deg", &o.expect_tol_deg, 0.001f, 180.0f, "deg", "--expect-rpy tolerance");
  f.Strict(&o.strict);
  f.Section("inputs",
            "  MATCHES.txt; every pixel must lie within the image extended by one image size on\n"
            "  each side (the image is ceil(2 cx + 1) x ceil(2 cy + 1) px)");
  f.Section("output (stdout): one line per hypothesis, best (lowest robust cost) first; flags",
            "  degenerate    pure rotation or no motion: the inliers are explained by R alone, t\n"
            "                is not estimated (printed as 0); also a warning on stderr\n"
            "  low-parallax  median inlier parallax below 1 deg: t is poorly conditioned\n"
            "  at-edge       found on the boundary of the search region: the true rotation\n"
            "                may lie outside (widen --range-deg or recentre with --gyro)\n"
            "  refined       the nonlinear refinement ran and converged");
  f.Section("check mode (--expect-rpy): the lines after the table",
            "  '# expect rpy ...: ok|NOT MET; any within tolerance: K...' the printed hypotheses\n"
            "      within the tolerance (every angle), by rank (0 = best); 'none' if no one is\n"
            "  '# expect: refined hypotheses ...' the same over every hypothesis the search kept\n"
            "      (also those beyond --max-hypotheses), and the closest one's rank and error\n"
            "  '# expect: step-3 candidates ...' the grid rotations before refinement, by vote\n"
            "      score (the first 16): the expected rotation reached step 3 at this rank\n"
            "  a miss whose best is at-edge: the rotation may lie outside the region; low-parallax\n"
            "  or degenerate: R may be right while t is not (or is not estimated)");
  f.ExitCodes({{cli::kExitOk, nullptr},
               {cli::kExitRuntime, "the search failed (its status named)"},
               {cli::kExitUsage, nullptr},
               {cli::kExitIo, "MATCHES.txt (file:line and the value named)"},
               {cli::kExitNothing, "no hypothesis (no vote reached the minimum score: all outliers?)"},
               {cli::kExitCheckFailed, "--expect-rpy not met by the best hypothesis"},
               {cli::kExitWarnings, "the best hypothesis is degenerate (no translation)"}});
}

/// Parses the command line; -1 to go on, else the exit code (0 after --help; else printed).
int ParseArgs(int argc, char** argv, Options* o) {
  std::vector<std::string> files;
  cli::Flags flags(kProgram, "MATCHES.txt --fx F --fy F --cx C --cy C [flags]",
                   "Two-view motion hypotheses from pixel matches by pose-space search (Tomono,\n"
                   "ICRA 2007).");
  DeclareFlags(flags, *o, &files);
  if (int rc = cli::kExitOk; !flags.Parse(argc, argv, &rc)) return rc;
  o->path = files[0];
  if (std::isnan(o->fx) || std::isnan(o->fy) || std::isnan(o->cx) || std::isnan(o->cy)) {
    return flags.UsageError("--fx, --fy, --cx and --cy are required");
  }
  return -1;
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
  if (const int rc = ParseArgs(argc, argv, &o); rc >= 0) return rc;
  // cx, cy <= kMaxPrincipalPoint (flag ranges): the image size fits an int32.
  const float width = std::ceil(2.0f * o.cx + 1.0f);
  const float height = std::ceil(2.0f * o.cy + 1.0f);
  const auto camera = rbslam::PinholeCamera<float>::Create(
      o.fx, o.fy, o.cx, o.cy, static_cast<std::int32_t>(width), static_cast<std::int32_t>(height),
      o.distortion);
  if (!camera.ok()) {
    return cli::Fail(cli::kExitUsage, kProgram, "the camera rejected the intrinsics (%s)",
                     camera.status().str());
  }

  // The matches file through port_file's reader (NUL bytes, long lines, every number checked):
  // pixels must lie within the image extended by one image size on each side.
  const char* path = o.path.c_str();
  rbslam::port_file::MatchesReaderOptions ro;
  ro.min_matches = kMinMatches;
  ro.max_matches = kMaxMatches;
  ro.x_min = -width;
  ro.x_max = 2.0f * width;
  ro.y_min = -height;
  ro.y_max = 2.0f * height;
  std::vector<rbslam::port_file::PixelMatch> matches;
  rbslam::port_file::ReadError error;
  const rbslam::Status read = rbslam::port_file::ReadMatches(path, ro, &matches, &error);
  if (!read.ok()) {
    if (error.line > 0) {
      std::fprintf(stderr, "%s:%u: %s\n", path, static_cast<unsigned>(error.line), error.reason);
    } else {
      std::fprintf(stderr, "%s: %s\n", path, error.reason);
    }
    if (read == rbslam::Status::OutOfRange() && error.line > 0) {
      std::fprintf(stderr, "%s: (the image is %g x %g px, from 2 cx + 1 and 2 cy + 1; pixels are "
                   "accepted with one image size of margin)\n", kProgram,
                   static_cast<double>(width), static_cast<double>(height));
    }
    return cli::kExitIo;
  }
  const std::size_t n = matches.size();
  Vec2f pixel1[kMaxMatches];
  Vec2f pixel2[kMaxMatches];
  std::size_t line_of[kMaxMatches];
  for (std::size_t i = 0; i < n; ++i) {
    pixel1[i] = Vec2f(matches[i].x1, matches[i].y1);
    pixel2[i] = Vec2f(matches[i].x2, matches[i].y2);
    line_of[i] = matches[i].line;
  }
  std::size_t still = 0;
  for (std::size_t i = 0; i < n; ++i) still += pixel1[i] == pixel2[i] ? 1 : 0;
  if (still == n) {
    return cli::Fail(cli::kExitNothing, kProgram,
                     "%s: all %zu matches have zero displacement (x2 = x1, y2 = y1): no motion, "
                     "nothing to estimate", path, n);
  }
  Vec3f q1[kMaxMatches];
  Vec3f q2[kMaxMatches];
  for (std::size_t i = 0; i < n; ++i) {
    if (!camera.value().Unproject(pixel1[i], &q1[i]) ||
        !camera.value().Unproject(pixel2[i], &q2[i])) {
      std::fprintf(stderr, "%s:%zu: pixel cannot be unprojected with these intrinsics\n", path,
                   line_of[i]);
      return cli::kExitIo;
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
              path, n, static_cast<double>(center_rpy.x()), static_cast<double>(center_rpy.y()),
              static_cast<double>(center_rpy.z()), static_cast<double>(o.range_deg),
              static_cast<double>(o.step_deg),
              !o.coarse_to_fine ? "full grid"
                                : (wide ? "coarse-to-fine, Balanced()" : "coarse-to-fine"));
  if (status == rbslam::Status::NotFound()) {
    std::printf("# no hypothesis: no vote reached the minimum score, or no refined hypothesis "
                "kept %u inliers (all outliers?)\n", static_cast<unsigned>(config.min_inliers));
    return cli::Fail(cli::kExitNothing, kProgram, "%s: no hypothesis", path);
  }
  if (!status.ok()) {
    return cli::Fail(cli::kExitRuntime, kProgram, "the search failed: %s", status.str());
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
    if (g_out.empty()) return cli::kExitCheckFailed;
    // Largest of the roll, pitch, yaw differences to the expected angles [deg].
    auto error_deg = [&o](const Vec3f& rpy_deg) {
      float worst = 0.0f;
      for (int k = 0; k < 3; ++k) {
        float d = std::fabs(rpy_deg(k) - o.expect_rpy_deg(k));
        if (d > 180.0f) d = 360.0f - d;
        worst = std::max(worst, d);
      }
      return worst;
    };
    auto hyp_error = [&error_deg](const MotionHypothesis& h) {
      return error_deg(h.camera1_R_camera2.ToRollPitchYaw() * kRadToDeg);
    };
    const bool within = hyp_error(g_out[0]) <= o.expect_tol_deg;
    std::string any;
    for (std::size_t k = 0; k < g_out.size(); ++k) {
      if (hyp_error(g_out[k]) <= o.expect_tol_deg) any += " " + std::to_string(k);
    }
    std::printf("# expect rpy %+.2f %+.2f %+.2f +- %.2f deg: %s; any within tolerance:%s\n",
                static_cast<double>(o.expect_rpy_deg.x()),
                static_cast<double>(o.expect_rpy_deg.y()),
                static_cast<double>(o.expect_rpy_deg.z()), static_cast<double>(o.expect_tol_deg),
                within ? "ok" : "NOT MET", any.empty() ? " none" : any.c_str());
    // Every refined hypothesis the search kept (also those beyond --max-hypotheses) and every
    // published step-3 candidate (grid rotations before refinement): ranks within the
    // tolerance, and the closest of each list with its error.
    auto ranks_line = [&o](const char* what, std::size_t count, auto&& error_of) {
      std::string ranks;
      std::size_t closest = 0;
      float closest_deg = 0.0f;
      for (std::size_t k = 0; k < count; ++k) {
        const float e = error_of(k);
        if (e <= o.expect_tol_deg) ranks += " " + std::to_string(k);
        if (k == 0 || e < closest_deg) {
          closest = k;
          closest_deg = e;
        }
      }
      if (count == 0) {
        std::printf("# expect: %s: none listed\n", what);
        return;
      }
      std::printf("# expect: %s within tolerance (rank, 0 = first, of %zu):%s; closest: rank %zu, "
                  "%.2f deg\n",
                  what, count, ranks.empty() ? " none" : ranks.c_str(), closest,
                  static_cast<double>(closest_deg));
    };
    const auto all = g_search.hypotheses();
    ranks_line("refined hypotheses (by cost)", all.size(),
               [&](std::size_t k) { return hyp_error(all[k]); });
    const auto candidates = g_search.candidates();
    ranks_line("step-3 candidates (by score)", candidates.size(), [&](std::size_t k) {
      return error_deg(candidates[k].roll_pitch_yaw * kRadToDeg);
    });
    if (!within) return cli::kExitCheckFailed;
  }
  cli::Warnings warnings(kProgram);
  if (!g_out.empty() && (g_out[0].flags & rbslam::mono::kHypothesisDegenerate) != 0) {
    warnings.Add("%s: the best hypothesis is degenerate: the matches are explained by a rotation "
                 "alone (no translation or no motion), t is not estimated", path);
  }
  return warnings.Finish(o.strict);
}
