/* The grid laser SLAM filter through C: presets, init and parameter errors, a room loop with
 * biased odometry, map and trajectory access, bad scans and odometry (the filter unchanged),
 * look-ahead flush, reset. */
#include <math.h>
#include <string.h>

#include "rbslam/c/rbslam.h"
#include "runner.h"
#include "scenes.h"

static RBSLAM_ALIGNED_STORAGE unsigned char g_small[RBSLAM_GRID_SMALL_STORAGE_BYTES];
#if !(defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL)
static RBSLAM_ALIGNED_STORAGE unsigned char g_host[RBSLAM_GRID_HOST_STORAGE_BYTES];
#endif

enum { kBeams = 91, kMaxSteps = 40 };
static const float kRangeMax = 8.0f;

/* The room loop of tests/grid: from (1.8, 1.8) along +x, 0.1 m steps, then a left turn. The
 * odometry over-reports translation by 6 % and rotation by 0.012 rad per step. */
typedef struct path {
  rbslam_pose2 truth[kMaxSteps];
  rbslam_pose2 odometry[kMaxSteps]; /* increments; [0] is zero */
  int count;
} path;

static void make_path(path* p) {
  rbslam_pose2 pose = {1.8f, 1.8f, 0.0f};
  int s;
  p->count = 0;
  p->truth[0] = pose;
  p->odometry[0].x = p->odometry[0].y = p->odometry[0].theta = 0.0f;
  p->count = 1;
  for (s = 1; s < kMaxSteps; ++s) {
    rbslam_pose2 u;
    u.x = s < 24 ? 0.1f : 0.02f;
    u.y = 0.0f;
    u.theta = s < 24 ? 0.0f : 0.19635f;
    pose = scene_compose(&pose, &u);
    p->truth[s] = pose;
    p->odometry[s].x = u.x * 1.06f;
    p->odometry[s].y = 0.0f;
    p->odometry[s].theta = u.theta + 0.012f;
    ++p->count;
  }
}

static rbslam_grid_params room_params(rbslam_grid_proposal proposal) {
  rbslam_grid_params p;
  rbslam_grid_default_params(&p);
  p.proposal = proposal;
  p.seed = 42;
  p.start.x = 1.8f;
  p.start.y = 1.8f;
  p.start.theta = 0.0f;
  p.map.resolution_m = 0.05f;
  p.map.width_cells = 128; /* 6.4 m square centred on the room */
  p.map.height_cells = 128;
  p.map.origin_x_m = 2.5f - 3.2f;
  p.map.origin_y_m = 2.0f - 3.2f;
  p.motion.alpha1 = 0.2f;
  p.motion.alpha2 = 0.1f;
  p.motion.alpha3 = 0.2f;
  p.motion.alpha4 = 0.05f;
  p.motion.min_sigma_trans = 0.01f;
  p.motion.min_sigma_rot = 0.01f;
  p.observation.beam_step = 2;
  p.observation.scale = 0.5f;
  p.look_ahead.localisation_particles = 16;
  p.look_ahead.steps = 2;
  return p;
}

static rbslam_laser_scan make_scan(const float* ranges, int count) {
  rbslam_laser_scan s;
  s.ranges = ranges;
  s.count = count;
  s.angle_min_rad = -1.5707963f;
  s.angle_increment_rad = 0.034906585f;
  s.range_max_m = kRangeMax;
  s.policy = RBSLAM_RANGES_STORED;
  return s;
}

static float g_ranges[400];
static path g_path;
static rbslam_grid* g_loop; /* the filter after the room loop (for the map test) */

/* Scan of the room at the true pose of step t, with +-1 cm of uniform noise on the hits. */
static rbslam_laser_scan room_scan(int t, uint64_t* rng) {
  int i;
  scene_room_scan(&g_path.truth[t], kBeams, kRangeMax, g_ranges);
  for (i = 0; i < kBeams; ++i) {
    if (g_ranges[i] < kRangeMax) g_ranges[i] += 0.02f * (scene_uniform(rng) - 0.5f);
  }
  return make_scan(g_ranges, kBeams);
}

static rbslam_grid* init_small(const rbslam_grid_params* p) {
  rbslam_grid* g = NULL;
  if (rbslam_grid_init(g_small, sizeof g_small, RBSLAM_GRID_SMALL, p, &g) != RBSLAM_OK) return NULL;
  return g;
}

/* Runs steps [0, steps) of the path; checks each step's telemetry and weights. */
static void run_room(rbslam_grid* g, int steps, uint64_t seed) {
  uint64_t rng = seed;
  int t, i;
  for (t = 0; t < steps; ++t) {
    const rbslam_laser_scan scan = room_scan(t, &rng);
    rbslam_grid_telemetry tm;
    rbslam_scan_check check;
    float sum = 0.0f;
    CHECK_STATUS(rbslam_grid_update(g, &g_path.odometry[t], &scan, &check), RBSLAM_OK);
    CHECK(check.problem == RBSLAM_SCAN_OK && check.beam == -1);
    CHECK_STATUS(rbslam_grid_telemetry_get(g, &tm), RBSLAM_OK);
    CHECK(tm.update_index == (uint32_t)t);
    if (tm.processed) {
      CHECK(tm.neff >= 1.0f - 1e-3f && tm.neff <= (float)rbslam_grid_particle_count(g) + 1e-3f);
      CHECK(tm.best_particle == rbslam_grid_best_particle(g));
      CHECK(tm.patches_in_use > 0 && tm.patches_in_use <= tm.patch_capacity);
    }
    for (i = 0; i < rbslam_grid_particle_count(g); ++i) {
      rbslam_pose2 pose;
      float w = -1.0f;
      CHECK_STATUS(rbslam_grid_particle(g, i, &pose, &w), RBSLAM_OK);
      CHECK(w >= 0.0f && w <= 1.0f);
      sum += w;
    }
    CHECK(fabsf(sum - 1.0f) < 1e-4f);
  }
}

static float distance(const rbslam_pose2* a, const rbslam_pose2* b) {
  return sqrtf((a->x - b->x) * (a->x - b->x) + (a->y - b->y) * (a->y - b->y));
}

#if defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL
enum { kSteps = 28 }; /* qemu-system-arm is 10-30x slower than the host */
#else
enum { kSteps = kMaxSteps };
#endif

static void presets_report_their_capacity(void) {
  int32_t n = 0, beams = 0, cells = 0;
  CHECK_STATUS(rbslam_grid_preset_capacity(RBSLAM_GRID_SMALL, &n, &beams, &cells), RBSLAM_OK);
  CHECK(n == 8 && beams == 181 && cells == 64 * 1024);
  CHECK_STATUS(rbslam_grid_preset_capacity(RBSLAM_GRID_HOST, &n, &beams, &cells), RBSLAM_OK);
  CHECK(n == 30 && beams == 361 && cells == 1024 * 1024);
  CHECK_STATUS(rbslam_grid_preset_capacity(RBSLAM_GRID_HOST, NULL, NULL, NULL), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_preset_capacity((rbslam_grid_preset)2, &n, &beams, &cells),
               RBSLAM_INVALID_ARGUMENT);
}

static void default_params_are_the_cpp_defaults(void) {
  rbslam_grid_params p;
  memset(&p, 0xff, sizeof p);
  rbslam_grid_default_params(&p);
  CHECK(p.proposal == RBSLAM_PROPOSAL_SCAN_MATCHING);
  CHECK(p.particles == 0 && p.seed == 1u);
  CHECK(p.map.resolution_m == 0.05f && p.map.width_cells == 0 && p.map.height_cells == 0);
  CHECK(p.start.x == 0.0f && p.start.theta == 0.0f);
  CHECK(p.motion.alpha1 == 0.1f && p.motion.alpha2 == 0.05f);
  CHECK(p.map_update.log_odds_free == -0.2f && p.map_update.log_odds_occupied == 0.9f);
  CHECK(p.observation.sigma_hit_m == 0.05f && p.observation.window_cells == 2);
  CHECK(p.matcher.min_score_fraction == 0.1f && p.matcher.max_evaluations == 200);
  CHECK(p.look_ahead.localisation_particles == 100 && p.look_ahead.steps == 5);
  CHECK(p.look_ahead.scan_matched == 0 && p.look_ahead.guide_on_poor_match == 0);
  CHECK(p.weight_scale == 0.15f && p.resample_threshold == 0.5f);
  CHECK(p.resampling == RBSLAM_RESAMPLING_SYSTEMATIC);
  CHECK(p.smp_start == RBSLAM_SMP_START_SAMPLE_THEN_PREDICTION && p.smp_start_scale == 0.5f);
  CHECK(p.max_translation_increment_m == 5.0f && p.max_rotation_increment_rad == 3.5f);
  rbslam_grid_default_params(NULL);
}

static void init_rejects_bad_storage(void) {
  rbslam_grid* g = NULL;
  rbslam_grid_params p = room_params(RBSLAM_PROPOSAL_SCAN_MATCHING);
  const size_t need = rbslam_grid_storage_size(RBSLAM_GRID_SMALL);
  CHECK_STATUS(rbslam_grid_init(NULL, need, RBSLAM_GRID_SMALL, &p, &g), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_init(g_small, need, RBSLAM_GRID_SMALL, NULL, &g),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_init(g_small, need, RBSLAM_GRID_SMALL, &p, NULL),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_init(g_small + 4, need, RBSLAM_GRID_SMALL, &p, &g),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_init(g_small, need - 1, RBSLAM_GRID_SMALL, &p, &g),
               RBSLAM_RESOURCE_EXHAUSTED);
  CHECK_STATUS(rbslam_grid_init(g_small, need, (rbslam_grid_preset)5, &p, &g),
               RBSLAM_INVALID_ARGUMENT);
  CHECK(g == NULL);
}

static void init_rejects_bad_params(void) {
  rbslam_grid* g = NULL;
  const rbslam_grid_params good = room_params(RBSLAM_PROPOSAL_SCAN_MATCHING);
  rbslam_grid_params p;
  int k;
  for (k = 0; k < 18; ++k) {
    rbslam_status expected = RBSLAM_INVALID_ARGUMENT;
    rbslam_status st;
    p = good;
    switch (k) {
      case 0: p.particles = 9; expected = RBSLAM_OUT_OF_RANGE; break;
      case 1: p.particles = -1; break;
      case 2: p.map.width_cells = 300; p.map.height_cells = 300; expected = RBSLAM_OUT_OF_RANGE; break;
      case 3: p.map.resolution_m = (float)NAN; break;
      case 4: p.map.width_cells = 0; p.map.height_cells = 0; p.map.resolution_m = 0.0f; break;
      case 5: p.map.width_cells = -5; break;
      case 6: p.proposal = (rbslam_grid_proposal)3; break;
      case 7: p.resampling = (rbslam_resampling)3; break;
      case 8: p.look_ahead.scan_matched = 2; break;
      case 9: p.start.x = (float)INFINITY; break;
      case 10: p.robot_T_laser.theta = (float)NAN; break;
      case 11: p.look_ahead.localisation_particles = 101; expected = RBSLAM_OUT_OF_RANGE; break;
      case 12: p.look_ahead.steps = 6; expected = RBSLAM_OUT_OF_RANGE; break;
      case 13: p.weight_scale = 0.0f; break;
      case 14: p.motion.alpha1 = (float)NAN; break;
      case 15: p.smp_start = (rbslam_smp_start)4; break;
      case 16: p.smp_start_scale = 0.0f; break;
      default: p.observation.sigma_hit_m = -1.0f; break;
    }
    st = rbslam_grid_init(g_small, sizeof g_small, RBSLAM_GRID_SMALL, &p, &g);
    if (st != expected) printf("  bad-params case %d\n", k);
    CHECK_STATUS(st, expected);
  }
  CHECK(g == NULL);
  p = good;
  p.look_ahead.steps = 5; /* the SMALL maximum */
  p.look_ahead.localisation_particles = 100;
  CHECK_STATUS(rbslam_grid_init(g_small, sizeof g_small, RBSLAM_GRID_SMALL, &p, &g), RBSLAM_OK);
}

static void auto_map_is_centred_on_the_start(void) {
  rbslam_grid_params p;
  rbslam_grid_map_info info;
  rbslam_pose2 best;
  rbslam_grid* g;
  int i;
  rbslam_grid_default_params(&p);
  p.start.x = 10.0f;
  p.start.y = -3.0f;
  p.start.theta = 0.5f;
  g = init_small(&p);
  REQUIRE(g != NULL);
  CHECK_STATUS(rbslam_grid_map_info_get(g, &info), RBSLAM_OK);
  CHECK(info.width_cells == 256 && info.height_cells == 256 && info.resolution_m == 0.05f);
  CHECK(fabsf(info.origin_x_m - (10.0f - 6.4f)) < 1e-4f);
  CHECK(fabsf(info.origin_y_m - (-3.0f - 6.4f)) < 1e-4f);
  CHECK(rbslam_grid_particle_count(g) == 8);
  CHECK_STATUS(rbslam_grid_best_pose(g, &best), RBSLAM_OK);
  CHECK(best.x == 10.0f && best.y == -3.0f && fabsf(best.theta - 0.5f) < 1e-6f);
  for (i = 0; i < 8; ++i) {
    float w = 0.0f;
    CHECK_STATUS(rbslam_grid_particle(g, i, &best, &w), RBSLAM_OK);
    CHECK(fabsf(w - 0.125f) < 1e-6f);
  }
  p.particles = 3;
  CHECK_STATUS(rbslam_grid_reset(g, &p), RBSLAM_OK);
  CHECK(rbslam_grid_particle_count(g) == 3);
}

static void scan_matching_tracks_the_room_loop(void) {
  rbslam_grid_params p = room_params(RBSLAM_PROPOSAL_SCAN_MATCHING);
  rbslam_grid* g = init_small(&p);
  rbslam_pose2 best, dead = g_path.truth[0];
  rbslam_grid_trajectory_point traj[kMaxSteps + 1], last[5];
  size_t n = 0;
  int t;
  float err, dead_err;
  rbslam_grid_telemetry tm;
  REQUIRE(g != NULL);
  g_loop = g;
  run_room(g, kSteps, 99u);
  for (t = 0; t < kSteps; ++t) dead = scene_compose(&dead, &g_path.odometry[t]);
  CHECK_STATUS(rbslam_grid_flush(g), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_best_pose(g, &best), RBSLAM_OK);
  err = distance(&best, &g_path.truth[kSteps - 1]);
  dead_err = distance(&dead, &g_path.truth[kSteps - 1]);
  printf("  SMP after %d scans: error %.3f m (odometry alone %.3f m)\n", kSteps, err, dead_err);
  CHECK(err < 0.1f);
  CHECK(dead_err > 2.0f * err);
  CHECK_STATUS(rbslam_grid_telemetry_get(g, &tm), RBSLAM_OK);
  CHECK(tm.total_steps == (uint32_t)kSteps);
  CHECK(tm.not_integrated == 0);
  /* Trajectory: one pose per scan, oldest first. */
  CHECK_STATUS(rbslam_grid_copy_trajectory(g, -1, traj, kMaxSteps + 1, &n), RBSLAM_OK);
  CHECK(n == (size_t)kSteps);
  for (t = 1; t < (int)n; ++t) CHECK(traj[t].scan_index == traj[t - 1].scan_index + 1u);
  CHECK(n > 0 && traj[n - 1].scan_index == (uint32_t)(kSteps - 1));
  CHECK(n > 0 && distance(&traj[n - 1].pose, &best) < 1e-6f);
  CHECK_STATUS(rbslam_grid_copy_trajectory(g, rbslam_grid_best_particle(g), last, 5, &n),
               RBSLAM_OK);
  CHECK(n == 5 && last[0].scan_index == (uint32_t)(kSteps - 5) &&
        last[4].scan_index == (uint32_t)(kSteps - 1));
  CHECK_STATUS(rbslam_grid_copy_trajectory(g, -1, NULL, 0, &n), RBSLAM_OK);
  CHECK(n == 0);
  CHECK_STATUS(rbslam_grid_copy_trajectory(g, 8, traj, 5, &n), RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_copy_trajectory(g, -2, traj, 5, &n), RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_copy_trajectory(g, -1, NULL, 5, &n), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_copy_trajectory(g, -1, traj, 5, NULL), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_copy_trajectory(NULL, -1, traj, 5, &n), RBSLAM_INVALID_ARGUMENT);
}

static int8_t g_window[140 * 140];

/* After the loop: walls occupied, the corridor free, beyond the walls unknown; the window copy
 * agrees with the cell reads and is 0 off the map. Uses the filter of the previous test. */
static void map_cells_show_the_room(void) {
  rbslam_grid* g = g_loop;
  int32_t cx = -1, cy = -1, x, y;
  float l = 0.0f, prob = 0.0f;
  rbslam_grid_map_info info;
  int mismatches = 0, outside_nonzero = 0;
  REQUIRE(rbslam_grid_particle_count(g) == 8);
  CHECK_STATUS(rbslam_grid_map_info_get(g, &info), RBSLAM_OK);
  CHECK(info.width_cells == 128 && info.height_cells == 128);
  /* the far wall at x = 5 m, seen head-on: its noisy hits land in the cells around x = 5 m */
  CHECK_STATUS(rbslam_grid_world_to_cell(g, 5.02f, 1.8f, &cx, &cy), RBSLAM_OK);
  CHECK(cx == (int32_t)floorf((5.02f - info.origin_x_m) / 0.05f));
  {
    float best_l = -100.0f, best_p = 0.0f;
    int32_t c;
    for (c = cx - 2; c <= cx + 1; ++c) {
      CHECK_STATUS(rbslam_grid_cell(g, c, cy, &l, &prob), RBSLAM_OK);
      if (l > best_l) {
        best_l = l;
        best_p = prob;
      }
    }
    printf("  wall cells (%d..%d, %d): highest log-odds %.2f, p %.3f\n", (int)cx - 2, (int)cx + 1,
           (int)cy, best_l, best_p);
    CHECK(best_l > 0.4f && best_p > 0.6f);
    CHECK(fabsf(best_p - 1.0f / (1.0f + expf(-best_l))) < 1e-5f);
  }
  /* a free cell the robot drove through */
  CHECK_STATUS(rbslam_grid_world_to_cell(g, 3.0f, 1.8f, &cx, &cy), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_cell(g, cx, cy, &l, &prob), RBSLAM_OK);
  CHECK(l < 0.0f && prob < 0.5f);
  /* beyond the wall: never observed */
  CHECK_STATUS(rbslam_grid_world_to_cell(g, 5.6f, 1.8f, &cx, &cy), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_cell(g, cx, cy, &l, NULL), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_cell(g, cx, cy, NULL, &prob), RBSLAM_OK);
  CHECK(l == 0.0f && prob == 0.5f);
  /* outside the map, NaN, huge */
  cx = cy = 12345;
  CHECK_STATUS(rbslam_grid_world_to_cell(g, 20.0f, 0.0f, &cx, &cy), RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_world_to_cell(g, 1e30f, 0.0f, &cx, &cy), RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_world_to_cell(g, 0.0f, -1e30f, &cx, &cy), RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_world_to_cell(g, (float)NAN, 0.0f, &cx, &cy), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_world_to_cell(g, 0.0f, (float)INFINITY, &cx, &cy),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_world_to_cell(g, 1.0f, 1.0f, NULL, &cy), RBSLAM_INVALID_ARGUMENT);
  CHECK(cx == 12345 && cy == 12345);
  CHECK_STATUS(rbslam_grid_cell(g, -1, 0, &l, &prob), RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_cell(g, 0, 128, &l, &prob), RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_cell(NULL, 0, 0, &l, &prob), RBSLAM_INVALID_ARGUMENT);
  /* a window overhanging the map by 6 cells on every side */
  CHECK_STATUS(rbslam_grid_copy_map_window(g, -1, -6, -6, 140, 140, g_window, sizeof g_window),
               RBSLAM_OK);
  for (y = 0; y < 140; ++y) {
    for (x = 0; x < 140; ++x) {
      const int8_t v = g_window[y * 140 + x];
      if (x < 6 || y < 6 || x >= 134 || y >= 134) {
        outside_nonzero += v != 0;
      } else {
        float lc = 0.0f;
        if (rbslam_grid_cell(g, x - 6, y - 6, &lc, NULL) != RBSLAM_OK ||
            fabsf((float)v * RBSLAM_GRID_LOG_ODDS_UNIT - lc) > 1e-5f) {
          ++mismatches;
        }
      }
    }
  }
  CHECK(mismatches == 0);
  CHECK(outside_nonzero == 0);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, 7, 0, 0, 10, 10, g_window, sizeof g_window),
               RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, 8, 0, 0, 10, 10, g_window, sizeof g_window),
               RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, -2, 0, 0, 10, 10, g_window, sizeof g_window),
               RBSLAM_OUT_OF_RANGE);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, -1, 0, 0, 0, 10, g_window, sizeof g_window),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, -1, 0, 0, 10, -1, g_window, sizeof g_window),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, -1, 0, 0, 10, 10, g_window, 99),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, -1, 0, 0, 10, 10, NULL, 100),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, -1, 2147483600, 0, 100, 1, g_window, 100),
               RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_copy_map_window(g, -1, -2147483647, -2147483647, 10, 10, g_window,
                                           100),
               RBSLAM_OK); /* far off the map: all unknown */
  CHECK(g_window[0] == 0 && g_window[99] == 0);
}

/* Every bad update is refused with its reason, and the filter does not move. */
static void bad_updates_leave_the_filter_unchanged(void) {
  rbslam_grid_params p = room_params(RBSLAM_PROPOSAL_SCAN_MATCHING);
  rbslam_grid* g = init_small(&p);
  uint64_t rng = 5u;
  rbslam_pose2 before, after, u = {0.1f, 0.0f, 0.0f}, bad_u;
  rbslam_grid_telemetry tm0, tm1;
  rbslam_laser_scan scan;
  rbslam_scan_check check;
  float saved;
  int k;
  REQUIRE(g != NULL);
  run_room(g, 3, 1u);
  CHECK_STATUS(rbslam_grid_best_pose(g, &before), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_telemetry_get(g, &tm0), RBSLAM_OK);
  scan = room_scan(3, &rng);
  for (k = 0; k < 15; ++k) {
    rbslam_laser_scan s = scan;
    const rbslam_pose2* odo = &u;
    rbslam_status expected = RBSLAM_INVALID_ARGUMENT;
    rbslam_scan_problem problem = RBSLAM_SCAN_OK;
    int beam = -1;
    rbslam_status st;
    saved = g_ranges[10];
    bad_u = u;
    switch (k) {
      case 0: odo = NULL; break;
      case 1: s.ranges = NULL; break;
      case 2: s.count = 0; problem = RBSLAM_SCAN_EMPTY; break;
      case 3: s.count = 182; expected = RBSLAM_OUT_OF_RANGE; problem = RBSLAM_SCAN_OVER_CAPACITY; break;
      case 4: g_ranges[10] = (float)NAN; problem = RBSLAM_SCAN_NAN; beam = 10; break;
      case 5: g_ranges[10] = -0.5f; problem = RBSLAM_SCAN_NEGATIVE; beam = 10; break;
      case 6: g_ranges[10] = -(float)INFINITY; problem = RBSLAM_SCAN_INFINITE; beam = 10; break;
      case 7: bad_u.theta = (float)NAN; odo = &bad_u; problem = RBSLAM_SCAN_ODOMETRY_NOT_FINITE; break;
      case 8: bad_u.x = 10.0f; odo = &bad_u; problem = RBSLAM_SCAN_ODOMETRY_JUMP; break;
      case 9: s.angle_increment_rad = 0.0f; problem = RBSLAM_SCAN_BAD_ANGLES; break;
      case 10: s.range_max_m = 0.0f; problem = RBSLAM_SCAN_BAD_RANGE_MAX; break;
      case 11: s.policy = (rbslam_range_policy)9; break;
      case 12: s.policy = RBSLAM_RANGES_REJECT; g_ranges[10] = 0.0f; problem = RBSLAM_SCAN_ZERO; beam = 10; break;
      case 13: s.policy = RBSLAM_RANGES_REJECT; g_ranges[10] = (float)INFINITY; problem = RBSLAM_SCAN_INFINITE; beam = 10; break;
      default: s.count = -3; problem = RBSLAM_SCAN_EMPTY; break;
    }
    check.problem = RBSLAM_SCAN_NAN; /* overwritten by every call */
    check.beam = 1234;
    st = rbslam_grid_update(g, odo, &s, &check);
    if (st != expected || check.problem != problem || check.beam != beam) {
      printf("  bad-update case %d: %s, problem %d, beam %d\n", k, rbslam_status_name(st),
             (int)check.problem, (int)check.beam);
    }
    CHECK_STATUS(st, expected);
    CHECK(check.problem == problem);
    CHECK(check.beam == beam);
    g_ranges[10] = saved;
  }
  CHECK_STATUS(rbslam_grid_update(NULL, &u, &scan, NULL), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_update(g, &u, NULL, NULL), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_best_pose(g, &after), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_telemetry_get(g, &tm1), RBSLAM_OK);
  CHECK(memcmp(&before, &after, sizeof before) == 0);
  CHECK(tm1.update_index == tm0.update_index && tm1.total_steps == tm0.total_steps);
  /* NO_RETURN reads a zero as "no return"; REJECT takes a clean scan. */
  g_ranges[10] = 0.0f;
  scan.policy = RBSLAM_RANGES_NO_RETURN;
  CHECK_STATUS(rbslam_grid_update(g, &g_path.odometry[3], &scan, &check), RBSLAM_OK);
  CHECK(check.problem == RBSLAM_SCAN_OK);
  scan = room_scan(4, &rng);
  scan.policy = RBSLAM_RANGES_REJECT;
  CHECK_STATUS(rbslam_grid_update(g, &g_path.odometry[4], &scan, NULL), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_telemetry_get(g, &tm1), RBSLAM_OK);
  CHECK(tm1.total_steps == tm0.total_steps + 2u);
}

static void look_ahead_runs_behind_and_flushes(void) {
  rbslam_grid_params p = room_params(RBSLAM_PROPOSAL_LOOK_AHEAD);
  rbslam_grid* g = init_small(&p);
  rbslam_grid_telemetry tm;
  rbslam_pose2 best;
  REQUIRE(g != NULL);
  run_room(g, 6, 3u);
  CHECK_STATUS(rbslam_grid_telemetry_get(g, &tm), RBSLAM_OK);
  CHECK(tm.pending_scans == 2);
  CHECK(tm.total_steps == 4u);
  CHECK_STATUS(rbslam_grid_flush(g), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_telemetry_get(g, &tm), RBSLAM_OK);
  CHECK(tm.pending_scans == 0 && tm.total_steps == 6u);
  CHECK_STATUS(rbslam_grid_best_pose(g, &best), RBSLAM_OK);
  CHECK(distance(&best, &g_path.truth[5]) < 0.15f);
  CHECK_STATUS(rbslam_grid_flush(NULL), RBSLAM_INVALID_ARGUMENT);
}

static void reset_validates_before_it_restarts(void) {
  rbslam_grid_params p = room_params(RBSLAM_PROPOSAL_ODOMETRY);
  rbslam_grid* g = init_small(&p);
  rbslam_pose2 before, after;
  rbslam_grid_telemetry tm;
  REQUIRE(g != NULL);
  run_room(g, 3, 2u);
  CHECK_STATUS(rbslam_grid_best_pose(g, &before), RBSLAM_OK);
  p.particles = 20;
  CHECK_STATUS(rbslam_grid_reset(g, &p), RBSLAM_OUT_OF_RANGE);
  p.particles = 0;
  p.proposal = (rbslam_grid_proposal)-1;
  CHECK_STATUS(rbslam_grid_reset(g, &p), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_reset(g, NULL), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_reset(NULL, &p), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_best_pose(g, &after), RBSLAM_OK);
  CHECK(memcmp(&before, &after, sizeof before) == 0);
  p = room_params(RBSLAM_PROPOSAL_ODOMETRY);
  p.start.x = 2.0f;
  CHECK_STATUS(rbslam_grid_reset(g, &p), RBSLAM_OK);
  CHECK_STATUS(rbslam_grid_best_pose(g, &after), RBSLAM_OK);
  CHECK(after.x == 2.0f && after.y == 1.8f);
  CHECK_STATUS(rbslam_grid_telemetry_get(g, &tm), RBSLAM_OK);
  CHECK(tm.total_steps == 0u);
}

static void null_handles_are_refused(void) {
  rbslam_pose2 pose;
  rbslam_grid_telemetry tm;
  rbslam_grid_map_info info;
  float w;
  static RBSLAM_ALIGNED_STORAGE unsigned char zeros[256];
  rbslam_grid* never = (rbslam_grid*)(void*)zeros;
  rbslam_grid* g = init_small(NULL);
  CHECK(g == NULL); /* NULL params */
  CHECK(rbslam_grid_particle_count(NULL) == 0);
  CHECK(rbslam_grid_best_particle(NULL) == -1);
  CHECK(rbslam_grid_particle_count(never) == 0);
  CHECK_STATUS(rbslam_grid_best_pose(NULL, &pose), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_best_pose(never, &pose), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_particle(NULL, 0, &pose, &w), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_telemetry_get(NULL, &tm), RBSLAM_INVALID_ARGUMENT);
  CHECK_STATUS(rbslam_grid_map_info_get(NULL, &info), RBSLAM_INVALID_ARGUMENT);
  {
    rbslam_grid_params p = room_params(RBSLAM_PROPOSAL_SCAN_MATCHING);
    g = init_small(&p);
    REQUIRE(g != NULL);
    CHECK_STATUS(rbslam_grid_best_pose(g, NULL), RBSLAM_INVALID_ARGUMENT);
    CHECK_STATUS(rbslam_grid_telemetry_get(g, NULL), RBSLAM_INVALID_ARGUMENT);
    CHECK_STATUS(rbslam_grid_map_info_get(g, NULL), RBSLAM_INVALID_ARGUMENT);
    CHECK_STATUS(rbslam_grid_particle(g, 0, NULL, &w), RBSLAM_INVALID_ARGUMENT);
    CHECK_STATUS(rbslam_grid_particle(g, 0, &pose, NULL), RBSLAM_OK); /* weight optional */
    CHECK_STATUS(rbslam_grid_particle(g, 8, &pose, &w), RBSLAM_OUT_OF_RANGE);
    CHECK_STATUS(rbslam_grid_particle(g, -1, &pose, &w), RBSLAM_OUT_OF_RANGE);
  }
}

static void host_preset_runs(void) {
#if defined(RBSLAM_BARE_METAL) && RBSLAM_BARE_METAL
  printf("  skipped on bare metal (the HOST preset is %lu bytes)\n",
         (unsigned long)rbslam_grid_storage_size(RBSLAM_GRID_HOST));
#else
  rbslam_grid_params p = room_params(RBSLAM_PROPOSAL_SCAN_MATCHING);
  rbslam_grid* g = NULL;
  rbslam_pose2 best;
  int32_t beams = 0;
  p.map.width_cells = 0; /* auto: 1024 x 1024 cells */
  p.map.height_cells = 0;
  CHECK_STATUS(rbslam_grid_init(g_host, sizeof g_host, RBSLAM_GRID_HOST, &p, &g), RBSLAM_OK);
  REQUIRE(g != NULL);
  CHECK(rbslam_grid_particle_count(g) == 30);
  run_room(g, 8, 4u);
  CHECK_STATUS(rbslam_grid_best_pose(g, &best), RBSLAM_OK);
  CHECK(distance(&best, &g_path.truth[7]) < 0.1f);
  CHECK_STATUS(rbslam_grid_preset_capacity(RBSLAM_GRID_HOST, NULL, &beams, NULL), RBSLAM_OK);
  {
    rbslam_laser_scan s = make_scan(g_ranges, 361);
    int i;
    for (i = 0; i < 361; ++i) g_ranges[i] = 3.0f;
    s.angle_increment_rad = 0.0174533f * 0.5f;
    CHECK_STATUS(rbslam_grid_update(g, &g_path.odometry[8], &s, NULL), RBSLAM_OK);
    s.count = 362;
    CHECK_STATUS(rbslam_grid_update(g, &g_path.odometry[8], &s, NULL), RBSLAM_OUT_OF_RANGE);
  }
#endif
}

static void setup(void) { make_path(&g_path); }

const test_case grid_tests[] = {
    {"(setup: the room path)", setup},
    {"presets report their capacity", presets_report_their_capacity},
    {"default params are the C++ defaults", default_params_are_the_cpp_defaults},
    {"init rejects bad storage", init_rejects_bad_storage},
    {"init rejects bad params", init_rejects_bad_params},
    {"an auto-sized map is centred on the start", auto_map_is_centred_on_the_start},
    {"SMP tracks the room loop; trajectory copies", scan_matching_tracks_the_room_loop},
    {"map cells show the room; window copy", map_cells_show_the_room},
    {"bad updates leave the filter unchanged", bad_updates_leave_the_filter_unchanged},
    {"LP runs behind and flushes", look_ahead_runs_behind_and_flushes},
    {"reset validates before it restarts", reset_validates_before_it_restarts},
    {"NULL and uninitialised handles are refused", null_handles_are_refused},
    {"the HOST preset runs", host_preset_runs},
    {NULL, NULL},
};
