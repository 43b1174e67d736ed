// rbslam_eval: compares an estimated trajectory with the ground truth (TUM format files):
// timestamp association, Sim(3) (default, monocular) or SE(3) alignment, ATE with the per-axis
// error spreads of Tomono's Fig. 4 table, RPE (TUM benchmark), optional SVG plot.
//
// Usage: rbslam_eval GT.txt EST.txt [--sim3|--se3] [--max-dt S] [--offset S] [--delta N]
//                    [--delta-unit frames|s] [--no-fallback] [--plot OUT.svg]
//                    [--landmarks FILE] [--gt-landmarks FILE] [--errors OUT.csv]
//                    [--gt-format tum|tsukuba|euroc] [--est-format F] [--period S]
//                    [--top-axes xy] [--side-axes xz]
// Exit codes: 0 ok, 2 bad arguments, 3 unreadable file / bad row (file:line) / plot not
// written, 4 too few associated poses or a degenerate alignment.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "mono_eval/evaluate.h"
#include "mono_eval/landmark_io.h"
#include "mono_eval/svg_plot.h"
#if RBSLAM_EVAL_HAVE_PORT_FILE
#include "rbslam/port_file/trajectory_reader.h"
#endif

namespace {

using namespace rbslam;
using namespace rbslam::mono_eval;

constexpr int kExitOk = 0;
constexpr int kExitArgs = 2;
constexpr int kExitFile = 3;
constexpr int kExitTooFew = 4;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

void Usage(std::FILE* f) {
  std::fprintf(f,
               "usage: rbslam_eval GT.txt EST.txt [--sim3|--se3] [--max-dt S] [--offset S]\n"
               "                   [--delta N] [--delta-unit frames|s] [--no-fallback]\n"
               "                   [--plot OUT.svg] [--landmarks FILE] [--gt-landmarks FILE]\n"
               "                   [--errors OUT.csv] [--gt-format F] [--est-format F]\n"
               "                   [--period S] [--top-axes xy]\n"
               "                   [--side-axes xz]\n"
               "  GT, EST       TUM trajectories: 'timestamp tx ty tz qx qy qz qw' per line\n"
               "  --sim3        align with scale (default; monocular runs)\n"
               "  --se3         align without scale\n"
               "  --max-dt S    association tolerance [s] (default 0.02)\n"
               "  --offset S    added to the estimate's timestamps [s] (default 0)\n"
               "  --delta N     RPE step (default 1), in --delta-unit frames (default) or s\n"
               "  --no-fallback nearly collinear positions are an error instead of taking the\n"
               "                rotation from the orientations\n"
               "  --plot F      SVG: top and side views of both trajectories (+ landmarks)\n"
               "  --landmarks F 'x y z [c11 c12 c13 c21 .. c33]' per line, in the estimate's\n"
               "                frame (aligned like the trajectory), for the plot\n"
               "  --gt-landmarks F  the same format, in the ground-truth frame (not aligned)\n"
               "  --errors F    CSV of the per-pose errors after the alignment\n"
               "  --gt-format, --est-format  tum (default), tsukuba (groundtruth.txt of the\n"
               "                New Tsukuba set: 12 numbers per frame, cm) or euroc (ASL\n"
               "                state_groundtruth_estimate0/data.csv: the IMU body pose)\n"
               "  --period S    time between Tsukuba frames [s] (default 1, as TsukubaSource)\n"
               "  --top-axes, --side-axes  two of x, y, z for the views (default xy, xz), each\n"
               "                optionally flipped with '-': e.g. xz and z-y for a world in\n"
               "                camera axes (y down, z forward)\n"
               "exit: 0 ok, 2 bad arguments, 3 unreadable/bad file, 4 too few associated poses\n");
}

bool ParseNumber(const char* s, double* out) {
  char* end = nullptr;
  const double v = std::strtod(s, &end);
  if (end == s || *end != '\0' || !std::isfinite(v)) return false;
  *out = v;
  return true;
}

// Two axes, each one of x, y, z, optionally preceded by '-' (flipped): "xy", "xz", "z-y".
bool ParseAxes(const char* s, int out[2], bool flip[2]) {
  for (int k = 0; k < 2; ++k) {
    flip[k] = *s == '-';
    if (flip[k]) ++s;
    if (*s < 'x' || *s > 'z') return false;
    out[k] = *s - 'x';
    ++s;
  }
  return *s == '\0' && out[0] != out[1];
}

enum class Format { kTum, kTsukuba, kEuroc };

bool ParseFormat(const char* s, Format* f) {
  if (std::strcmp(s, "tum") == 0) {
    *f = Format::kTum;
  } else if (std::strcmp(s, "tsukuba") == 0) {
    *f = Format::kTsukuba;
  } else if (std::strcmp(s, "euroc") == 0) {
    *f = Format::kEuroc;
  } else {
    return false;
  }
  return true;
}

/// Reads a trajectory in `format`; the non-TUM formats go through port_file's readers.
Status ReadPoses(const char* path, Format format, double period_s, std::vector<StampedPose>* poses,
                 std::string* error) {
  if (format == Format::kTum) return ReadTumTrajectory(path, poses, error);
#if RBSLAM_EVAL_HAVE_PORT_FILE
  std::vector<port_file::StampedPose> in;
  port_file::ReadError e;
  e.file = path;
  const Status s = format == Format::kTsukuba
                       ? port_file::ReadTsukubaGroundTruth(path, &in, &e, period_s)
                       : port_file::ReadEurocGroundTruth(path, &in, &e);
  if (!s.ok()) {
    *error = std::string(path) + (e.line > 0 ? ":" + std::to_string(e.line) : std::string()) +
             ": " + (e.reason[0] != '\0' ? e.reason : s.str());
    return s;
  }
  poses->clear();
  for (const port_file::StampedPose& p : in) poses->push_back({p.timestamp_s, p.world_T_camera});
  return Status::Ok();
#else
  static_cast<void>(period_s);
  static_cast<void>(poses);
  *error = std::string(path) + ": this build has no port_file (only the TUM format)";
  return Status::Unavailable();
#endif
}

struct Args {
  const char* gt = nullptr;
  const char* est = nullptr;
  const char* plot = nullptr;
  const char* landmarks = nullptr;
  const char* gt_landmarks = nullptr;
  const char* errors = nullptr;
  Format gt_format = Format::kTum;
  Format est_format = Format::kTum;
  double period_s = 1.0;
  EvalOptions options;
  int top_axes[2] = {0, 1};
  int side_axes[2] = {0, 2};
  bool top_flip[2] = {false, false};
  bool side_flip[2] = {false, false};
};

// Returns -1 to go on, else the exit code.
int ParseArgs(int argc, char** argv, Args* a) {
  std::vector<const char*> positional;
  for (int i = 1; i < argc; ++i) {
    const std::string s = argv[i];
    const bool has_value = i + 1 < argc;
    auto need_value = [&]() {
      if (!has_value) std::fprintf(stderr, "rbslam_eval: %s needs a value\n", s.c_str());
      return has_value;
    };
    if (s == "--help" || s == "-h") {
      Usage(stdout);
      return kExitOk;
    } else if (s == "--sim3") {
      a->options.align.kind = AlignmentKind::kSim3;
    } else if (s == "--se3") {
      a->options.align.kind = AlignmentKind::kSe3;
    } else if (s == "--no-fallback") {
      a->options.align.orientation_fallback = false;
    } else if (s == "--max-dt" || s == "--offset" || s == "--delta") {
      if (!need_value()) return kExitArgs;
      double v = 0.0;
      if (!ParseNumber(argv[++i], &v)) {
        std::fprintf(stderr, "rbslam_eval: %s needs a finite number, got '%s'\n", s.c_str(),
                     argv[i]);
        return kExitArgs;
      }
      if (s == "--max-dt") {
        if (!(v > 0.0)) {
          std::fprintf(stderr, "rbslam_eval: --max-dt must be > 0\n");
          return kExitArgs;
        }
        a->options.max_dt_s = v;
      } else if (s == "--offset") {
        a->options.offset_s = v;
      } else {
        if (!(v > 0.0)) {
          std::fprintf(stderr, "rbslam_eval: --delta must be > 0\n");
          return kExitArgs;
        }
        a->options.rpe.delta = v;
      }
    } else if (s == "--gt-format" || s == "--est-format") {
      if (!need_value()) return kExitArgs;
      if (!ParseFormat(argv[++i], s == "--gt-format" ? &a->gt_format : &a->est_format)) {
        std::fprintf(stderr, "rbslam_eval: %s must be tum, tsukuba or euroc, got '%s'\n",
                     s.c_str(), argv[i]);
        return kExitArgs;
      }
    } else if (s == "--period") {
      if (!need_value()) return kExitArgs;
      if (!ParseNumber(argv[++i], &a->period_s) || !(a->period_s > 0.0)) {
        std::fprintf(stderr, "rbslam_eval: --period needs a number > 0, got '%s'\n", argv[i]);
        return kExitArgs;
      }
    } else if (s == "--delta-unit") {
      if (!need_value()) return kExitArgs;
      const std::string u = argv[++i];
      if (u == "frames" || u == "f") {
        a->options.rpe.unit = DeltaUnit::kFrames;
      } else if (u == "s" || u == "seconds") {
        a->options.rpe.unit = DeltaUnit::kSeconds;
      } else {
        std::fprintf(stderr, "rbslam_eval: --delta-unit must be 'frames' or 's', got '%s'\n",
                     u.c_str());
        return kExitArgs;
      }
    } else if (s == "--plot" || s == "--landmarks" || s == "--gt-landmarks" || s == "--errors") {
      if (!need_value()) return kExitArgs;
      const char** dst = s == "--plot"        ? &a->plot
                         : s == "--landmarks" ? &a->landmarks
                         : s == "--errors"    ? &a->errors
                                              : &a->gt_landmarks;
      *dst = argv[++i];
    } else if (s == "--top-axes" || s == "--side-axes") {
      if (!need_value()) return kExitArgs;
      const bool top = s == "--top-axes";
      if (!ParseAxes(argv[++i], top ? a->top_axes : a->side_axes,
                     top ? a->top_flip : a->side_flip)) {
        std::fprintf(stderr, "rbslam_eval: %s needs two different letters of x, y, z, each "
                     "optionally after '-' (e.g. xz, z-y)\n", s.c_str());
        return kExitArgs;
      }
    } else if (s.size() > 1 && s[0] == '-') {
      std::fprintf(stderr, "rbslam_eval: unknown option '%s'\n", s.c_str());
      Usage(stderr);
      return kExitArgs;
    } else {
      positional.push_back(argv[i]);
    }
  }
  if (positional.size() != 2) {
    std::fprintf(stderr, "rbslam_eval: need exactly two files, GT and EST (got %zu)\n",
                 positional.size());
    Usage(stderr);
    return kExitArgs;
  }
  if (a->options.rpe.unit == DeltaUnit::kFrames &&
      a->options.rpe.delta != std::floor(a->options.rpe.delta)) {
    std::fprintf(stderr, "rbslam_eval: --delta in frames must be an integer\n");
    return kExitArgs;
  }
  a->gt = positional[0];
  a->est = positional[1];
  return -1;
}

void Print(const Args& a, const EvalResult& r) {
  const Sim3& S = r.alignment.gt_S_est;
  const Vec3d rpy = So3<double>::FromMatrix(S.rotation).ToRollPitchYaw() * kRadToDeg;
  std::printf("ground truth %s: %zu poses; estimate %s: %zu poses; associated %zu (max dt %g s)\n",
              a.gt, r.gt_count, a.est, r.est_count, r.matches.size(), a.options.max_dt_s);
  std::printf("alignment: %s, rotation from %s (position spread ratio %.3g)\n",
              a.options.align.kind == AlignmentKind::kSim3 ? "Sim(3)" : "SE(3)",
              r.alignment.rotation_source == RotationSource::kPositions
                  ? "the positions (Umeyama)"
                  : "the orientations (positions nearly collinear)",
              r.alignment.spread_ratio);
  std::printf("  scale %.6f  rotation rpy [deg] %.4f %.4f %.4f  translation [m] %.4f %.4f %.4f\n",
              S.scale, rpy.x(), rpy.y(), rpy.z(), S.translation.x(), S.translation.y(),
              S.translation.z());
  const AteStats& e = r.ate;
  std::printf("ATE [m]: rmse %.6f  mean %.6f  median %.6f  max %.6f  (%.3f %% of the %.3f m path)\n",
              e.rmse_m, e.mean_m, e.median_m, e.max_m, e.rmse_percent, e.path_length_m);
  std::printf("position error [cm]: sigma x %.3f  y %.3f  z %.3f   (mean %.3f %.3f %.3f, "
              "rms %.3f %.3f %.3f)\n",
              100 * e.position_sigma_m.x(), 100 * e.position_sigma_m.y(),
              100 * e.position_sigma_m.z(), 100 * e.position_mean_m.x(),
              100 * e.position_mean_m.y(), 100 * e.position_mean_m.z(),
              100 * e.position_rms_m.x(), 100 * e.position_rms_m.y(), 100 * e.position_rms_m.z());
  std::printf("orientation error, body axes [deg]: sigma roll %.4f  pitch %.4f  yaw %.4f   (mean %.4f %.4f "
              "%.4f, rotation rmse %.4f)\n",
              kRadToDeg * e.rpy_sigma_rad.x(), kRadToDeg * e.rpy_sigma_rad.y(),
              kRadToDeg * e.rpy_sigma_rad.z(), kRadToDeg * e.rpy_mean_rad.x(),
              kRadToDeg * e.rpy_mean_rad.y(), kRadToDeg * e.rpy_mean_rad.z(),
              kRadToDeg * e.rotation_rmse_rad);
  std::printf("orientation error, world axes [deg]: sigma roll %.4f  pitch %.4f  yaw %.4f   "
              "(mean %.4f %.4f %.4f)\n",
              kRadToDeg * e.rpy_world_sigma_rad.x(), kRadToDeg * e.rpy_world_sigma_rad.y(),
              kRadToDeg * e.rpy_world_sigma_rad.z(), kRadToDeg * e.rpy_world_mean_rad.x(),
              kRadToDeg * e.rpy_world_mean_rad.y(), kRadToDeg * e.rpy_world_mean_rad.z());
  const RpeStats& p = r.rpe;
  const char* unit = a.options.rpe.unit == DeltaUnit::kFrames ? "frames" : "s";
  if (p.count == 0) {
    std::printf("RPE (delta %g %s): no pairs (trajectory shorter than delta)\n",
                a.options.rpe.delta, unit);
  } else {
    std::printf("RPE (delta %g %s, %zu pairs%s): trans [m] rmse %.6f  mean %.6f  median %.6f  "
                "max %.6f; rot [deg] rmse %.4f  mean %.4f  max %.4f\n",
                a.options.rpe.delta, unit, p.count,
                a.options.align.kind == AlignmentKind::kSim3 ? ", estimate scaled by s" : "",
                p.trans_rmse_m, p.trans_mean_m, p.trans_median_m, p.trans_max_m,
                kRadToDeg * p.rot_rmse_rad, kRadToDeg * p.rot_mean_rad, kRadToDeg * p.rot_max_rad);
  }
}

// One row per matched pose: time, position error e = t_est' - t_gt [m], |e|, and the roll,
// pitch, yaw of R_gt^T R_est' [deg] (metrics.h).
bool WriteErrors(const char* path, const EvalResult& r) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return false;
  std::fprintf(f, "timestamp_s,ex_m,ey_m,ez_m,e_m,roll_deg,pitch_deg,yaw_deg\n");
  for (std::size_t i = 0; i < r.gt.size(); ++i) {
    const Vec3d e = r.est_aligned[i].translation() - r.gt[i].translation();
    const Vec3d rpy =
        (r.gt[i].rotation().Inverse() * r.est_aligned[i].rotation()).ToRollPitchYaw() * kRadToDeg;
    std::fprintf(f, "%.6f,%.6f,%.6f,%.6f,%.6f,%.5f,%.5f,%.5f\n", r.times_s[i], e.x(), e.y(),
                 e.z(), e.norm(), rpy.x(), rpy.y(), rpy.z());
  }
  const bool ok = std::ferror(f) == 0;
  return std::fclose(f) == 0 && ok;
}

}  // namespace

int main(int argc, char** argv) {
  Args a;
  const int parsed = ParseArgs(argc, argv, &a);
  if (parsed >= 0) return parsed;
  std::vector<StampedPose> gt, est;
  std::string error;
  if (!ReadPoses(a.gt, a.gt_format, a.period_s, &gt, &error).ok() ||
      !ReadPoses(a.est, a.est_format, a.period_s, &est, &error).ok()) {
    std::fprintf(stderr, "rbslam_eval: %s\n", error.c_str());
    return kExitFile;
  }
  std::vector<Landmark> landmarks, gt_landmarks;
  if ((a.landmarks != nullptr && !ReadLandmarks(a.landmarks, &landmarks, &error).ok()) ||
      (a.gt_landmarks != nullptr && !ReadLandmarks(a.gt_landmarks, &gt_landmarks, &error).ok())) {
    std::fprintf(stderr, "rbslam_eval: %s\n", error.c_str());
    return kExitFile;
  }
  EvalResult r;
  const Status s = Evaluate(gt, est, a.options, &r, &error);
  if (!s.ok()) {
    std::fprintf(stderr, "rbslam_eval: %s\n", error.c_str());
    return s == Status::InvalidArgument() ? kExitArgs : kExitTooFew;
  }
  Print(a, r);
  if (a.errors != nullptr) {
    if (!WriteErrors(a.errors, r)) {
      std::fprintf(stderr, "rbslam_eval: %s: cannot write\n", a.errors);
      return kExitFile;
    }
    std::printf("errors: %s\n", a.errors);
  }
  if (a.plot != nullptr) {
    Plot plot;
    PlotPath g;
    for (const StampedPose& p : gt) g.positions.push_back(p.world_T_body.translation());
    g.label = std::string("ground truth (") + a.gt + ")";
    g.color = "#222222";
    g.width_px = 1.5;
    PlotPath e;
    for (const StampedPose& p : est) e.positions.push_back(r.alignment.gt_S_est * p.world_T_body.translation());
    e.label = std::string("estimate, aligned (") + a.est + ")";
    e.color = "#d62728";
    e.dashed = true;
    plot.paths.push_back(g);
    plot.paths.push_back(e);
    if (!gt_landmarks.empty()) {
      PlotPoints lm;
      lm.label = "landmarks (ground truth)";
      lm.color = "#9a9a9a";
      lm.radius_px = 2.5;
      for (const Landmark& l : gt_landmarks) lm.positions.push_back(l.position);
      plot.points.push_back(lm);
    }
    if (!landmarks.empty()) {
      PlotPoints lm;
      lm.label = "landmarks (estimate, aligned)";
      lm.color = "#1f77b4";
      const Sim3& S = r.alignment.gt_S_est;
      bool any_covariance = false;
      for (const Landmark& l : landmarks) any_covariance = any_covariance || l.has_covariance;
      for (const Landmark& l : landmarks) {
        lm.positions.push_back(S * l.position);
        if (any_covariance) {
          lm.covariances.push_back(l.has_covariance ? Mat3d(S.scale * S.scale * S.rotation *
                                                            l.covariance * S.rotation.transpose())
                                                    : Mat3d::Constant(NAN));
        }
      }
      plot.points.push_back(lm);
    }
    char line[200];
    std::snprintf(line, sizeof(line), "ATE rmse %.4f m (%.2f %% of %.2f m), %zu poses, %s, scale %.4f",
                  r.ate.rmse_m, r.ate.rmse_percent, r.ate.path_length_m, r.ate.count,
                  a.options.align.kind == AlignmentKind::kSim3 ? "Sim(3)" : "SE(3)",
                  r.alignment.gt_S_est.scale);
    plot.captions.push_back(line);
    std::snprintf(line, sizeof(line), "sigma x y z %.2f %.2f %.2f cm; roll pitch yaw %.3f %.3f %.3f deg",
                  100 * r.ate.position_sigma_m.x(), 100 * r.ate.position_sigma_m.y(),
                  100 * r.ate.position_sigma_m.z(), kRadToDeg * r.ate.rpy_sigma_rad.x(),
                  kRadToDeg * r.ate.rpy_sigma_rad.y(), kRadToDeg * r.ate.rpy_sigma_rad.z());
    plot.captions.push_back(line);
    PlotOptions o;
    o.title = "rbslam_eval";
    o.top_axes[0] = a.top_axes[0];
    o.top_axes[1] = a.top_axes[1];
    o.side_axes[0] = a.side_axes[0];
    o.side_axes[1] = a.side_axes[1];
    for (int k = 0; k < 2; ++k) {
      o.top_flip[k] = a.top_flip[k];
      o.side_flip[k] = a.side_flip[k];
    }
    if (!WriteSvgPlot(a.plot, plot, o, &error).ok()) {
      std::fprintf(stderr, "rbslam_eval: %s\n", error.c_str());
      return kExitFile;
    }
    std::printf("plot: %s\n", a.plot);
  }
  return kExitOk;
}
