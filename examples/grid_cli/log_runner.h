// Runs GridSlam over a log (LogScanStream) and writes/evaluates the result. Shared by the
// rbslam_grid CLI and bench/grid. Compile-time capacities: RunLog picks GridSlam instantiations
// by particle count (<= 30 or <= 50 mapping particles; see log_runner.cc for the budgets).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rbslam/grid/grid_slam_params.h"
#include "rbslam/port_file/log_scan_stream.h"
#include "relative_error.h"

namespace rbslam::grid_cli {

struct RunOptions {
  std::string log_path;
  port_file::LogScanStream::Options stream;
  Proposal proposal = Proposal::kScanMatching;
  int particles = 30;
  int localisation_particles = 30;   ///< LP: l.
  int look_ahead = 3;                ///< LP: k.
  std::uint64_t seed = 1;
  float resolution = 0.05f;          ///< [m]
  /// [m] side of the square of addressable cells, centred on the start pose (0: 16384 cells,
  /// 819.2 m at 5 cm). It costs no memory: a map grows in any direction within it, as far as its
  /// directory (25,000 patches) and the shared pool have patches.
  float map_size = 0.0f;
  float min_translation = 0.2f;      ///< [m] process a scan after this much travel...
  float min_rotation = 0.15f;        ///< [rad] ...or this much turning.
  float max_odom_translation = 0.0f; ///< [m] GridSlamParams::max_translation_increment (0: default).
  float max_odom_rotation = 0.0f;    ///< [rad] GridSlamParams::max_rotation_increment (0: default).
  int beam_step = 1;
  float range_max = 0.0f;            ///< [m] 0: from the log, or 80 m for CARMEN FLASER.
  float usable_range = 20.0f;        ///< [m] hits farther than this only clear free space.
  int max_scans = 0;                 ///< 0: all.
  bool progress = true;
  bool skip_bad_scans = false;       ///< Continue after a scan the filter rejects (a bad scan's
                                     ///< odometry is carried into the next increment; an
                                     ///< increment above the limits is dropped).
  std::string out_prefix;            ///< Empty: write nothing.
  bool tum = false;                  ///< Also PREFIX_trajectory.tum and PREFIX_reference.tum.
  std::vector<int> eval_separations = {1, 10, 100};
  float motion_noise_scale = 1.0f;   ///< Scales the filter's odometry-model std-devs.
  float observation_scale = 1.0f;    ///< ObservationParams::scale (0.5 bent the Intel corridors).
  float sigma_hit = 0.05f;           ///< [m] ObservationParams::sigma_hit.
  int window_cells = 2;              ///< ObservationParams::window_cells.
  int beam_stride = 1;               ///< LP localisation particles: every beam_stride-th beam.
  LookAheadSampling lp_sampling = LookAheadSampling::kOdometry;  ///< LP: paper or scan-matched.
  float lp_motion_mixture = 0.0f;    ///< LP scan-matched: defensive mixture fraction.
  int lp_guide_starts = 1;           ///< LP scan-matched: matcher starts per guide (1..3).
  bool lp_guide_on_poor_match = false;  ///< LP scan-matched: guide also from poor matches.
  float odometry_weight = 1.0f;      ///< ScanMatcherParams::odometry_weight.
  float min_score_fraction = -1.0f;  ///< ScanMatcherParams::min_score_fraction (< 0: default).
  /// Readings above this [m] are no returns (ignored: no hit, no free space); 0: off. The shared
  /// CARMEN logs mark no return as 51.1-51.25 m or 81.83-81.91 m; clearing free space along those
  /// beams erased walls (fans through walls) and made matches fail.
  float no_return_above = 50.0f;
  SmpStart smp_start = GridSlamParams().smp_start;          ///< GridSlamParams::smp_start.
  float smp_start_scale = GridSlamParams().smp_start_scale;  ///< GridSlamParams::smp_start_scale.
  float weight_scale = -1.0f;        ///< GridSlamParams::weight_scale (< 0: the library default).
  ScanMatcherParams matcher;         ///< linear_step / angular_step / refinements / max_evaluations
                                     ///< are taken from here (odometry_weight above wins).
  /// Map check: the processed scans mapped once at the best trajectory's poses and once at the
  /// log's reference poses; the ratio of occupied cells flags broken maps (doubled walls).
  bool map_check = false;
  /// Per processed scan: the best trajectory's one-step error against the reference and the
  /// filter's telemetry of that step, as CSV (empty: not written).
  std::string steps_csv;
};

/// Why RunLog failed (RunReport::ok false).
enum class RunFailure {
  kNone,
  kParams,  ///< GridSlam::Init rejected the parameters (before the log is opened).
  kInput,   ///< The log could not be opened or read ("file:line: reason").
  kFilter,  ///< The filter rejected a scan or an odometry increment ("file:line: reason").
};

struct RunReport {
  bool ok = false;
  RunFailure failure = RunFailure::kNone;
  std::string error;                 ///< "file:line: reason" on failure.
  int scans_read = 0;
  int scans_processed = 0;
  int scans_rejected = 0;
  double seconds = 0.0;              ///< Wall time of reading + filtering (no output writing).
  double cpu_seconds = 0.0;          ///< CPU time of this thread for the same span.
  double max_rss_mb = 0.0;
  double filter_mb = 0.0;            ///< sizeof(GridSlam<Config>).
  int peak_patches = 0;
  int patch_capacity = 0;
  int full_map_patches = 0;          ///< Patches of one map covering the known area (for compare).
  int resamplings = 0;
  int not_integrated = 0;            ///< Particle scan integrations dropped (pool or directory).
  int directory_full = 0;            ///< Of those, because the particle's map directory was full.
  int map_patch_capacity = 0;        ///< Patches one map's directory holds.
  int trajectory_gaps = 0;
  long long smp_fallbacks = 0;       ///< Summed over steps: SMP particles / LP-matched steps on OP.
  long long smp_evaluations = 0;     ///< Summed over steps: scan-matcher score evaluations.
  std::vector<double> update_ms;     ///< Per Update() call, thread CPU time (ms), for benchmarks.
  std::vector<port_file::Pose2d> best_trajectory;  ///< Best particle, processed scans.
  std::vector<port_file::Pose2d> reference;        ///< Log reference at the same scans.
  std::vector<port_file::Pose2d> odometry;         ///< Raw odometry at the same scans.
  std::vector<double> timestamps;    ///< The log's timestamps [s] at the same scans.
  std::vector<int> scan_numbers;     ///< 0-based index of each scan among the log's scans.
  std::vector<unsigned> log_lines;   ///< Log line of each scan.
  bool has_reference = false;
  std::vector<RelativeError> slam_error;
  std::vector<RelativeError> odometry_error;
  double loop_gap_m = 0.0;           ///< Distance first pose -> last pose of the best trajectory.
  double loop_gap_rad = 0.0;
  // Map check (RunOptions::map_check): occupied cells (log-odds > 0.4 nat) of the two maps.
  long long check_occupied_slam = 0;
  long long check_occupied_reference = 0;
  /// First processed scan (Update index) whose one-step error exceeds 0.1 m or 2 deg (-1: none),
  /// and the log line of that scan.
  /// Smallest distance of the best trajectory from the map edge [m] and the scan where it was:
  /// below usable_range the map clipped beams (the map does not grow).
  double edge_margin_m = 0.0;
  double map_side_m = 0.0;           ///< Side of the addressable square [m].
  int edge_scan = -1;
  int first_bad_step = -1;
  unsigned first_bad_line = 0;
  /// Output files that could not be written (0: all written) and the first of them.
  int write_failures = 0;
  std::string first_write_failure;
};

RunReport RunLog(const RunOptions& options);
/// CPU time of the calling thread [s] (CLOCK_THREAD_CPUTIME_ID): robust to other load on the host.
double ThreadCpuSeconds();
const char* ProposalShortName(Proposal p);

}  // namespace rbslam::grid_cli
