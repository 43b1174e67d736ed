// rbslam_grid: grid RBPF SLAM on a CARMEN (.log/.log.gz/.clf) or BreezySLAM (.dat) log. Writes
// PREFIX_map.pgm + PREFIX_map.yaml (ROS map_server), PREFIX_map.png, PREFIX.png, PREFIX_trajectory.txt and
// PREFIX.svg, prints the relative-displacement error against the log's reference poses (CARMEN)
// and the gap between the first and last pose. `rbslam_grid --help` lists every flag with its
// range and default, and the exit codes (examples/cli/include/cli/exit_codes.h).
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "cli/flags.h"
#include "cli/report.h"
#include "log_runner.h"

namespace {

using namespace rbslam;
using namespace rbslam::grid_cli;
using rbslam::cli::Flags;

constexpr const char* kProgram = "rbslam_grid";
/// Largest addressable square [cells a side] (4096 patches): the map costs nothing until written,
/// but writing the map picture scans the square's patches.
constexpr double kMaxCellsPerSide = 131072.0;

void DeclareFlags(Flags& f, RunOptions& o, std::vector<std::string>* logs, bool* strict) {
  f.Positional("LOG", logs, 1, 1, "CARMEN .log/.log.gz/.clf or BreezySLAM .dat (gzip ok)");
  f.Choice("--proposal", &o.proposal,
           {{"op", Proposal::kOdometry}, {"smp", Proposal::kScanMatching},
            {"lp", Proposal::kLookAhead}},
           "odometry, scan-matching or look-ahead proposal");
  f.Int("--particles", &o.particles, 1, 50, "mapping particles N");
  f.Int("--l", &o.localisation_particles, 1, 100, "LP: localisation particles l");
  f.Int("--k", &o.look_ahead, 0, 8, "LP: look-ahead scans k");
  f.Uint64("--seed", &o.seed, "seed of the filter's random numbers");
  f.Choice("--format", &o.stream.format,
           {{"auto", port_file::LogFormat::kAuto}, {"carmen", port_file::LogFormat::kCarmen},
            {"breezy", port_file::LogFormat::kBreezy}},
           "log format (auto: from the name)");
  f.Choice("--carmen-odom", &o.stream.carmen_odometry,
           {{"chain", port_file::CarmenOdometry::kOdomChain},
            {"laser", port_file::CarmenOdometry::kLaserOdomFields}},
           "CARMEN odometry: ODOM records or the laser record's fields");
  f.Text("--out", &o.out_prefix, "PREFIX", "output prefix ('' writes nothing)");
  f.Switch("--tum", &o.tum,
           "also write PREFIX_trajectory.tum and PREFIX_reference.tum (TUM: timestamp x y z=0 "
           "qx qy qz qw)");
  f.Float("--resolution", &o.resolution, 0.001f, 10.0f, "m", "cell size");
  f.Float("--map-size", &o.map_size, 1.0f, 1e6f, "m",
          "side of the square the map may grow in, centred on the start (no memory; at most "
          "131072 cells a side)")
      .DefaultText("16384 cells (819.2 m at 5 cm)");
  f.Float("--min-translation", &o.min_translation, 0.0f, 100.0f, "m",
          "process a scan after this much travel...");
  f.Float("--min-rotation", &o.min_rotation, 0.0f, 6.3f, "rad", "...or this much turning");
  f.Float("--max-odom-translation", &o.max_odom_translation, 0.001f, 1000.0f, "m",
          "reject an odometry increment longer than this").DefaultText("5");
  f.Float("--max-odom-rotation", &o.max_odom_rotation, 0.001f, 100.0f, "rad",
          "reject an odometry increment turning more than this").DefaultText("3.5");
  f.Int("--beam-step", &o.beam_step, 1, 720, "observation model: every B-th beam");
  f.Float("--range-max", &o.range_max, 0.01f, 1000.0f, "m", "sensor range")
      .DefaultText("from the log, 80 for CARMEN FLASER");
  f.Float("--usable-range", &o.usable_range, 0.01f, 1000.0f, "m",
          "hits farther than this only clear free space");
  f.Int("--max-scans", &o.max_scans, 0, 100000000, "stop after N scans (0: all)");
  f.Switch("--skip-bad", &o.skip_bad_scans,
           "go on after a scan the filter rejects (its odometry goes into the next increment)");
  f.Switch("--quiet", &o.progress, "no progress line", false);
  f.IntList("--separations", &o.eval_separations, 1, 100000,
            "scan separations of the relative-displacement error");
  f.Float("--motion-noise", &o.motion_noise_scale, 0.001f, 100.0f, "",
          "scale of the odometry-model std-devs");
  f.Float("--obs-scale", &o.observation_scale, 0.001f, 1.0f, "", "observation-model scale");
  f.Float("--weight-scale", &o.weight_scale, 0.001f, 1.0f, "", "importance-weight tempering")
      .DefaultText("0.15");
  f.Choice("--smp-start", &o.smp_start,
           {{"prediction", SmpStart::kPrediction}, {"sample", SmpStart::kSample},
            {"sample-then-prediction", SmpStart::kSampleThenPrediction},
            {"both", SmpStart::kBoth}},
           "SMP: the matcher starts at the odometry prediction, at a motion-model draw, at a "
           "draw and then the prediction if that match is poor, or at both (the better kept)");
  f.Float("--smp-start-scale", &o.smp_start_scale, 0.01f, 10.0f, "",
          "SMP: std-dev scale of the matcher start's motion-model draw");
  f.Float("--sigma-hit", &o.sigma_hit, 0.001f, 10.0f, "m", "observation model sigma_hit");
  f.Int("--window", &o.window_cells, 0, 4, "observation model search half-width [cells]");
  f.Int("--beam-stride", &o.beam_stride, 1, 720, "LP localisation particles: every S-th beam");
  f.Choice("--lp-sampling", &o.lp_sampling,
           {{"odometry", LookAheadSampling::kOdometry},
            {"matched", LookAheadSampling::kScanMatched}},
           "LP localisation particles: the paper's motion model or scan-matched");
  f.Float("--lp-mixture", &o.lp_motion_mixture, 0.0f, 0.999f, "",
          "LP scan-matched: defensive mixture fraction");
  f.Int("--lp-guide-starts", &o.lp_guide_starts, 1, 3, "LP scan-matched: matcher starts");
  f.Switch("--lp-guide-poor", &o.lp_guide_on_poor_match, "LP: guide also from poor matches");
  f.Float("--odometry-weight", &o.odometry_weight, 0.0f, 1000.0f, "",
          "scan matcher: weight of the odometry prior");
  f.Switch("--breezy-clockwise", &o.stream.breezy.clockwise_beams,
           "BreezySLAM: beam 0 at +fov/2");
  f.Double("--breezy-counts", &o.stream.breezy.counts_per_half_turn, 1.0, 1e9, "",
           "BreezySLAM: encoder counts per half wheel turn");
  f.Double("--breezy-arc-scale", &o.stream.breezy.arc_scale, 0.01, 10.0, "",
           "BreezySLAM: 2 = BreezySLAM's conversion, 1 = textbook");
  f.Double("--breezy-half-axle", &o.stream.breezy.half_axle_m, 0.001, 10.0, "m",
           "BreezySLAM: half the wheel base");
  f.Custom("--match-steps", 1, "M[,RAD]", "0.05,0.05",
           "scan matcher: initial linear [0.0001, 10] m and angular [0.0001, 3] rad steps",
           [&o](const char* const* v) -> std::string {
             const std::string all = v[0];
             const std::size_t comma = all.find(',');
             const std::string m = all.substr(0, comma);
             float linear = 0.0f, angular = o.matcher.angular_step;
             std::string e = cli::ParseValue(m.c_str(), 0.0001f, 10.0f, "m", &linear);
             if (e.empty() && comma != std::string::npos) {
               e = cli::ParseValue(all.c_str() + comma + 1, 0.0001f, 3.0f, "rad", &angular);
             }
             if (!e.empty()) return e;
             o.matcher.linear_step = linear;
             o.matcher.angular_step = angular;
             return "";
           });
  f.Int("--match-refinements", &o.matcher.refinements, 0, 16, "scan matcher: step halvings");
  f.Int("--match-evaluations", &o.matcher.max_evaluations, 1, 100000,
        "scan matcher: score evaluations per match");
  f.Int("--match-window", &o.matcher.window_cells, 0, 4, "scan matcher: score half-width [cells]");
  f.Float("--match-basin", &o.matcher.prior_step_fraction, 0.0f, 4.0f, "",
          "scan matcher: prior-sized basin (0: off)");
  f.Float("--match-min-score", &o.min_score_fraction, 0.0f, 1.0f, "",
          "scan matcher: acceptance, fraction of the beams").DefaultText("0.1");
  f.Float("--no-return-above", &o.no_return_above, 0.0f, 1000.0f, "m",
          "readings above this are no returns (0: off)");
  f.Switch("--map-check", &o.map_check,
           "also map the scans at the reference poses and compare occupied cells");
  f.Text("--steps-csv", &o.steps_csv, "FILE", "per processed scan: one-step error, telemetry");
  f.Strict(strict);
  f.Section("outputs",
            "  PREFIX_map.pgm + PREFIX_map.yaml (ROS map_server), PREFIX_map.png,\n"
            "  PREFIX_trajectory.txt (best particle: scan index, log line, timestamp, x y theta),\n"
            "  with --tum PREFIX_trajectory.tum and PREFIX_reference.tum (the log's poses),\n"
            "  PREFIX.png (the map with the best particle's path in red, the log's reference in\n"
            "  green, raw odometry in blue), PREFIX.svg (the same as a vector drawing); a summary\n"
            "  on stdout");
  f.Section("warnings (stderr; exit 6 with --strict)",
            "  patch pool exhausted or map directory full (scans not integrated), trajectory gaps,\n"
            "  the map clipped beams (best trajectory within --usable-range of the square's edge),\n"
            "  scans rejected and skipped with --skip-bad");
  f.ExitCodes({{cli::kExitOk, nullptr},
               {cli::kExitRuntime, "the filter rejected a scan or an odometry increment"},
               {cli::kExitUsage, "also: filter parameters rejected by GridSlam::Init"},
               {cli::kExitIo, nullptr},
               {cli::kExitWarnings, nullptr}});
}

/// Checks across flags, before anything runs; kExitOk or kExitUsage (printed).
int CheckFlags(const Flags& f, const RunOptions& o) {
  const double cells = std::ceil(static_cast<double>(o.map_size) / static_cast<double>(o.resolution));
  if (o.map_size > 0.0f && cells > kMaxCellsPerSide) {
    return f.UsageError("--map-size %g m at --resolution %g m is %.0f cells a side; at most %.0f "
                        "(the map picture scans every patch of the square): a smaller --map-size or a coarser "
                        "--resolution",
                        static_cast<double>(o.map_size), static_cast<double>(o.resolution), cells,
                        kMaxCellsPerSide);
  }
  return cli::kExitOk;
}

void PrintSummary(const RunOptions& o, const RunReport& r) {
  std::printf("log %s: %d scans read, %d processed (min travel %.2f m / %.2f rad), %d rejected\n",
              o.log_path.c_str(), r.scans_read, r.scans_processed,
              static_cast<double>(o.min_translation), static_cast<double>(o.min_rotation),
              r.scans_rejected);
  std::printf("proposal %s, %d particles", ProposalShortName(o.proposal), o.particles);
  if (o.proposal == Proposal::kLookAhead) {
    std::printf(" (l = %d, k = %d, %s sampling", o.localisation_particles, o.look_ahead,
                o.lp_sampling == LookAheadSampling::kScanMatched ? "scan-matched" : "odometry");
    if (o.lp_sampling == LookAheadSampling::kScanMatched) {
      std::printf(", mixture %.2f, %d matcher start(s)", static_cast<double>(o.lp_motion_mixture),
                  o.lp_guide_starts);
    }
    std::printf(")");
  }
  std::printf(", seed %llu\n", static_cast<unsigned long long>(o.seed));
  std::printf("time %.2f s wall, %.2f s CPU (%.2f ms CPU per scan read), peak RSS %.1f MB, filter "
              "object %.1f MB\n",
              r.seconds, r.cpu_seconds, r.scans_read ? 1e3 * r.cpu_seconds / r.scans_read : 0.0,
              r.max_rss_mb, r.filter_mb);
  std::printf("patch pool: peak %d of %d patches (%.1f MB); best map alone %d patches; %d particles x "
              "full map = %d patches\n",
              r.peak_patches, r.patch_capacity, r.peak_patches * 1028.0 / 1048576.0,
              r.full_map_patches, o.particles, o.particles * r.full_map_patches);
  std::printf("resamplings %d, scans not integrated (pool or map directory full) %d, trajectory "
              "gaps %d\n",
              r.resamplings, r.not_integrated, r.trajectory_gaps);
  if (o.proposal == Proposal::kScanMatching ||
      (o.proposal == Proposal::kLookAhead && o.lp_sampling == LookAheadSampling::kScanMatched)) {
    std::printf("scan matcher: %lld score evaluations, %lld fallbacks to the motion model (%s)\n",
                r.smp_evaluations, r.smp_fallbacks,
                o.proposal == Proposal::kScanMatching ? "particles x steps"
                                                      : "particles x look-ahead steps");
  }
  std::printf("first-to-last pose gap of the best trajectory: %.3f m, %.2f deg\n", r.loop_gap_m,
              r.loop_gap_rad * 180.0 / M_PI);
  if (r.has_reference) {
    std::printf("relative-displacement error vs the log's reference (pairs of processed scans):\n");
    std::printf("  %-10s %7s %12s %12s %12s %12s\n", "separation", "pairs", "trans mean", "trans rms",
                "rot mean", "rot rms");
    for (std::size_t i = 0; i < r.slam_error.size(); ++i) {
      const RelativeError& e = r.slam_error[i];
      const RelativeError& d = r.odometry_error[i];
      std::printf("  SLAM %5d %7zu %10.4f m %10.4f m %8.3f deg %8.3f deg\n", e.separation, e.pairs,
                  e.mean_translation_m, e.rms_translation_m, e.mean_rotation_rad * 180 / M_PI,
                  e.rms_rotation_rad * 180 / M_PI);
      std::printf("  odom %5d %7zu %10.4f m %10.4f m %8.3f deg %8.3f deg\n", d.separation, d.pairs,
                  d.mean_translation_m, d.rms_translation_m, d.mean_rotation_rad * 180 / M_PI,
                  d.rms_rotation_rad * 180 / M_PI);
    }
  }
  if (r.first_bad_step >= 0) {
    std::printf("first one-step error above 0.1 m / 2 deg: scan %d (log line %u)\n",
                r.first_bad_step, r.first_bad_line);
  }
  if (o.map_check && r.check_occupied_reference > 0) {
    std::printf("map check: occupied cells %lld at the best trajectory, %lld at the reference "
                "poses, ratio %.3f\n",
                r.check_occupied_slam, r.check_occupied_reference,
                static_cast<double>(r.check_occupied_slam) /
                    static_cast<double>(r.check_occupied_reference));
  }
}

/// The warnings of a finished run, on stderr.
void Warn(const RunOptions& o, const RunReport& r, cli::Warnings* w) {
  if (!r.error.empty()) w->Add("%d scan(s) rejected and skipped; last: %s", r.scans_rejected, r.error.c_str());
  if (r.directory_full > 0) {
    w->Add("map directory full: %d scan integration(s) dropped (a map holds at most %d patches "
           "of 32 x 32 cells); use a coarser --resolution",
           r.directory_full, r.map_patch_capacity);
  }
  if (r.not_integrated > r.directory_full) {
    w->Add("patch pool exhausted: %d scan integration(s) dropped (peak %d of %d patches); use "
           "fewer --particles or a coarser --resolution",
           r.not_integrated - r.directory_full, r.peak_patches, r.patch_capacity);
  }
  if (r.trajectory_gaps > 0) {
    w->Add("trajectory node pool exhausted: %d gap(s) in the trajectories", r.trajectory_gaps);
  }
  if (r.edge_margin_m < static_cast<double>(o.usable_range)) {
    w->Add("the map (a %.1f m square, centred on the start) clipped beams: the best trajectory "
           "came within %.1f m of its edge at scan %d (usable range %.1f m); use a larger "
           "--map-size",
           r.map_side_m, r.edge_margin_m, r.edge_scan,
           static_cast<double>(o.usable_range));
    std::printf("map extent: clipped (best trajectory %.1f m from the edge at scan %d)\n",
                r.edge_margin_m, r.edge_scan);
  }
}

}  // namespace

int main(int argc, char** argv) {
  RunOptions o;
  o.out_prefix = "rbslam_grid";
  std::vector<std::string> logs;
  bool strict = false;
  Flags flags(kProgram, "LOG [flags]",
              "Grid RBPF SLAM (Grzonka et al. 2007: OP, SMP, LP) on a laser log; writes the map,\n"
              "the trajectory and an SVG, and evaluates against the log's reference poses.");
  DeclareFlags(flags, o, &logs, &strict);
  if (int rc = cli::kExitOk; !flags.Parse(argc, argv, &rc)) return rc;
  if (const int rc = CheckFlags(flags, o); rc != cli::kExitOk) return rc;
  o.log_path = logs[0];

  const RunReport r = RunLog(o);
  if (!r.ok) {
    std::fprintf(stderr, "%s: %s\n", kProgram, r.error.c_str());
    switch (r.failure) {
      case RunFailure::kParams: return cli::kExitUsage;
      case RunFailure::kInput: return cli::kExitIo;
      default: return cli::kExitRuntime;
    }
  }
  PrintSummary(o, r);
  cli::Warnings warnings(kProgram);
  Warn(o, r, &warnings);
  if (r.write_failures > 0) {
    std::fprintf(stderr, "%s: %d output file(s) not written (first: %s)\n", kProgram,
                 r.write_failures, r.first_write_failure.c_str());
    return cli::kExitIo;
  }
  if (!o.out_prefix.empty()) {
    std::printf("wrote %s_map.pgm %s_map.yaml %s_map.png %s_trajectory.txt %s.png %s.svg%s%s\n",
                o.out_prefix.c_str(), o.out_prefix.c_str(), o.out_prefix.c_str(), o.out_prefix.c_str(),
                o.out_prefix.c_str(), o.out_prefix.c_str(), o.steps_csv.empty() ? "" : " ",
                o.steps_csv.c_str());
  }
  return warnings.Finish(strict);
}
