// rbslam_eval: compares an estimated trajectory with the ground truth (TUM format files):
// timestamp association, Sim(3) (default, monocular) or SE(3) alignment, ATE with the per-axis
// error spreads of Tomono's Fig. 4 table, RPE (TUM benchmark), optional SVG plot.
//
// Usage: rbslam_eval GT.txt EST.txt [flags]; every flag, its range and default, and the exit
// codes (0 ok, 2 bad flag, 3 unreadable/bad file or output not written, 4 too few associated
// poses or a degenerate alignment): --help.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cli/flags.h"
#include "mono_eval/evaluate.h"
#include "mono_eval/landmark_io.h"
#include "mono_eval/svg_plot.h"
#include "mono_eval/trajectory_io.h"

namespace {

using namespace rbslam;
using namespace rbslam::mono_eval;

constexpr int kExitOk = cli::kExitOk;
constexpr int kExitArgs = cli::kExitUsage;
constexpr int kExitFile = cli::kExitIo;
constexpr int kExitTooFew = cli::kExitNothing;
constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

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

struct Args {
  std::string gt_path, est_path, plot_path, landmarks_path, gt_landmarks_path, errors_path;
  const char* gt = nullptr;
  const char* est = nullptr;
  const char* plot = nullptr;
  const char* landmarks = nullptr;
  const char* gt_landmarks = nullptr;
  const char* errors = nullptr;
  TrajectoryFormat gt_format = TrajectoryFormat::kTum;
  TrajectoryFormat est_format = TrajectoryFormat::kTum;
  double period_s = 1.0;
  EvalOptions options;
  int top_axes[2] = {0, 1};
  int side_axes[2] = {0, 2};
  bool top_flip[2] = {false, false};
  bool side_flip[2] = {false, false};
};

/// --top-axes / --side-axes: two of x, y, z, each optionally flipped with '-'.
cli::Flags::Apply AxesFlag(int* axes, bool* flip) {
  return [axes, flip](const char* const* v) -> std::string {
    int out[2];
    bool f[2];
    if (!ParseAxes(v[0], out, f)) {
      return std::string("'") + v[0] + "': needs two different letters of x, y, z, each "
             "optionally after '-' (e.g. xz, z-y)";
    }
    for (int k = 0; k < 2; ++k) {
      axes[k] = out[k];
      flip[k] = f[k];
    }
    return "";
  };
}

void DeclareFlags(cli::Flags& f, Args* a, std::vector<std::string>* files) {
  f.Positional("GT EST", files, 2, 2,
               "ground truth and estimate; TUM: 'timestamp tx ty tz qx qy qz qw' per line");
  f.Choice("--align", &a->options.align.kind,
           {{"sim3", AlignmentKind::kSim3}, {"se3", AlignmentKind::kSe3}},
           "alignment with scale (monocular runs) or without");
  f.Double("--max-dt", &a->options.max_dt_s, 1e-9, 1e6, "s", "association tolerance");
  f.Double("--offset", &a->options.offset_s, -1e10, 1e10, "s", "added to the estimate's timestamps");
  f.Double("--delta", &a->options.rpe.delta, 1e-9, 1e9, "", "RPE step, in --delta-unit");
  f.Choice("--delta-unit", &a->options.rpe.unit,
           {{"frames", DeltaUnit::kFrames}, {"f", DeltaUnit::kFrames},
            {"s", DeltaUnit::kSeconds}, {"seconds", DeltaUnit::kSeconds}},
           "unit of --delta");
  f.Text("--plot", &a->plot_path, "OUT.svg", "SVG: top and side views of both trajectories (+ landmarks)");
  f.Text("--landmarks", &a->landmarks_path, "FILE",
         "'x y z [c11 c12 c13 c21 .. c33]' per line, in the estimate's frame, for the plot");
  f.Text("--gt-landmarks", &a->gt_landmarks_path, "FILE", "the same, in the ground-truth frame");
  f.Text("--errors", &a->errors_path, "OUT.csv", "CSV of the per-pose errors after the alignment");
  const std::initializer_list<std::pair<const char*, TrajectoryFormat>> formats = {
      {"tum", TrajectoryFormat::kTum},
      {"tsukuba", TrajectoryFormat::kTsukuba},
      {"euroc", TrajectoryFormat::kEuroc}};
  f.Choice("--gt-format", &a->gt_format, formats,
           "tum, tsukuba (New Tsukuba groundtruth.txt, cm) or euroc (ASL state_groundtruth_estimate0)");
  f.Choice("--est-format", &a->est_format, formats, "the same for EST");
  f.Double("--period", &a->period_s, 1e-9, 1e6, "s", "time between Tsukuba frames");
  f.Custom("--top-axes", 1, "AB", "xy", "axes of the top view (e.g. xz; '-' flips: z-y)",
           AxesFlag(a->top_axes, a->top_flip));
  f.Custom("--side-axes", 1, "AB", "xz", "axes of the side view", AxesFlag(a->side_axes, a->side_flip));
  f.Section("outputs", "  the statistics on stdout; --plot, --errors files");
  f.ExitCodes({{cli::kExitOk, nullptr},
               {cli::kExitUsage, nullptr},
               {cli::kExitIo, "unreadable or bad file (file:line), or --plot / --errors not written"},
               {cli::kExitNothing, "too few associated poses, or a degenerate alignment"}});
}

// Returns -1 to go on, else the exit code.
int ParseArgs(int argc, char** argv, Args* a) {
  std::vector<std::string> files;
  bool sim3 = false, se3 = false, no_fallback = false;
  cli::Flags flags("rbslam_eval", "GT EST [flags]",
                   "Trajectory evaluation: timestamp association, Sim(3)/SE(3) alignment, ATE\n"
                   "with per-axis spreads, RPE, an optional SVG plot.");
  DeclareFlags(flags, a, &files);
  flags.Switch("--sim3", &sim3, "= --align sim3");
  flags.Switch("--se3", &se3, "= --align se3");
  flags.Switch("--no-fallback", &no_fallback,
               "nearly collinear positions are an error instead of taking the rotation from the "
               "orientations");
  if (int rc = kExitOk; !flags.Parse(argc, argv, &rc)) return rc;
  if (sim3) a->options.align.kind = AlignmentKind::kSim3;
  if (se3) a->options.align.kind = AlignmentKind::kSe3;
  if (no_fallback) a->options.align.orientation_fallback = false;
  if (a->options.rpe.unit == DeltaUnit::kFrames &&
      a->options.rpe.delta != std::floor(a->options.rpe.delta)) {
    return flags.UsageError("--delta in frames must be an integer");
  }
  a->gt_path = files[0];
  a->est_path = files[1];
  a->gt = a->gt_path.c_str();
  a->est = a->est_path.c_str();
  auto opt = [](const std::string& s) { return s.empty() ? nullptr : s.c_str(); };
  a->plot = opt(a->plot_path);
  a->landmarks = opt(a->landmarks_path);
  a->gt_landmarks = opt(a->gt_landmarks_path);
  a->errors = opt(a->errors_path);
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
  if (!ReadTrajectory(a.gt, a.gt_format, &gt, &error, a.period_s).ok() ||
      !ReadTrajectory(a.est, a.est_format, &est, &error, a.period_s).ok()) {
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
