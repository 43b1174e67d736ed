/* rbslam C interface: the grid laser SLAM filter (Grzonka et al. 2007; C++: rbslam::GridSlam,
 * lib/rbslam/grid/grid_slam.h and README.md there). C99.
 *
 * A Rao-Blackwellised particle filter: each particle has a pose, a weight, a copy-on-write
 * occupancy grid (int8 log-odds cells in 0.1 nat, 32x32-cell patches from one shared pool) and a
 * trajectory. Proposals: odometry (OP), scan matching (SMP, the default) or look-ahead (LP).
 *
 * Use:
 *   static RBSLAM_ALIGNED_STORAGE unsigned char buf[RBSLAM_GRID_SMALL_STORAGE_BYTES];
 *   rbslam_grid_params p;  rbslam_grid_default_params(&p);   (then set p.start, p.map, ...)
 *   rbslam_grid* g;
 *   rbslam_grid_init(buf, sizeof buf, RBSLAM_GRID_SMALL, &p, &g);
 *   for each scan: rbslam_grid_update(g, &odometry_increment, &scan, NULL);
 *   rbslam_grid_flush(g);  rbslam_grid_best_pose(g, &pose);  rbslam_grid_copy_map_window(...);
 */
#ifndef RBSLAM_C_GRID_H_
#define RBSLAM_C_GRID_H_

#include "rbslam/c/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Capacities (the C++ GridSlamConfig<particles, beams, table patches, pool patches,
 *  trajectory nodes, LP localisation particles, LP steps>). */
typedef enum rbslam_grid_preset {
  /** Cortex-M: GridSlamConfig<8, 181, 64, 128, 1024, 100, 5>: 8 particles, 181 beams, maps up to
   *  256 x 256 cells (12.8 m at 5 cm), 128 shared 1 KB patches, 1,024 trajectory nodes,
   *  LP l <= 100, k <= 5 (the defaults fit every preset). */
  RBSLAM_GRID_SMALL = 0,
  /** Host: GridSlamConfig<30, 361, 1024, 6000, 60000, 100, 8>: 30 particles, 361 beams, maps up
   *  to 1024 x 1024 cells (51.2 m at 5 cm), 6,000 patches (6.2 MB), 60,000 trajectory nodes,
   *  LP l <= 100, k <= 8. */
  RBSLAM_GRID_HOST = 1,
  RBSLAM_GRID_PRESET_FORCE_INT32 = 0x7fffffff /**< not a preset */
} rbslam_grid_preset;

/* Upper bounds of rbslam_grid_storage_size() [bytes] on every target (static_assert). */
#define RBSLAM_GRID_SMALL_STORAGE_BYTES 192512  /* 188 KB; exact: x86-64 191,384 */
#define RBSLAM_GRID_HOST_STORAGE_BYTES 8030208  /* 7,842 KB; exact: x86-64 8,028,872 */

typedef enum rbslam_grid_proposal {
  RBSLAM_PROPOSAL_ODOMETRY = 0,      /**< OP: sample the motion model */
  RBSLAM_PROPOSAL_SCAN_MATCHING = 1, /**< SMP: around a scan match (default) */
  RBSLAM_PROPOSAL_LOOK_AHEAD = 2,    /**< LP: look-ahead, runs `look_ahead.steps` scans behind */
  RBSLAM_PROPOSAL_FORCE_INT32 = 0x7fffffff /**< not a proposal */
} rbslam_grid_proposal;

typedef enum rbslam_resampling {
  RBSLAM_RESAMPLING_SYSTEMATIC = 0,
  RBSLAM_RESAMPLING_STRATIFIED = 1,
  RBSLAM_RESAMPLING_RESIDUAL = 2,
  RBSLAM_RESAMPLING_FORCE_INT32 = 0x7fffffff /**< not a scheme */
} rbslam_resampling;

/** Where the SMP scan matcher starts (rbslam::SmpStart). */
typedef enum rbslam_smp_start {
  RBSLAM_SMP_START_PREDICTION = 0,              /**< the odometry prediction */
  RBSLAM_SMP_START_SAMPLE = 1,                  /**< a motion-model draw */
  RBSLAM_SMP_START_SAMPLE_THEN_PREDICTION = 2,  /**< a draw, the prediction if that match is poor */
  RBSLAM_SMP_START_BOTH = 3,                    /**< both climbs, the higher objective kept */
  RBSLAM_SMP_START_FORCE_INT32 = 0x7fffffff     /**< not a start */
} rbslam_smp_start;

/** Map extent. width_cells = height_cells = 0: the largest square the preset holds, centred on
 *  the start pose (origin_* ignored). */
typedef struct rbslam_grid_map_params {
  float resolution_m;   /**< [m] side of a cell (0.05) */
  float origin_x_m;     /**< [m] world x of the lower-left corner of cell (0, 0) */
  float origin_y_m;     /**< [m] world y of the lower-left corner of cell (0, 0) */
  int32_t width_cells;  /**< [cells] along x (0: auto) */
  int32_t height_cells; /**< [cells] along y (0: auto) */
} rbslam_grid_map_params;

/** Odometry motion model (Thrun et al.), odometry_model.h. */
typedef struct rbslam_grid_motion_params {
  float alpha1;          /**< [rad^2/rad^2] rotation noise from rotation (0.1) */
  float alpha2;          /**< [rad^2/m^2] rotation noise from translation (0.05) */
  float alpha3;          /**< [m^2/m^2] translation noise from translation (0.1) */
  float alpha4;          /**< [m^2/rad^2] translation noise from rotation (0.05) */
  float min_sigma_trans; /**< [m] floor of the translation std-dev (0.002) */
  float min_sigma_rot;   /**< [rad] floor of the rotation std-devs (0.002) */
} rbslam_grid_motion_params;

/** Map update, scan_integration.h. */
typedef struct rbslam_grid_map_update_params {
  float log_odds_free;     /**< [nat] added to cells a beam passes through, < 0 (-0.2) */
  float log_odds_occupied; /**< [nat] added to the endpoint cell, > 0 (0.9) */
  float log_odds_clamp;    /**< [nat] |log-odds| bound, <= 12.7 (5) */
  float usable_range_m;    /**< [m] hits farther count as max-range readings (30) */
  float max_free_range_m;  /**< [m] max-range readings clear free space up to this (8) */
} rbslam_grid_map_update_params;

/** Endpoint observation model, observation_model.h. */
typedef struct rbslam_grid_observation_params {
  float sigma_hit_m;           /**< [m] endpoint std-dev (0.05) */
  float z_hit;                 /**< [-] weight of the Gaussian term, > 0 (1) */
  float z_floor;               /**< [-] uniform floor per beam, > 0 (0.05) */
  float scale;                 /**< [-] multiplier of the summed log-likelihood, (0, 1] (1) */
  int32_t window_cells;        /**< [cells] search half-width, 0..4 (2) */
  int32_t beam_step;           /**< [-] every beam_step-th beam, >= 1 (1) */
  float free_offset_cells;     /**< [cells] free-cell check distance, 0 disables (1.5) */
  float occupied_threshold;    /**< [nat] log-odds above which a cell is occupied (0.4) */
  float usable_range_m;        /**< [m] hits farther are skipped (30) */
} rbslam_grid_observation_params;

/** Hill-climbing scan matcher (SMP and LP scan-matched), scan_matcher.h. */
typedef struct rbslam_grid_matcher_params {
  float linear_step_m;         /**< [m] initial step (0.05) */
  float angular_step_rad;      /**< [rad] initial step (0.05) */
  int32_t refinements;         /**< [-] step halvings (3) */
  int32_t max_evaluations;     /**< [-] score evaluations per match (200) */
  float min_score_fraction;    /**< [-] good match: score >= this x used beams (0.1) */
  int32_t min_beams;           /**< [beams] fewer used beams: poor match (10) */
  int32_t beam_stride;         /**< [-] score every beam_stride-th beam (2) */
  int32_t window_cells;        /**< [cells] score search half-width (1) */
  float odometry_weight;       /**< [score per 0.5 sigma^2] odometry prior weight, 0 off (1) */
  float prior_step_fraction;   /**< [-] initial steps from the prior's std-devs, 0 off (0) */
} rbslam_grid_matcher_params;

/** Look-ahead proposal (LP), look_ahead.h. */
typedef struct rbslam_grid_look_ahead_params {
  int32_t localisation_particles; /**< [-] l, <= the preset's maximum (100) */
  int32_t steps;                  /**< [scans] k, <= the preset's maximum (5; SMALL 5, HOST 8) */
  float resample_threshold;       /**< [-] resample the l particles when Neff < this x l (0.5) */
  int32_t beam_stride;            /**< [-] beams used by the localisation particles (1) */
  int32_t scan_matched;           /**< [bool] localisation particles around a scan match (0:
                                       the paper's motion-model samples) */
  float motion_mixture;           /**< [-] scan-matched: motion-model fraction, [0, 1) (0) */
  int32_t guide_starts;           /**< [-] scan-matched: hill-climbing starts, 1..3 (1) */
  int32_t guide_on_poor_match;    /**< [bool] scan-matched: guide also from a poor match (0) */
} rbslam_grid_look_ahead_params;

/** Filter parameters (rbslam::GridSlamParams; defaults from rbslam_grid_default_params). */
typedef struct rbslam_grid_params {
  rbslam_grid_proposal proposal;  /**< (SCAN_MATCHING) */
  int32_t particles;              /**< [-] N, 0 = the preset's maximum (0) */
  uint64_t seed;                  /**< [-] seed of the filter's random generator (1) */
  rbslam_pose2 start;             /**< [m, m, rad] world_T_robot at the first scan (0, 0, 0) */
  rbslam_grid_map_params map;
  rbslam_pose2 robot_T_laser;     /**< [m, m, rad] laser mounting in the robot frame (0) */
  rbslam_grid_motion_params motion;
  rbslam_grid_map_update_params map_update;
  rbslam_grid_observation_params observation;
  rbslam_grid_matcher_params matcher;
  float smp_sigma_xy_m;           /**< [m] SMP stencil scale (0.02) */
  float smp_sigma_theta_rad;      /**< [rad] SMP stencil scale (0.01) */
  rbslam_smp_start smp_start;     /**< SMP matcher start (rbslam_grid_default_params) */
  float smp_start_scale;          /**< [-] std-dev scale of the start's draw, (0, 100] */
  rbslam_grid_look_ahead_params look_ahead;
  float weight_scale;             /**< [-] tempering of the log-weight increments, (0, 1] (0.15) */
  rbslam_resampling resampling;   /**< (SYSTEMATIC) */
  float resample_threshold;       /**< [-] resample when Neff < this x N, (0, 1] (0.5) */
  float min_translation_m;        /**< [m] process a scan only after this travel (0) */
  float min_rotation_rad;         /**< [rad] ... or this turn (0) */
  float max_translation_increment_m; /**< [m] larger odometry increments rejected (5) */
  float max_rotation_increment_rad;  /**< [rad] larger turns rejected (3.5) */
} rbslam_grid_params;

/** What a scan's ranges mean (rbslam::InvalidRangePolicy). NaN and -inf are always rejected. */
typedef enum rbslam_range_policy {
  RBSLAM_RANGES_STORED = 0,    /**< 0 = no return (ignored), +inf or >= range_max = max range,
                                    < 0 rejected (the filter's own form) */
  RBSLAM_RANGES_REJECT = 1,    /**< 0, < 0 or +inf rejected */
  RBSLAM_RANGES_NO_RETURN = 2, /**< <= 0 = no return, +inf = max range */
  RBSLAM_RANGES_FORCE_INT32 = 0x7fffffff /**< not a policy */
} rbslam_range_policy;

/** One planar scan. Beam i points at angle_min_rad + i * angle_increment_rad (laser frame,
 *  x forward, y left). */
typedef struct rbslam_laser_scan {
  const float* ranges;        /**< [m] one per beam */
  int32_t count;              /**< [beams] >= 1, <= the preset's beams */
  float angle_min_rad;        /**< [rad] angle of beam 0 */
  float angle_increment_rad;  /**< [rad] between beams, > 0; fan <= 2 pi */
  float range_max_m;          /**< [m] readings >= this are max-range readings, > 0 */
  rbslam_range_policy policy; /**< how 0 / negative / inf ranges are read */
} rbslam_laser_scan;

/** Why rbslam_grid_update refused a scan (rbslam::ScanProblem). */
typedef enum rbslam_scan_problem {
  RBSLAM_SCAN_OK = 0,
  RBSLAM_SCAN_NAN = 1,
  RBSLAM_SCAN_INFINITE = 2,
  RBSLAM_SCAN_NEGATIVE = 3,
  RBSLAM_SCAN_ZERO = 4,
  RBSLAM_SCAN_OVER_CAPACITY = 5,
  RBSLAM_SCAN_EMPTY = 6,
  RBSLAM_SCAN_BAD_ANGLES = 7,
  RBSLAM_SCAN_BAD_RANGE_MAX = 8,
  RBSLAM_SCAN_ODOMETRY_NOT_FINITE = 9,
  RBSLAM_SCAN_ODOMETRY_JUMP = 10,
  RBSLAM_SCAN_PROBLEM_FORCE_INT32 = 0x7fffffff /**< not a problem */
} rbslam_scan_problem;

typedef struct rbslam_scan_check {
  rbslam_scan_problem problem; /**< the first problem found */
  int32_t beam;                /**< [-] index of the offending beam, -1 if none */
} rbslam_scan_check;

/** The last update or flush (a subset of rbslam::StepTelemetry). */
typedef struct rbslam_grid_telemetry {
  uint32_t update_index;    /**< [-] 0-based count of the update reported */
  int32_t processed;        /**< [bool] a filter step ran (0: gated or LP buffering) */
  int32_t pending_scans;    /**< [scans] buffered for the look-ahead */
  float neff;               /**< [particles] effective sample size before resampling */
  int32_t resampled;        /**< [bool] */
  int32_t best_particle;    /**< [-] highest weight after the step */
  int32_t patches_in_use;   /**< [patches] pool use after the step */
  int32_t patch_capacity;   /**< [patches] */
  int32_t not_integrated;   /**< [particles] scan not integrated (pool full) */
  int32_t smp_fallbacks;    /**< [particles] SMP: poor matches that fell back to OP */
  uint32_t total_steps;     /**< [-] filter steps since init */
  uint32_t total_resamplings; /**< [-] since init */
} rbslam_grid_telemetry;

/** Map extent of the filter (the same for every particle). */
typedef struct rbslam_grid_map_info {
  float resolution_m;   /**< [m] side of a cell */
  float origin_x_m;     /**< [m] world x of the lower-left corner of cell (0, 0) */
  float origin_y_m;     /**< [m] world y of the lower-left corner of cell (0, 0) */
  int32_t width_cells;  /**< [cells] along x */
  int32_t height_cells; /**< [cells] along y */
} rbslam_grid_map_info;

/** One pose of a particle's trajectory. */
typedef struct rbslam_grid_trajectory_point {
  rbslam_pose2 pose;   /**< [m, m, rad] world_T_robot */
  uint32_t scan_index; /**< [-] 0-based index of the update that gave the scan */
} rbslam_grid_trajectory_point;

/** One stored log-odds step of a cell [nat]: a cell value q means log-odds q x 0.1 nat. */
#define RBSLAM_GRID_LOG_ODDS_UNIT 0.1f

typedef struct rbslam_grid rbslam_grid; /**< opaque */

/** Fills `params` with the defaults above (the C++ defaults, map auto-sized). NULL: no-op. */
void rbslam_grid_default_params(rbslam_grid_params* params);

/** Exact storage size of a preset [bytes], 0 for an unknown preset. */
size_t rbslam_grid_storage_size(rbslam_grid_preset preset);
/** Required alignment of the storage [bytes], 0 for an unknown preset. */
size_t rbslam_grid_storage_align(rbslam_grid_preset preset);
/** The preset's capacities (any pointer may be NULL). INVALID_ARGUMENT for an unknown preset. */
rbslam_status rbslam_grid_preset_capacity(rbslam_grid_preset preset, int32_t* particles,
                                          int32_t* beams, int32_t* max_map_cells);

/** Constructs the filter in `storage` and initialises it (N particles at params->start, empty
 *  maps). INVALID_ARGUMENT: NULL storage/params/out, unknown preset, misaligned storage, bad
 *  params; OUT_OF_RANGE: params beyond the preset (particles, map size, LP l or k);
 *  RESOURCE_EXHAUSTED: size too small. *out is set on OK only. */
rbslam_status rbslam_grid_init(void* storage, size_t size, rbslam_grid_preset preset,
                               const rbslam_grid_params* params, rbslam_grid** out);

/** Restarts the filter with new parameters (same preset). On error the filter is unchanged. */
rbslam_status rbslam_grid_reset(rbslam_grid* grid, const rbslam_grid_params* params);

/** Feeds one odometry increment (robot frame of the previous update: Between(odom_{t-1},
 *  odom_t)) and the scan taken at the new pose. Errors (filter unchanged): INVALID_ARGUMENT
 *  (NULL, non-finite or too large increment, bad scan), OUT_OF_RANGE (more beams than the
 *  preset). `check` (optional) names the problem. A full patch pool is not an error: see
 *  telemetry.not_integrated. */
rbslam_status rbslam_grid_update(rbslam_grid* grid, const rbslam_pose2* odometry_increment,
                                 const rbslam_laser_scan* scan, rbslam_scan_check* check);

/** Processes the scans the look-ahead still holds (LP); no-op for OP/SMP. */
rbslam_status rbslam_grid_flush(rbslam_grid* grid);

rbslam_status rbslam_grid_telemetry_get(const rbslam_grid* grid, rbslam_grid_telemetry* out);

/** Particles N, or 0 for NULL. */
int32_t rbslam_grid_particle_count(const rbslam_grid* grid);
/** Index of the highest-weight particle, or -1 for NULL. */
int32_t rbslam_grid_best_particle(const rbslam_grid* grid);
/** Pose of the best particle. */
rbslam_status rbslam_grid_best_pose(const rbslam_grid* grid, rbslam_pose2* pose);
/** Pose and normalised weight (sums to 1) of particle i (weight may be NULL).
 *  OUT_OF_RANGE for i outside [0, N). */
rbslam_status rbslam_grid_particle(const rbslam_grid* grid, int32_t i, rbslam_pose2* pose,
                                   float* weight);
/** Copies particle i's trajectory (i = -1: the best), oldest first, the newest `capacity` if
 *  longer; *count = poses written. */
rbslam_status rbslam_grid_copy_trajectory(const rbslam_grid* grid, int32_t i,
                                          rbslam_grid_trajectory_point* out, size_t capacity,
                                          size_t* count);

rbslam_status rbslam_grid_map_info_get(const rbslam_grid* grid, rbslam_grid_map_info* info);
/** Cell holding world point (x, y) [m]. OUT_OF_RANGE when outside the map (outputs unchanged),
 *  INVALID_ARGUMENT for NaN/inf. */
rbslam_status rbslam_grid_world_to_cell(const rbslam_grid* grid, float x_m, float y_m,
                                        int32_t* cx, int32_t* cy);
/** Best map's cell (cx, cy): log-odds [nat] and occupancy probability in (0, 1) (0.5 unknown);
 *  either output may be NULL. OUT_OF_RANGE when the cell is outside the map. */
rbslam_status rbslam_grid_cell(const rbslam_grid* grid, int32_t cx, int32_t cy, float* log_odds,
                               float* probability);
/** Copies the window [cx0, cx0 + width) x [cy0, cy0 + height) of particle i's map (i = -1: the
 *  best) as stored log-odds (int8, RBSLAM_GRID_LOG_ODDS_UNIT nat per step, 0 = unknown), row y
 *  = cy0 first, out[(y - cy0) * width + (x - cx0)]. Cells outside the map read 0. The window
 *  may overhang the map. INVALID_ARGUMENT: NULL, width/height <= 0, out_size < width x height;
 *  OUT_OF_RANGE: i outside [-1, N). */
rbslam_status rbslam_grid_copy_map_window(const rbslam_grid* grid, int32_t i, int32_t cx0,
                                          int32_t cy0, int32_t width, int32_t height,
                                          int8_t* out, size_t out_size);

#ifdef __cplusplus
}  /* extern "C" */
#endif

#endif /* RBSLAM_C_GRID_H_ */
