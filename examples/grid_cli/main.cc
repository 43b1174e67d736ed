// rbslam_grid: grid RBPF SLAM on a CARMEN (.log/.log.gz/.clf) or BreezySLAM (.dat) log.
//
//   rbslam_grid LOG [--proposal op|smp|lp] [--particles N<=50] [--l L] [--k K] [--seed S]
//               [--format auto|carmen|breezy] [--carmen-odom chain|laser] [--out PREFIX]
//               [--resolution M] [--map-size M] [--min-translation M] [--min-rotation RAD]
//               [--beam-step B] [--range-max M] [--usable-range M] [--max-scans N]
//               [--skip-bad] [--quiet] [--separations 1,10,100] [--motion-noise SCALE]
//               [--obs-scale S] [--weight-scale S] [--sigma-hit M] [--window W] [--beam-stride S]
//               [--lp-sampling odometry|matched] [--lp-mixture E] [--lp-guide-starts N]
//               [--lp-guide-poor]
//               [--odometry-weight W]
//               [--breezy-clockwise]  (BreezySLAM: beam 0 at +fov/2) [--breezy-counts C]
//               [--breezy-arc-scale S] (2 = BreezySLAM's conversion, 1 = textbook)
//               [--breezy-half-axle M] [--match-steps M,RAD] [--match-refinements N]
//               [--match-evaluations N] [--match-window W] [--match-basin F]
//               [--match-min-score F] [--no-return-above M] [--map-check] [--steps-csv FILE]
//               [--max-odom-translation M] [--max-odom-rotation RAD]
// Writes PREFIX_map.pgm + PREFIX_map.yaml (ROS map_server), PREFIX_map.png, PREFIX_trajectory.txt
// and PREFIX.svg (map, best particle path, raw odometry, the log's reference if any), prints the
// relative-displacement error against the log's reference poses (CARMEN) and the gap between the
// first and last pose. Exit status: 0 ok, 1 bad input or filter error ("file:line: reason"),
// 2 bad command line, 3 an output file could not be written (each is named on stderr).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "log_runner.h"

namespace {
void Usage() {
  std::fprintf(stderr,
               "usage: rbslam_grid LOG [--proposal op|smp|lp] [--particles N] [--l L] [--k K]\n"
               "  [--seed S] [--format auto|carmen|breezy] [--carmen-odom chain|laser]\n"
               "  [--out PREFIX] [--resolution M] [--map-size M] [--min-translation M]\n"
               "  [--min-rotation RAD] [--beam-step B] [--range-max M] [--usable-range M]\n"
               "  [--max-scans N] [--skip-bad] [--quiet] [--separations 1,10,100]\n"
               "  [--motion-noise SCALE] [--obs-scale S] [--weight-scale S] [--sigma-hit M] [--window W]\n"
               "  [--beam-stride S] [--lp-sampling odometry|matched] [--lp-mixture E]\n"
               "  [--lp-guide-starts N] [--lp-guide-poor]\n"
               "  [--odometry-weight W] [--breezy-clockwise] [--breezy-counts C]\n"
               "  [--breezy-arc-scale S] [--breezy-half-axle M] [--match-steps M,RAD]\n"
               "  [--match-refinements N] [--match-evaluations N] [--match-window W]\n"
               "  [--match-basin F] [--match-min-score F] [--no-return-above M (50; 0 = off)]\n"
               "  [--map-check] [--steps-csv FILE] [--max-odom-translation M (5)]\n"
               "  [--max-odom-rotation RAD (3.5)]\n");
}
}  // namespace

int main(int argc, char** argv) {
  using namespace rbslam;
  using namespace rbslam::grid_cli;
  RunOptions o;
  o.out_prefix = "rbslam_grid";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        Usage();
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--proposal") {
      const std::string p = next();
      if (p == "op") o.proposal = Proposal::kOdometry;
      else if (p == "smp") o.proposal = Proposal::kScanMatching;
      else if (p == "lp") o.proposal = Proposal::kLookAhead;
      else { Usage(); return 2; }
    } else if (a == "--particles") o.particles = std::atoi(next());
    else if (a == "--l") o.localisation_particles = std::atoi(next());
    else if (a == "--k") o.look_ahead = std::atoi(next());
    else if (a == "--seed") o.seed = std::strtoull(next(), nullptr, 10);
    else if (a == "--format") {
      const std::string f = next();
      if (f == "auto") o.stream.format = port_file::LogFormat::kAuto;
      else if (f == "carmen") o.stream.format = port_file::LogFormat::kCarmen;
      else if (f == "breezy") o.stream.format = port_file::LogFormat::kBreezy;
      else { Usage(); return 2; }
    } else if (a == "--carmen-odom") {
      const std::string f = next();
      if (f == "chain") o.stream.carmen_odometry = port_file::CarmenOdometry::kOdomChain;
      else if (f == "laser") o.stream.carmen_odometry = port_file::CarmenOdometry::kLaserOdomFields;
      else { Usage(); return 2; }
    } else if (a == "--out") o.out_prefix = next();
    else if (a == "--resolution") o.resolution = std::strtof(next(), nullptr);
    else if (a == "--map-size") o.map_size = std::strtof(next(), nullptr);
    else if (a == "--min-translation") o.min_translation = std::strtof(next(), nullptr);
    else if (a == "--min-rotation") o.min_rotation = std::strtof(next(), nullptr);
    else if (a == "--max-odom-translation") o.max_odom_translation = std::strtof(next(), nullptr);
    else if (a == "--max-odom-rotation") o.max_odom_rotation = std::strtof(next(), nullptr);
    else if (a == "--beam-step") o.beam_step = std::atoi(next());
    else if (a == "--range-max") o.range_max = std::strtof(next(), nullptr);
    else if (a == "--usable-range") o.usable_range = std::strtof(next(), nullptr);
    else if (a == "--max-scans") o.max_scans = std::atoi(next());
    else if (a == "--skip-bad") o.skip_bad_scans = true;
    else if (a == "--breezy-clockwise") o.stream.breezy.clockwise_beams = true;
    else if (a == "--breezy-counts") o.stream.breezy.counts_per_half_turn = std::strtod(next(), nullptr);
    else if (a == "--breezy-arc-scale") o.stream.breezy.arc_scale = std::strtod(next(), nullptr);
    else if (a == "--breezy-half-axle") o.stream.breezy.half_axle_m = std::strtod(next(), nullptr);
    else if (a == "--obs-scale") o.observation_scale = std::strtof(next(), nullptr);
    else if (a == "--weight-scale") o.weight_scale = std::strtof(next(), nullptr);
    else if (a == "--match-min-score") o.min_score_fraction = std::strtof(next(), nullptr);
    else if (a == "--no-return-above") o.no_return_above = std::strtof(next(), nullptr);
    else if (a == "--sigma-hit") o.sigma_hit = std::strtof(next(), nullptr);
    else if (a == "--window") o.window_cells = std::atoi(next());
    else if (a == "--beam-stride") o.beam_stride = std::atoi(next());
    else if (a == "--lp-sampling") {
      const std::string f = next();
      if (f == "odometry") o.lp_sampling = LookAheadSampling::kOdometry;
      else if (f == "matched") o.lp_sampling = LookAheadSampling::kScanMatched;
      else { Usage(); return 2; }
    } else if (a == "--lp-mixture") o.lp_motion_mixture = std::strtof(next(), nullptr);
    else if (a == "--lp-guide-starts") o.lp_guide_starts = std::atoi(next());
    else if (a == "--lp-guide-poor") o.lp_guide_on_poor_match = true;
    else if (a == "--odometry-weight") o.odometry_weight = std::strtof(next(), nullptr);
    else if (a == "--match-steps") {  // M,RAD: initial hill-climbing steps
      const char* v = next();
      o.matcher.linear_step = std::strtof(v, nullptr);
      const char* c = std::strchr(v, ',');
      if (c) o.matcher.angular_step = std::strtof(c + 1, nullptr);
    } else if (a == "--match-refinements") o.matcher.refinements = std::atoi(next());
    else if (a == "--match-window") o.matcher.window_cells = std::atoi(next());
    else if (a == "--match-basin") o.matcher.prior_step_fraction = std::strtof(next(), nullptr);
    else if (a == "--match-evaluations") o.matcher.max_evaluations = std::atoi(next());
    else if (a == "--motion-noise") o.motion_noise_scale = std::strtof(next(), nullptr);
    else if (a == "--quiet") o.progress = false;
    else if (a == "--map-check") o.map_check = true;
    else if (a == "--steps-csv") o.steps_csv = next();
    else if (a == "--separations") {
      o.eval_separations.clear();
      const char* p = next();
      while (*p) {
        o.eval_separations.push_back(std::atoi(p));
        const char* c = std::strchr(p, ',');
        if (!c) break;
        p = c + 1;
      }
    } else if (!a.empty() && a[0] != '-' && o.log_path.empty()) o.log_path = a;
    else { Usage(); return 2; }
  }
  if (o.log_path.empty()) { Usage(); return 2; }

  const RunReport r = RunLog(o);
  if (!r.ok) {
    std::fprintf(stderr, "rbslam_grid: %s\n", r.error.c_str());
    return 1;
  }
  if (!r.error.empty()) std::fprintf(stderr, "rbslam_grid: warning (skipped): %s\n", r.error.c_str());
  std::printf("log %s: %d scans read, %d processed (min travel %.2f m / %.2f rad), %d rejected\n",
              o.log_path.c_str(), r.scans_read, r.scans_processed, o.min_translation,
              o.min_rotation, r.scans_rejected);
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
  std::printf("resamplings %d, scans not integrated (pool full) %d, trajectory gaps %d\n",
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
  if (r.edge_margin_m < static_cast<double>(o.usable_range)) {
    std::fprintf(stderr,
                 "rbslam_grid: warning: the map (%.1f m square, centred on the start) clipped "
                 "beams: the best trajectory came within %.1f m of its edge at scan %d (usable "
                 "range %.1f m); use a larger --map-size\n",
                 static_cast<double>(o.map_size), r.edge_margin_m, r.edge_scan,
                 static_cast<double>(o.usable_range));
    std::printf("map extent: clipped (best trajectory %.1f m from the edge at scan %d)\n",
                r.edge_margin_m, r.edge_scan);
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
  if (r.write_failures > 0) {
    std::fprintf(stderr, "rbslam_grid: %d output file(s) not written (first: %s)\n",
                 r.write_failures, r.first_write_failure.c_str());
    return 3;
  }
  if (!o.out_prefix.empty()) {
    std::printf("wrote %s_map.pgm %s_map.yaml %s_map.png %s_trajectory.txt %s.svg\n",
                o.out_prefix.c_str(), o.out_prefix.c_str(), o.out_prefix.c_str(),
                o.out_prefix.c_str(), o.out_prefix.c_str());
  }
  return 0;
}
