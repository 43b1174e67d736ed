#include "log_runner.h"

#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>

#include "rbslam/grid/grid_slam.h"
#include "rbslam/grid/scan_integration.h"
#include "rbslam/port_file/grid_export.h"
#include "rbslam/port_file/map_writer.h"
#include "rbslam/port_file/svg_writer.h"

namespace rbslam::grid_cli {
namespace {

/// Counts an output file that could not be written and says so on stderr.
void WriteFailed(RunReport* rep, const std::string& path) {
  std::fprintf(stderr, "rbslam_grid: cannot write %s\n", path.c_str());
  if (rep->write_failures++ == 0) rep->first_write_failure = path;
}

namespace pf = rbslam::port_file;

/// PREFIX.png: the map (scaled up to ~1600 px a side) with the raw odometry (light blue), the
/// log's aligned reference (green) and the best particle's path (red) drawn on it.
void WritePicture(const std::string& path, const pf::OccupancyImage& img, const RunReport& report,
                  const std::vector<pf::Pose2d>& reference, RunReport* rep) {
  const std::uint32_t side = std::max(img.width, img.height);
  const std::uint32_t scale = std::max(1U, std::min(4U, 1600U / std::max(side, 1U)));
  pf::MapPath paths[3];
  paths[0].poses = report.odometry.data();
  paths[0].count = report.odometry.size();
  paths[0].rgb[0] = 150; paths[0].rgb[1] = 150; paths[0].rgb[2] = 255;
  paths[0].width_px = scale;
  paths[1].poses = reference.data();
  paths[1].count = reference.size();
  paths[1].rgb[0] = 32; paths[1].rgb[1] = 160; paths[1].rgb[2] = 32;
  paths[1].width_px = scale;
  paths[2].poses = report.best_trajectory.data();
  paths[2].count = report.best_trajectory.size();
  paths[2].width_px = scale + 1;
  if (!pf::WriteMapPicture(path.c_str(), img, paths, 3, scale).ok()) WriteFailed(rep, path);
}

constexpr int kMaxBeams = 720;          // Intel 180, URG-04LX 682.
// Each particle's map is a patch directory keyed by patch coordinates (occupancy_grid.h): it
// grows in any direction from the start within the geometry (RunOptions::map_size, 819 m a
// side at 5 cm by default: no memory), up to kMapPatches patches (25,001: a 250 m x 250 m
// building at 5 cm is 157 x 157 = 24,649 patches) and as long as the shared pool has patches.
constexpr int kMapPatches = 25000;
constexpr int kDirectorySlots = DirectorySlotsFor(kMapPatches);  // 33,334 slots, 66.7 KB a map
// <= 30 particles: 40000 patches (41.3 MB of address space; only touched patches take memory),
// 30000 trajectory nodes. <= 50 particles: 60000 patches, 50000 nodes.
using Config30 = GridSlamConfig<30, kMaxBeams, kMapPatches, 40000, 30000, 100, 8>;
using Config50 = GridSlamConfig<50, kMaxBeams, kMapPatches, 60000, 50000, 100, 8>;
static_assert(Config30::kMaxMapPatches >= 157 * 157, "a 250 m square at 5 cm fits one map");
/// Addressable cells a side when --map-size is not given (512 patches: 819.2 m at 5 cm, +-410 m
/// around the start; float cell coordinates stay below 2^14, so they resolve 1/1024 cell).
constexpr float kDefaultMapCells = 16384.0f;

pf::Pose2d ToPose(const Se2f& p) {
  return {static_cast<double>(p.x()), static_cast<double>(p.y()), static_cast<double>(p.theta())};
}

std::string Where(const char* file, unsigned line, const char* what) {
  char buf[512];
  std::snprintf(buf, sizeof(buf), "%s:%u: %s", file, line, what);
  return buf;
}

/// A scan as the filter received it (stored form), for the map check.
struct StoredScan {
  std::vector<float> ranges;
  float angle_min = 0.0f;
  float angle_increment = 0.0f;
  float range_max = 0.0f;
};

/// Telemetry of the filter step that integrated one scan (by Update index).
struct StepRecord {
  bool processed = false;
  float neff = 0.0f;
  bool resampled = false;
  int fallbacks = 0;
  int evaluations = 0;
};

/// Occupied cells (log-odds > 0.4 nat) of the processed scans mapped at `poses` (laser poses in
/// the map frame), with the filter's map update. Storage static: one map of the filter's size.
long long MapOccupiedCells(const GridGeometry& geometry, const MapUpdateParams& update,
                           const std::vector<StoredScan>& scans,
                           const std::vector<std::uint32_t>& scan_index,
                           const std::vector<pf::Pose2d>& poses) {
  static PatchPool<kMapPatches> pool;
  static std::uint16_t directory[kDirectorySlots];
  pool.Reset();
  for (std::uint16_t& id : directory) id = kNoPatch;
  OccupancyGrid grid(&pool, Span<std::uint16_t>(directory, kDirectorySlots), &geometry);
  for (std::size_t i = 0; i < poses.size() && i < scan_index.size(); ++i) {
    const StoredScan& sc = scans[scan_index[i]];
    LaserScanView v;
    v.ranges = Span<const float>(sc.ranges.data(), sc.ranges.size());
    v.angle_min = sc.angle_min;
    v.angle_increment = sc.angle_increment;
    v.range_max = sc.range_max;
    const Se2f pose(static_cast<float>(poses[i].x), static_cast<float>(poses[i].y),
                    static_cast<float>(poses[i].theta));
    IntegrateScan(grid, pose, v, update).IgnoreError();  // pool full: counted as is
  }
  long long occupied = 0;
  const int occupied_q = 4;  // log-odds > 0.4 nat (units of 0.1 nat)
  for (int slot = 0; slot < grid.directory_slots(); ++slot) {
    int px = 0;
    int py = 0;
    const std::uint16_t id = grid.SlotPatch(slot, &px, &py);
    if (id == kNoPatch) continue;
    const std::int8_t* cells = pool.cells(id);
    for (int c = 0; c < kPatchCells; ++c) occupied += cells[c] > occupied_q ? 1 : 0;
  }
  return occupied;
}

/// PREFIX_trajectory.txt: per processed scan of the best particle, the scan's 0-based index among
/// the log's scans, its log line, the log's timestamp and the pose. False on a write error.
bool WriteIndexedTrajectory(const std::string& path, const RunReport& r) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "# best particle, laser frame, processed scans\n");
  std::fprintf(f, "# scan log_line timestamp_s x_m y_m theta_rad\n");
  for (std::size_t i = 0; i < r.best_trajectory.size(); ++i) {
    const pf::Pose2d& p = r.best_trajectory[i];
    std::fprintf(f, "%d %u %.6f %.6f %.6f %.6f\n", r.scan_numbers[i], r.log_lines[i],
                 r.timestamps[i], p.x, p.y, p.theta);
  }
  const bool ok = std::ferror(f) == 0;
  return (std::fclose(f) == 0) && ok;
}

/// A TUM trajectory (timestamp tx ty tz qx qy qz qw; z = 0, rotation about z). False on a write
/// error.
bool WriteTum(const std::string& path, const std::vector<pf::Pose2d>& poses,
              const std::vector<double>& timestamps) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  std::fprintf(f, "# timestamp tx ty tz qx qy qz qw\n");
  for (std::size_t i = 0; i < poses.size() && i < timestamps.size(); ++i) {
    const pf::Pose2d& p = poses[i];
    std::fprintf(f, "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", timestamps[i], p.x, p.y,
                 std::sin(0.5 * p.theta), std::cos(0.5 * p.theta));
  }
  const bool ok = std::ferror(f) == 0;
  return (std::fclose(f) == 0) && ok;
}

/// Which part of `p` the library's validation rejects, with the flags that set it.
std::string DescribeParamError(const GridSlamParams& p, int max_particles) {
  if (p.particles > max_particles) return "--particles above the compile-time capacity";
  if (!p.map.Validate(kMaxGeometryPatches).ok()) return "map geometry (--map-size, --resolution)";
  if (!p.motion.Validate().ok()) return "odometry model (--motion-noise)";
  if (!p.observation.Validate().ok()) {
    return "observation model (--sigma-hit, --window, --beam-step, --obs-scale, --usable-range)";
  }
  if (!p.map_update.Validate().ok()) return "map update (--usable-range)";
  if (!p.matcher.Validate().ok()) {
    return "scan matcher (--match-steps, --match-refinements, --match-evaluations, "
           "--match-window, --match-basin, --match-min-score, --odometry-weight)";
  }
  if (!p.Validate().ok()) {
    return "filter (--weight-scale, --min-translation, --min-rotation, --max-odom-translation, "
           "--max-odom-rotation, --l, --k, --beam-stride, --lp-mixture, --lp-guide-starts)";
  }
  return "capacities (--l above 100 or --k above 8)";
}

template <class Config>
void Run(const RunOptions& o, RunReport* rep) {
  static GridSlam<Config> slam;  // several MB: static storage
  static pf::LogScanStream stream;
  static pf::LogScan scan;
  static LaserScan<kMaxBeams> laser;
  rep->filter_mb = static_cast<double>(sizeof(slam)) / 1048576.0;

  const auto t0 = std::chrono::steady_clock::now();
  const double cpu0 = ThreadCpuSeconds();
  GridSlamParams params;
  params.proposal = o.proposal;
  params.particles = o.particles;
  params.seed = o.seed;
  params.min_translation = o.min_translation;
  params.min_rotation = o.min_rotation;
  if (o.max_odom_translation > 0.0f) params.max_translation_increment = o.max_odom_translation;
  if (o.max_odom_rotation > 0.0f) params.max_rotation_increment = o.max_odom_rotation;
  params.observation.beam_step = o.beam_step;
  params.observation.usable_range = o.usable_range;
  params.map_update.usable_range = o.usable_range;
  params.map_update.max_free_range = o.usable_range;
  params.look_ahead.localisation_particles = o.localisation_particles;
  params.look_ahead.steps = o.look_ahead;
  params.look_ahead.beam_stride = o.beam_stride;
  params.look_ahead.sampling = o.lp_sampling;
  params.look_ahead.motion_mixture = o.lp_motion_mixture;
  params.look_ahead.guide_starts = o.lp_guide_starts;
  params.look_ahead.guide_on_poor_match = o.lp_guide_on_poor_match;
  params.matcher = o.matcher;
  params.matcher.odometry_weight = o.odometry_weight;
  if (o.min_score_fraction >= 0.0f) params.matcher.min_score_fraction = o.min_score_fraction;
  params.observation.scale = o.observation_scale;
  if (o.weight_scale > 0.0f) params.weight_scale = o.weight_scale;
  params.smp_start = o.smp_start;
  params.smp_start_scale = o.smp_start_scale;
  params.observation.sigma_hit = o.sigma_hit;
  params.observation.window_cells = o.window_cells;
  params.motion = params.motion.Scaled(o.motion_noise_scale);
  if (o.motion_noise_scale < 1.0f) {
    params.motion.min_sigma_trans *= o.motion_noise_scale;
    params.motion.min_sigma_rot *= o.motion_noise_scale;
  }

  // The parameters are checked before the log is read: the map is centred on the first scan's
  // pose (the filter starts at the origin of the odometry frame; the reference pose only places
  // the map).
  const float side_m = o.map_size > 0.0f ? o.map_size : kDefaultMapCells * o.resolution;
  params.map = GridGeometry::Centered(0.0f, 0.0f, side_m, side_m, o.resolution);
  const Status init = slam.Init(params, Se2f());
  if (!init.ok()) {
    rep->failure = RunFailure::kParams;
    rep->error = std::string("the filter rejected the parameters (GridSlam::Init: ") +
                 init.str() + "): " + DescribeParamError(params, Config::kParticles);
    return;
  }
  if (!stream.Open(o.log_path.c_str(), o.stream).ok()) {
    rep->failure = RunFailure::kInput;
    rep->error = Where(o.log_path.c_str(), stream.error().line, stream.error().reason);
    return;
  }
  std::vector<pf::Pose2d> reference_by_scan, odometry_by_scan;
  std::vector<double> time_by_scan;
  std::vector<unsigned> line_by_scan;
  std::vector<int> number_by_scan;  // 0-based index among the log's scans (rejected ones too)
  std::vector<StoredScan> stored_scans;
  std::vector<StepRecord> steps;
  Se2f carried;  // odometry of scans rejected with --skip-bad, composed into the next increment
  Status s;
  int n = 0;
  while ((s = stream.Next(&scan)).ok()) {
    if (o.max_scans > 0 && n >= o.max_scans) break;
    ++n;
    float range_max = o.range_max > 0.0f ? o.range_max : scan.max_range_m;
    if (range_max <= 0.0f) range_max = 80.0f;  // CARMEN FLASER: SICK LMS max-range is 81.9 m
    const Se2f u = carried * Se2f(static_cast<float>(scan.odometry_increment.x),
                                  static_cast<float>(scan.odometry_increment.y),
                                  static_cast<float>(scan.odometry_increment.theta));
    ScanCheck check;
    if (o.no_return_above > 0.0f) {
      // The log's no-return marker (e.g. 51.2 m or 81.91 m): such a beam says nothing (no hit,
      // and nothing about free space: it may have passed through glass or been absorbed).
      for (int b = 0; b < scan.num_beams; ++b) {
        if (scan.ranges_m[b] > o.no_return_above) scan.ranges_m[b] = 0.0f;
      }
    }
    Status a = laser.Assign(Span<const float>(scan.ranges_m, scan.num_beams), scan.start_angle_rad,
                            scan.angular_resolution_rad, range_max, InvalidRangePolicy::kNoReturn,
                            &check);
    if (!a.ok()) {
      char why[160];
      std::snprintf(why, sizeof(why), "bad scan (%s, beam %d): %s", ScanProblemName(check.problem),
                    static_cast<int>(check.beam), a.str());
      rep->error = Where(o.log_path.c_str(), scan.line, why);
      rep->failure = RunFailure::kFilter;
      if (!o.skip_bad_scans) return;
      ++rep->scans_rejected;
      carried = u;  // the skipped scan's odometry goes into the next increment
      continue;
    }
    const double u0 = ThreadCpuSeconds();
    ScanCheck ucheck;
    const Status st = slam.Update(u, laser.view(), &ucheck);
    rep->update_ms.push_back(1e3 * (ThreadCpuSeconds() - u0));
    if (!st.ok()) {
      char why[240];
      if (ucheck.problem == ScanProblem::kOdometryJump) {
        std::snprintf(why, sizeof(why),
                      "odometry increment %.3f m / %.3f rad exceeds the limit %.2f m / %.2f rad "
                      "(--max-odom-translation / --max-odom-rotation; with --skip-bad the "
                      "increment is dropped) (%s)",
                      static_cast<double>(std::hypot(u.x(), u.y())),
                      static_cast<double>(std::fabs(u.theta())),
                      static_cast<double>(params.max_translation_increment),
                      static_cast<double>(params.max_rotation_increment), st.str());
      } else {
        std::snprintf(why, sizeof(why), "filter rejected the scan / odometry increment (%s: %s)",
                      ScanProblemName(ucheck.problem), st.str());
      }
      rep->error = Where(o.log_path.c_str(), scan.line, why);
      rep->failure = RunFailure::kFilter;
      if (!o.skip_bad_scans) return;
      ++rep->scans_rejected;
      // A bad scan's odometry is carried into the next increment; an implausible increment
      // (above the limits) is dropped, since carrying it would reject every later scan too.
      // Keep the scan index bookkeeping aligned with Update() calls that succeeded only.
      carried = ucheck.problem == ScanProblem::kOdometryJump ? Se2f() : u;
      continue;
    }
    carried = Se2f();
    reference_by_scan.push_back(scan.reference_pose);
    line_by_scan.push_back(scan.line);
    number_by_scan.push_back(n - 1);
    steps.emplace_back();
    if (slam.telemetry().processed) {
      const StepTelemetry& tm = slam.telemetry();
      rep->smp_fallbacks += tm.smp_fallbacks;
      rep->smp_evaluations += tm.smp_evaluations;
      if (tm.processed_scan >= 0 && static_cast<std::size_t>(tm.processed_scan) < steps.size()) {
        StepRecord& sr = steps[static_cast<std::size_t>(tm.processed_scan)];
        sr = {true, tm.neff, tm.resampled, tm.smp_fallbacks, tm.smp_evaluations};
      }
    }
    if (o.map_check) {
      const LaserScanView lv = laser.view();
      StoredScan sc;
      sc.ranges.assign(lv.ranges.begin(), lv.ranges.end());
      sc.angle_min = lv.angle_min;
      sc.angle_increment = lv.angle_increment;
      sc.range_max = lv.range_max;
      stored_scans.push_back(std::move(sc));
    }
    odometry_by_scan.push_back(scan.odometry_pose);
    time_by_scan.push_back(scan.timestamp_s);
    rep->has_reference = scan.has_reference;
    if (o.progress && (n % 50 == 0)) {
      const StepTelemetry& tm = slam.telemetry();
      const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::fprintf(stderr, "\r[%s] scan %d (line %u) %.1f s  Neff %.1f/%d  patches %d/%d  steps %u   ",
                   ProposalShortName(o.proposal), n, scan.line, el, static_cast<double>(tm.neff),
                   slam.particle_count(), tm.patches_in_use, tm.patch_capacity, tm.total_steps);
    }
  }
  if (!s.ok() && s != Status::NotFound()) {
    char why[200];
    std::snprintf(why, sizeof(why), "%s (%s)", stream.error().reason, s.str());
    rep->failure = RunFailure::kInput;
    rep->error = Where(o.log_path.c_str(), stream.error().line, why);
    return;
  }
  if (n == 0) {
    rep->failure = RunFailure::kInput;
    rep->error = Where(o.log_path.c_str(), 0, "no laser scans in the log");
    return;
  }
  const Status f = slam.Flush();
  if (f.ok() && slam.telemetry().processed) {
    const StepTelemetry& tm = slam.telemetry();
    rep->smp_fallbacks += tm.smp_fallbacks;
    rep->smp_evaluations += tm.smp_evaluations;
    if (tm.processed_scan >= 0 && static_cast<std::size_t>(tm.processed_scan) < steps.size()) {
      steps[static_cast<std::size_t>(tm.processed_scan)] = {true, tm.neff, tm.resampled,
                                                             tm.smp_fallbacks, tm.smp_evaluations};
    }
  }
  if (!f.ok()) {
    rep->failure = RunFailure::kFilter;
    rep->error = Where(o.log_path.c_str(), 0, "Flush failed");
    return;
  }
  rep->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  rep->cpu_seconds = ThreadCpuSeconds() - cpu0;
  if (o.progress) std::fprintf(stderr, "\n");
  rep->scans_read = n;
  const StepTelemetry& tm = slam.telemetry();
  rep->scans_processed = static_cast<int>(tm.total_steps);
  rep->resamplings = static_cast<int>(tm.total_resamplings);
  rep->not_integrated = static_cast<int>(tm.total_not_integrated);
  rep->directory_full = static_cast<int>(tm.total_directory_full);
  rep->map_patch_capacity = slam.best_map().max_patches();
  rep->trajectory_gaps = static_cast<int>(tm.total_trajectory_gaps);

  rep->peak_patches = slam.patch_pool().peak_in_use();
  rep->patch_capacity = slam.patch_pool().capacity();
  rep->full_map_patches = slam.best_map().AllocatedPatches();
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  rep->max_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;

  const int best = slam.best_particle();
  std::vector<TrajectoryPoint> traj(static_cast<std::size_t>(slam.TrajectoryLength(best)));
  const int got = slam.CopyTrajectory(best, Span<TrajectoryPoint>(traj.data(), traj.size()));
  traj.resize(static_cast<std::size_t>(got));
  std::vector<std::uint32_t> traj_scan_index;
  for (const TrajectoryPoint& p : traj) {
    if (p.scan_index >= reference_by_scan.size()) continue;
    traj_scan_index.push_back(p.scan_index);
    rep->best_trajectory.push_back(ToPose(p.world_T_robot));
    rep->reference.push_back(reference_by_scan[p.scan_index]);
    rep->odometry.push_back(odometry_by_scan[p.scan_index]);
    rep->timestamps.push_back(time_by_scan[p.scan_index]);
    rep->scan_numbers.push_back(number_by_scan[p.scan_index]);
    rep->log_lines.push_back(line_by_scan[p.scan_index]);
  }
  if (!rep->best_trajectory.empty()) {
    const pf::Pose2d d = pf::Between(rep->best_trajectory.front(), rep->best_trajectory.back());
    rep->loop_gap_m = std::hypot(d.x, d.y);
    rep->loop_gap_rad = std::fabs(d.theta);
  }
  if (rep->has_reference) {
    // One-step errors of the best trajectory: the first bad one, and the CSV.
    std::FILE* csv = o.steps_csv.empty() ? nullptr : std::fopen(o.steps_csv.c_str(), "w");
    if (!o.steps_csv.empty() && csv == nullptr) WriteFailed(rep, o.steps_csv);
    if (csv != nullptr) {
      std::fprintf(csv, "scan,line,trans_err_m,rot_err_deg,neff,resampled,fallbacks,evaluations\n");
    }
    for (std::size_t i = 1; i < rep->best_trajectory.size(); ++i) {
      const pf::Pose2d d_est = pf::Between(rep->best_trajectory[i - 1], rep->best_trajectory[i]);
      const pf::Pose2d d_ref = pf::Between(rep->reference[i - 1], rep->reference[i]);
      const pf::Pose2d e = pf::Between(d_ref, d_est);
      const double t = std::hypot(e.x, e.y);
      const double r = std::fabs(e.theta) * 180.0 / M_PI;
      const std::uint32_t k = traj_scan_index[i];
      if (rep->first_bad_step < 0 && (t > 0.1 || r > 2.0)) {
        rep->first_bad_step = static_cast<int>(k);
        rep->first_bad_line = line_by_scan[k];
      }
      if (csv != nullptr) {
        const StepRecord& sr = steps[k];
        std::fprintf(csv, "%u,%u,%.4f,%.3f,%.2f,%d,%d,%d\n", k, line_by_scan[k], t, r,
                     static_cast<double>(sr.neff), sr.resampled ? 1 : 0, sr.fallbacks,
                     sr.evaluations);
      }
    }
    if (csv != nullptr && (std::ferror(csv) != 0) | (std::fclose(csv) != 0)) {
      WriteFailed(rep, o.steps_csv);
    }
    if (o.map_check && !rep->best_trajectory.empty()) {
      const pf::Pose2d map_T_ref =
          pf::Compose(rep->best_trajectory.front(), pf::Inverse(rep->reference.front()));
      std::vector<pf::Pose2d> aligned;
      aligned.reserve(rep->reference.size());
      for (const pf::Pose2d& rp : rep->reference) aligned.push_back(pf::Compose(map_T_ref, rp));
      rep->check_occupied_reference =
          MapOccupiedCells(params.map, params.map_update, stored_scans, traj_scan_index, aligned);
      rep->check_occupied_slam = MapOccupiedCells(params.map, params.map_update, stored_scans,
                                                  traj_scan_index, rep->best_trajectory);
    }
    for (int sep : o.eval_separations) {
      rep->slam_error.push_back(ComputeRelativeError(rep->best_trajectory, rep->reference, sep));
      rep->odometry_error.push_back(ComputeRelativeError(rep->odometry, rep->reference, sep));
    }
  }

  // Map extent: the closest the best trajectory came to the map edge (beams beyond it are
  // clipped: the map does not grow).
  rep->edge_margin_m = 1e9;
  rep->map_side_m = static_cast<double>(params.map.width) * params.map.resolution;
  for (std::size_t i = 0; i < rep->best_trajectory.size(); ++i) {
    const pf::Pose2d& q = rep->best_trajectory[i];
    const double ox = static_cast<double>(params.map.origin_x);
    const double oy = static_cast<double>(params.map.origin_y);
    const double w = static_cast<double>(params.map.width) * params.map.resolution;
    const double h = static_cast<double>(params.map.height) * params.map.resolution;
    const double m = std::min(std::min(q.x - ox, ox + w - q.x), std::min(q.y - oy, oy + h - q.y));
    if (m < rep->edge_margin_m) {
      rep->edge_margin_m = m;
      rep->edge_scan = static_cast<int>(traj_scan_index[i]);
    }
  }

  if (!o.out_prefix.empty()) {
    int bx0 = 0, by0 = 0, bx1 = 0, by1 = 0;
    std::size_t export_cells = 1;
    if (pf::KnownBounds(slam.best_map(), &bx0, &by0, &bx1, &by1)) {
      export_cells = static_cast<std::size_t>(bx1 - bx0 + 1 + 40) *
                     static_cast<std::size_t>(by1 - by0 + 1 + 40);
    }
    std::vector<std::int8_t> cells(export_cells);
    pf::OccupancyImage img;
    if (pf::ExportGrid(slam.best_map(), true, 20, Span<std::int8_t>(cells.data(), cells.size()), &img).ok()) {
      const std::string base = o.out_prefix + "_map";
      if (!pf::WriteMapPgmYaml(base.c_str(), img).ok()) WriteFailed(rep, base + ".pgm/.yaml");
      if (!pf::WriteMapPng((base + ".png").c_str(), img).ok()) WriteFailed(rep, base + ".png");
      // The log's reference in the map frame: aligned at the first processed scan.
      std::vector<pf::Pose2d> aligned;
      if (rep->has_reference && !rep->best_trajectory.empty()) {
        const pf::Pose2d map_T_ref =
            pf::Compose(rep->best_trajectory.front(), pf::Inverse(rep->reference.front()));
        aligned.reserve(rep->reference.size());
        for (const pf::Pose2d& r : rep->reference) aligned.push_back(pf::Compose(map_T_ref, r));
      }
      WritePicture(o.out_prefix + ".png", img, *rep, aligned, rep);
      pf::SvgWriter svg;
      const std::string svg_path = o.out_prefix + ".svg";
      if (!svg.Open(svg_path.c_str(), img, 1.0, o.log_path.c_str()).ok()) {
        WriteFailed(rep, svg_path);
      } else {
        svg.AddPath(rep->odometry.data(), rep->odometry.size(), "#a0a0ff", 1.0, "raw odometry").IgnoreError();
        if (!aligned.empty()) {
          svg.AddPath(aligned.data(), aligned.size(), "#20a020", 1.0, "log reference (aligned at the first scan)").IgnoreError();
        }
        svg.AddPath(rep->best_trajectory.data(), rep->best_trajectory.size(), "#e02020", 1.5, "best particle").IgnoreError();
        char caption[200];
        std::snprintf(caption, sizeof(caption), "%s, %d particles, %d scans", ProposalShortName(o.proposal), o.particles, n);
        svg.AddCaption(caption).IgnoreError();
        if (!svg.Close().ok()) WriteFailed(rep, svg_path);
      }
    } else {
      WriteFailed(rep, o.out_prefix + "_map.*");
    }
    const std::string traj_path = o.out_prefix + "_trajectory.txt";
    if (!WriteIndexedTrajectory(traj_path, *rep)) WriteFailed(rep, traj_path);
    if (o.tum) {
      const std::string tum_path = o.out_prefix + "_trajectory.tum";
      if (!WriteTum(tum_path, rep->best_trajectory, rep->timestamps)) WriteFailed(rep, tum_path);
      if (rep->has_reference) {
        const std::string ref_path = o.out_prefix + "_reference.tum";
        if (!WriteTum(ref_path, rep->reference, rep->timestamps)) WriteFailed(rep, ref_path);
      }
    }
  }
  rep->failure = RunFailure::kNone;  // a skipped scan (--skip-bad) is a warning, not a failure
  rep->ok = true;
}

}  // namespace

double ThreadCpuSeconds() {
  struct timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

const char* ProposalShortName(Proposal p) {
  switch (p) {
    case Proposal::kOdometry: return "OP";
    case Proposal::kScanMatching: return "SMP";
    case Proposal::kLookAhead: return "LP";
  }
  return "?";
}

RunReport RunLog(const RunOptions& o) {
  RunReport rep;
  if (o.particles >= 1 && o.particles <= Config30::kParticles) {
    Run<Config30>(o, &rep);
  } else if (o.particles >= 1 && o.particles <= Config50::kParticles) {
    Run<Config50>(o, &rep);
  } else {
    rep.failure = RunFailure::kParams;
    rep.error = "--particles must be 1..50 (compile-time capacities 30 and 50)";
  }
  return rep;
}

}  // namespace rbslam::grid_cli
