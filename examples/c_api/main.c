/* rbslam from C: a two-view pose search on synthetic correspondences and a few steps of the grid
 * filter in a synthetic room (both from scenes.h), through the C99 interface (rbslam/c/rbslam.h).
 *
 * Everything lives in static storage sized by the header's RBSLAM_*_STORAGE_BYTES bounds: no
 * heap. On a Cortex-M board this image is linked NO_HEAP (every heap entry point is a link
 * error) and prints through semihosting. Exit code: the number of failed checks (0 = all hold).
 */
#include <math.h>
#include <stdint.h>

#include "console.h"
#include "rbslam/c/rbslam.h"
#include "scenes.h"

static int g_failures = 0;

static void check(int ok, const char* what) {
  console_puts(ok ? "  ok    " : "  FAIL  ");
  console_puts(what);
  console_puts("\n");
  if (!ok) ++g_failures;
}

static void print_status(const char* what, rbslam_status st) {
  console_puts(what);
  console_puts(": ");
  console_puts(rbslam_status_name(st));
  console_puts("\n");
}

/* ---- Two-view pose search ------------------------------------------------------------------ */

enum { kPoints = 50, kOutliers = 10 };

static RBSLAM_ALIGNED_STORAGE unsigned char g_search_storage[RBSLAM_POSE_SEARCH_P64_STORAGE_BYTES];
static two_view_scene g_scene;

static void pose_search_demo(void) {
  const float deg = 0.017453293f;
  const rbslam_camera cam = scene_camera();
  rbslam_pose_search_params params;
  rbslam_pose_search* search = NULL;
  rbslam_motion_hypothesis best[3];
  size_t found = 0;
  float rot_err, dir_err;
  uint64_t rng = 2026u;
  rbslam_status st;
  int i, k;

  console_puts("Two-view pose search (P64 preset, coarse-to-fine)\n");
  /* 50 points 3-8 m in front of camera 1 seen from camera 2 (scenes.h), the first 10 matches
   * outliers; +-0.5 px of noise on every pixel. */
  scene_two_view(kPoints, kOutliers, 2026u, &g_scene);
  for (i = 0; i < 2 * kPoints; ++i) {
    g_scene.uv1[i] += scene_uniform(&rng) - 0.5f;
    g_scene.uv2[i] += scene_uniform(&rng) - 0.5f;
  }
  rbslam_pose_search_default_params(&params);
  st = rbslam_pose_search_init(g_search_storage, sizeof g_search_storage, RBSLAM_POSE_SEARCH_P64,
                               &params, &search);
  print_status("  init", st);
  check(st == RBSLAM_OK, "pose search init");
  if (st != RBSLAM_OK) return;
  st = rbslam_pose_search_pixels(search, &cam, NULL, g_scene.uv1, g_scene.uv2, kPoints, best, 3,
                                 &found);
  print_status("  search", st);
  check(st == RBSLAM_OK && found >= 1, "search found a hypothesis");
  if (st != RBSLAM_OK || found == 0) return;
  console_puts("  rotations scored: ");
  console_int((long long)rbslam_pose_search_rotations_scored(search));
  console_puts(", hypotheses: ");
  console_int((long long)found);
  console_puts("\n  best: q (w x y z) = ");
  for (k = 0; k < 4; ++k) {
    console_float(best[0].rotation_wxyz[k], 5);
    console_puts(k < 3 ? " " : "\n");
  }
  console_puts("        t = ");
  for (k = 0; k < 3; ++k) {
    console_float(best[0].translation[k], 4);
    console_puts(k < 2 ? " " : "\n");
  }
  console_puts("        inliers ");
  console_int((long long)best[0].inlier_count);
  console_puts(" of 50, score ");
  console_int((long long)best[0].score);
  console_puts(", rms ");
  console_float(best[0].rms_error_rad * 1000.0f, 3);
  console_puts(" mrad\n");
  rot_err = scene_rotation_error(best[0].rotation, g_scene.R) / deg;
  dir_err = scene_angle(best[0].translation, g_scene.t) / deg;
  console_puts("        rotation error ");
  console_float(rot_err, 3);
  console_puts(" deg, direction error ");
  console_float(dir_err, 2);
  console_puts(" deg\n");
  check(rot_err < 0.5f, "rotation within 0.5 deg of the truth");
  check(dir_err < 5.0f, "translation direction within 5 deg");
  check(best[0].inlier_count >= 36, "at least 36 of the 40 true matches are inliers");
}

/* ---- Grid filter --------------------------------------------------------------------------- */

enum { kBeams = 91, kSteps = 16, kMapW = 40, kMapH = 32 };
static const float kRangeMax = 8.0f;

static RBSLAM_ALIGNED_STORAGE unsigned char g_grid_storage[RBSLAM_GRID_SMALL_STORAGE_BYTES];
static float g_ranges[kBeams];
static int8_t g_window[(kMapW * 4) * (kMapH * 4)];

static void grid_demo(void) {
  rbslam_grid_params params;
  rbslam_grid* grid = NULL;
  rbslam_pose2 truth = {1.0f, 1.5f, 0.0f}, best;
  rbslam_grid_map_info info;
  rbslam_grid_telemetry tm;
  rbslam_laser_scan scan;
  rbslam_status st;
  uint64_t rng = 7u;
  int step, i, x, y;
  float err = 0.0f;
  int32_t cx0 = 0, cy0 = 0;

  console_puts("Grid SLAM (SMALL preset, scan-matching proposal)\n");
  rbslam_grid_default_params(&params);
  params.seed = 3;
  params.start = truth;
  params.map.resolution_m = 0.05f; /* auto extent: 256 x 256 cells around the start */
  params.observation.beam_step = 2;
  params.observation.scale = 0.5f;
  st = rbslam_grid_init(g_grid_storage, sizeof g_grid_storage, RBSLAM_GRID_SMALL, &params, &grid);
  print_status("  init", st);
  check(st == RBSLAM_OK, "grid init");
  if (st != RBSLAM_OK) return;
  scan.ranges = g_ranges;
  scan.count = kBeams;
  scan.angle_min_rad = -1.5707963f;
  scan.angle_increment_rad = 0.034906585f; /* 2 deg */
  scan.range_max_m = kRangeMax;
  scan.policy = RBSLAM_RANGES_STORED;
  for (step = 0; step < kSteps; ++step) {
    /* true motion: 0.15 m forward and a slight left turn; the odometry reports 8 % more */
    rbslam_pose2 u = {0.15f, 0.0f, 0.03f}, odo;
    if (step == 0) u.x = u.theta = 0.0f;
    truth.x += u.x * cosf(truth.theta);
    truth.y += u.x * sinf(truth.theta);
    truth.theta += u.theta;
    odo.x = 1.08f * u.x;
    odo.y = 0.0f;
    odo.theta = 1.08f * u.theta;
    scene_room_scan(&truth, kBeams, kRangeMax, g_ranges); /* the room of scenes.h */
    for (i = 0; i < kBeams; ++i) {
      if (g_ranges[i] < kRangeMax) g_ranges[i] += 0.02f * (scene_uniform(&rng) - 0.5f);
    }
    st = rbslam_grid_update(grid, &odo, &scan, NULL);
    if (st != RBSLAM_OK) {
      print_status("  update", st);
      break;
    }
    (void)rbslam_grid_best_pose(grid, &best);
    err = sqrtf((best.x - truth.x) * (best.x - truth.x) + (best.y - truth.y) * (best.y - truth.y));
    if (step % 3 == 0 || step == kSteps - 1) {
      (void)rbslam_grid_telemetry_get(grid, &tm);
      console_puts("  scan ");
      console_int(step);
      console_puts(": best (");
      console_float(best.x, 3);
      console_puts(", ");
      console_float(best.y, 3);
      console_puts(", ");
      console_float(best.theta, 3);
      console_puts("), error ");
      console_float(err, 3);
      console_puts(" m, Neff ");
      console_float(tm.neff, 2);
      console_puts(", patches ");
      console_int(tm.patches_in_use);
      console_puts("\n");
    }
  }
  check(st == RBSLAM_OK, "every update accepted");
  check(err < 0.1f, "best pose within 0.1 m of the truth");
  /* The map around the room, one character per 4 x 4 cells: # occupied, . free, blank unknown. */
  (void)rbslam_grid_map_info_get(grid, &info);
  (void)rbslam_grid_world_to_cell(grid, -0.5f, -0.5f, &cx0, &cy0);
  st = rbslam_grid_copy_map_window(grid, -1, cx0, cy0, kMapW * 4, kMapH * 4, g_window,
                                   sizeof g_window);
  check(st == RBSLAM_OK, "map window copied");
  console_puts("  map ");
  console_int(info.width_cells);
  console_puts(" x ");
  console_int(info.height_cells);
  console_puts(" cells of ");
  console_float(info.resolution_m, 2);
  console_puts(" m; the room (8 m x 6.4 m from (-0.5, -0.5) m):\n");
  for (y = kMapH - 1; y >= 0; --y) {
    char row[kMapW + 4];
    int n = 0;
    row[n++] = ' ';
    row[n++] = ' ';
    for (x = 0; x < kMapW; ++x) {
      int occupied = 0, free_cells = 0, dx, dy;
      for (dy = 0; dy < 4; ++dy) {
        for (dx = 0; dx < 4; ++dx) {
          const int8_t v = g_window[(y * 4 + dy) * (kMapW * 4) + x * 4 + dx];
          occupied += v > 4;
          free_cells += v < 0;
        }
      }
      row[n++] = occupied > 0 ? '#' : (free_cells > 0 ? '.' : ' ');
    }
    row[n++] = '\n';
    row[n] = '\0';
    console_puts(row);
  }
  {
    int32_t wx = 0, wy = 0, c;
    float l = 0.0f, highest = -100.0f;
    (void)rbslam_grid_world_to_cell(grid, 5.02f, 1.6f, &wx, &wy);
    for (c = wx - 2; c <= wx + 1; ++c) { /* noisy hits land on either side of x = 5 m */
      if (rbslam_grid_cell(grid, c, wy, &l, NULL) == RBSLAM_OK && l > highest) highest = l;
    }
    check(highest > 0.4f, "the wall at x = 5 m is occupied in the best map");
  }
}

int main(void) {
  console_puts("rbslam C interface example\n");
  console_puts("storage [bytes]: pose search P64 ");
  console_int((long long)rbslam_pose_search_storage_size(RBSLAM_POSE_SEARCH_P64));
  console_puts(", grid SMALL ");
  console_int((long long)rbslam_grid_storage_size(RBSLAM_GRID_SMALL));
  console_puts("\n");
  pose_search_demo();
  grid_demo();
  console_puts(g_failures == 0 ? "all checks passed\n" : "some checks FAILED\n");
  return g_failures;
}
