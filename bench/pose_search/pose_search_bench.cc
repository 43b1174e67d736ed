// Speed/memory benchmark of PoseSearch (a plain chrono loop, figures printed, never a test).
// Usage: rbslam_bench_pose_search [trials = 20] [.su directory or -] [c2f cells] [c2f levels]
//                                 [refine_local_maxima [full_grid_local_maxima]] (PoseSearchConfig
//                                 defaults if absent); the last rows time each later choice
//                                 (full_grid_local_maxima, seed_threshold_scale, HighOutliers())
//                                 against the setting without it, interleaved
// (c2f cells / levels override CoarseToFineConfig's defaults for the "coarse-to-fine" rows;
// the "c2f Fast()" rows use CoarseToFineConfig::Fast()).
#include <dirent.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "cli/flags.h"
#include "mono/synthetic_scene.h"
#include "rbslam/base/static_vector.h"
#include "rbslam/mono/pose_search.h"
#include "rbslam/mono/ransac_eight_point.h"

namespace {

using rbslam::mono::MotionHypothesis;
using rbslam::mono::PoseSearch;

PoseSearch<64, 16> g_search;  // static storage: ~96 KB
rbslam::mono::RansacEightPoint g_ransac;
rbslam::mono::RansacSample g_samples[1000];  // RANSAC-8pt, 1000 samples (the paper's baseline)

double ThreadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return 1e3 * static_cast<double>(ts.tv_sec) + 1e-6 * static_cast<double>(ts.tv_nsec);
}

struct Stats {
  double cpu_ms = 0.0;     // thread CPU time (robust to other processes sharing the core)
  double worst_cpu_ms = 0.0;
  double total_ms = 0.0;
  double worst_ms = 0.0;
  int runs = 0;
  int found_step3 = 0;   // some candidate within 1 deg (paper's criterion)
  int found_best = 0;    // the best refined hypothesis within 1 deg
  std::uint32_t rotations = 0;      // rotations scored by the last successful search
  std::uint32_t max_rotations = 0;  // the most over the trials
};

rbslam::mono::CoarseToFineConfig g_c2f;
rbslam::mono::PoseSearchConfig g_config;

// mode 0: full grid, 1: coarse-to-fine (g_c2f), 2: Balanced(), 3: Fast(), 4: RANSAC-8pt.
void Run(float outliers, int mode, bool wide, int trials, Stats* st) {
  rbslam::Pcg32 rng(1234u);
  rbslam::test::SyntheticSceneConfig sc;
  if (wide) {  // wide parallax: depth 2-5 m, baseline 0.5-1 m
    sc.max_depth_m = 5.0f;
    sc.min_baseline_m = 0.5f;
    sc.max_baseline_m = 1.0f;
  }
  sc.num_points = 50;
  sc.noise_px = 0.5f;
  sc.outlier_fraction = outliers;
  const auto region = rbslam::mono::RotationSearchRegion::Identity();
  const rbslam::mono::PoseSearchConfig config = g_config;
  const rbslam::mono::CoarseToFineConfig c2f_config =
      mode == 2 ? rbslam::mono::CoarseToFineConfig::Balanced()
                : (mode == 3 ? rbslam::mono::CoarseToFineConfig::Fast() : g_c2f);
  const bool c2f = mode != 0;
  rbslam::StaticVector<MotionHypothesis, 16> out;
  for (int k = 0; k < trials; ++k) {
    rbslam::test::SyntheticScene scene;
    if (!rbslam::test::MakeSyntheticScene(sc, &rng, &scene)) continue;
    const double c0 = ThreadCpuMs();
    const auto t0 = std::chrono::steady_clock::now();
    rbslam::Status s;
    rbslam::So3f ransac_best;
    if (mode == 4) {
      rbslam::mono::RansacEightPointConfig rc;
      rc.num_samples = 1000;
      rc.inlier_threshold = 1.0f / sc.focal_px;  // 1 px Sampson threshold, as in rbslam_fig3
      const auto r = g_ransac.Estimate(scene.bearings1(), scene.bearings2(), rc,
                                       rbslam::Span<rbslam::mono::RansacSample>(g_samples, 1000));
      s = r.status();
      if (r.ok()) ransac_best = r.value().best.camera1_R_camera2;
    } else {
      s = c2f ? g_search.SearchCoarseToFine(scene.bearings1(), scene.bearings2(), region, config,
                                            c2f_config, &out)
              : g_search.Search(scene.bearings1(), scene.bearings2(), region, config, &out);
    }
    const auto t1 = std::chrono::steady_clock::now();
    const double cpu = ThreadCpuMs() - c0;
    st->cpu_ms += cpu;
    st->worst_cpu_ms = cpu > st->worst_cpu_ms ? cpu : st->worst_cpu_ms;
    const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    st->total_ms += ms;
    st->worst_ms = ms > st->worst_ms ? ms : st->worst_ms;
    ++st->runs;
    if (!s.ok()) continue;
    if (mode == 4) {  // RANSAC: "best ok" = the top-scored sample; no step 3
      if (rbslam::test::RotationWithin(ransac_best, scene.camera1_R_camera2)) ++st->found_best;
      continue;
    }
    st->rotations = g_search.rotations_scored();
    st->max_rotations = st->rotations > st->max_rotations ? st->rotations : st->max_rotations;
    for (const auto& c : g_search.candidates()) {
      if (rbslam::test::RotationWithin(c.camera1_R_camera2, scene.camera1_R_camera2)) {
        ++st->found_step3;
        break;
      }
    }
    if (out.size() > 0 &&
        rbslam::test::RotationWithin(out[0].camera1_R_camera2, scene.camera1_R_camera2)) {
      ++st->found_best;
    }
  }
}

// One search setting of an interleaved comparison: the full grid or coarse-to-fine search
// with these configurations.
struct Setting {
  const char* label;                    // printed name
  bool coarse_to_fine;                  // SearchCoarseToFine (true) or Search
  rbslam::mono::PoseSearchConfig config;
  rbslam::mono::CoarseToFineConfig c2f;  // used when coarse_to_fine
};

// Settings a (before) and b (after) on the same Fig. 3 scenes (σ 0.5 px), interleaved trial by
// trial with the order alternating, so that a loaded machine slows both alike: mean CPU ms of
// each, the share with the best hypothesis within 1°, and the time ratio b / a.
void InterleavedRow(const char* what, const Setting& a, const Setting& b, float outliers,
                    int trials) {
  rbslam::Pcg32 rng(4321u);
  rbslam::test::SyntheticSceneConfig sc;
  sc.num_points = 50;
  sc.noise_px = 0.5f;
  sc.outlier_fraction = outliers;
  const auto region = rbslam::mono::RotationSearchRegion::Identity();
  const Setting* settings[2] = {&a, &b};
  double ms[2] = {0.0, 0.0};
  int ok[2] = {0, 0};
  int runs = 0;
  rbslam::StaticVector<MotionHypothesis, 16> out;
  for (int k = 0; k < trials; ++k) {
    rbslam::test::SyntheticScene scene;
    if (!rbslam::test::MakeSyntheticScene(sc, &rng, &scene)) continue;
    ++runs;
    for (int j = 0; j < 2; ++j) {
      const int c = (k + j) % 2;
      const Setting& st = *settings[c];
      const double c0 = ThreadCpuMs();
      const rbslam::Status s =
          st.coarse_to_fine
              ? g_search.SearchCoarseToFine(scene.bearings1(), scene.bearings2(), region,
                                            st.config, st.c2f, &out)
              : g_search.Search(scene.bearings1(), scene.bearings2(), region, st.config, &out);
      ms[c] += ThreadCpuMs() - c0;
      if (s.ok() && out.size() > 0 &&
          rbslam::test::RotationWithin(out[0].camera1_R_camera2, scene.camera1_R_camera2)) {
        ++ok[c];
      }
    }
  }
  if (runs == 0) return;
  std::printf("%s, %2.0f%% outliers: %s %.3f ms (best ok %.0f%%); %s %.3f ms (best ok %.0f%%), "
              "ratio %.3f\n",
              what, 100.0f * outliers, a.label, ms[0] / runs, 100.0 * ok[0] / runs, b.label,
              ms[1] / runs, 100.0 * ok[1] / runs, ms[1] / ms[0]);
}

// `base` with PoseSearchConfig::seed_threshold_scale = k (0 or 4), labelled so.
Setting WithSeedScale(const Setting& base, int k) {
  Setting s = base;
  s.label = k == 0 ? "seed_threshold_scale 0" : "seed_threshold_scale 4";
  s.config.seed_threshold_scale = static_cast<std::uint8_t>(k);
  return s;
}

// The interleaved rows: each of the library's later choices against the setting without it,
// on top of the given settings (g_config, g_c2f).
void InterleavedRows(const float* rates, std::size_t n_rates, int trials) {
  char maxima_label[48];
  std::snprintf(maxima_label, sizeof(maxima_label), "%d local maxima",
                g_config.refine_local_maxima > 0
                    ? std::max<int>(g_config.refine_local_maxima, g_config.full_grid_local_maxima)
                    : 0);
  Setting full{maxima_label, false, g_config, g_c2f};
  Setting full_24 = full;
  full_24.label = "refine_local_maxima only";
  full_24.config.full_grid_local_maxima = 0;
  const Setting full_peak = WithSeedScale(full, 0);
  const Setting full_near = WithSeedScale(full, 4);
  Setting c2f{"given c2f", true, g_config, g_c2f};
  const Setting c2f_peak = WithSeedScale(c2f, 0);
  const Setting c2f_near = WithSeedScale(c2f, 4);
  Setting high = c2f;
  high.label = "HighOutliers()";
  high.c2f = rbslam::mono::CoarseToFineConfig::HighOutliers();
  std::printf("interleaved (Fig. 3 scene, same scenes, alternating order; seed_threshold_scale "
              "%d, full_grid_local_maxima %d):\n",
              g_config.seed_threshold_scale, g_config.full_grid_local_maxima);
  for (std::size_t r = 0; r < n_rates; ++r) InterleavedRow("full grid", full_24, full, rates[r], trials);
  for (std::size_t r = 0; r < n_rates; ++r) {
    InterleavedRow("full grid", full_peak, full_near, rates[r], trials);
  }
  for (std::size_t r = 0; r < n_rates; ++r) InterleavedRow("c2f", c2f_peak, c2f_near, rates[r], trials);
  for (std::size_t r = 0; r < n_rates; ++r) InterleavedRow("c2f", c2f, high, rates[r], trials);
}

// Largest frame in the .su files of a directory (GCC -fstack-usage: "file:line:col:fn N static").
bool IsPoseSearchFile(const char* name) {
  const char* mine[] = {"cheirality", "epipolar_error", "hypothesis_refinement",
                        "pose_search_core", "rotation_grid", "translation_votes"};
  for (const char* m : mine) {
    if (std::strncmp(name, m, std::strlen(m)) == 0 && name[std::strlen(m)] == '.') return true;
  }
  return false;
}

void LargestFrame(const char* dir, bool pose_search_only) {
  DIR* d = opendir(dir);
  if (d == nullptr) {
    std::printf("stack: cannot open %s\n", dir);
    return;
  }
  long best = 0;
  char best_fn[1024] = "";
  while (dirent* e = readdir(d)) {
    const std::size_t len = std::strlen(e->d_name);
    if (len < 3 || std::strcmp(e->d_name + len - 3, ".su") != 0) continue;
    if (pose_search_only && !IsPoseSearchFile(e->d_name)) continue;
    char path[1024];
    std::snprintf(path, sizeof(path), "%s/%s", dir, e->d_name);
    FILE* f = std::fopen(path, "r");
    if (f == nullptr) continue;
    char line[1024];
    while (std::fgets(line, sizeof(line), f) != nullptr) {
      char* tab = std::strchr(line, '\t');
      if (tab == nullptr) continue;
      const long bytes = std::strtol(tab + 1, nullptr, 10);
      if (bytes > best) {
        best = bytes;
        *tab = '\0';
        std::snprintf(best_fn, sizeof(best_fn), "%s", line);
      }
    }
    std::fclose(f);
  }
  closedir(d);
  std::printf("largest stack frame, %s: %ld bytes (%s)\n",
              pose_search_only ? "pose-search files" : "whole mono module", best, best_fn);
}

// The vote kernel alone on 50 random normals (a mix of one shared peak and noise), side 45:
// pass 1 portable vs the dispatched version in the same run (a ratio), and VotePairs whole.
void KernelRow() {
  using rbslam::mono::kVotePad;
  constexpr int kN = 50;
  constexpr int kPairs = kN * (kN - 1) / 2;
  static float x[64 + kVotePad], y[64 + kVotePad], z[64 + kVotePad], sq[64 + kVotePad];
  static std::int32_t zero[64 + kVotePad];
  static std::uint16_t bins[kPairs + kVotePad];
  static rbslam::mono::TranslationVotes votes;
  if (!votes.ConfigureSide(45).ok()) return;
  rbslam::Pcg32 rng(5u);
  const rbslam::Vec3f t = rbslam::test::RandomUnitVector(&rng);
  for (int i = 0; i < 64 + kVotePad; ++i) zero[i] = i < kN ? 0 : 1;
  for (int i = 0; i < kN; ++i) {
    rbslam::Vec3f v = rbslam::test::RandomUnitVector(&rng);
    if (i % 2 == 0) v = t.cross(v);
    x[i] = v.x();
    y[i] = v.y();
    z[i] = v.z();
    sq[i] = v.squaredNorm();
  }
  const rbslam::mono::NormalSet set{x, y, z, sq, zero, kN, 0.0027f};
  constexpr int kReps = 20000;
  double ns[3];
  std::uint32_t sink = 0;
  for (int which = 0; which < 3; ++which) {
    const double c0 = ThreadCpuMs();
    for (int r = 0; r < kReps; ++r) {
      if (which == 0) {
        sink += static_cast<std::uint32_t>(rbslam::mono::internal::PairBinsPortable(set, 45, bins));
      } else if (which == 1) {
        sink += static_cast<std::uint32_t>(rbslam::mono::internal::PairBinsDispatched(set, 45, bins));
      } else {
        sink += votes.VotePairs(set, bins).count;
      }
      sink += bins[r % kPairs];
    }
    ns[which] = 1e6 * (ThreadCpuMs() - c0) / (static_cast<double>(kReps) * kPairs);
  }
  std::printf("vote kernel (N = 50, %d pairs, side 45): pass 1 portable %.3f ns/pair, "
              "dispatched [%s] %.3f ns/pair (x%.2f); VotePairs %.3f ns/pair = %.2f us/rotation "
              "(sink %u)\n",
              kPairs, ns[0], rbslam::mono::internal::PairBinsIsa(), ns[1], ns[0] / ns[1], ns[2],
              1e-3 * ns[2] * kPairs, sink % 10u);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args;
  rbslam::cli::Flags flags("rbslam_bench_pose_search", "[TRIALS [SU_DIR|- [CELLS [LEVELS [MAXIMA [FULL_MAXIMA]]]]]]",
                           "PoseSearch speed and memory (figures printed).");
  flags.Positional("TRIALS ...", &args, 0, 6,
                   "trials [1, 100000] (20); the mono .su folder or - (the build's); c2f cells per "
                   "level, c2f levels, refine_local_maxima, full_grid_local_maxima [0, 255] each");
  bool interleaved_only = false;
  flags.Switch("--interleaved-only", &interleaved_only,
               "only the interleaved rows (earlier defaults against the given settings)");
  flags.ExitCodes({{rbslam::cli::kExitOk, nullptr}, {rbslam::cli::kExitUsage, nullptr}});
  if (int rc = 0; !flags.Parse(argc, argv, &rc)) return rc;
  int trials = 20;
  const char* names[6] = {"TRIALS", "SU_DIR", "CELLS", "LEVELS", "MAXIMA", "FULL_MAXIMA"};
  int values[6] = {20, 0, g_c2f.cells_per_level, g_c2f.levels, g_config.refine_local_maxima,
                   g_config.full_grid_local_maxima};
  for (std::size_t k = 0; k < args.size(); ++k) {
    if (k == 1) continue;
    const std::string e = rbslam::cli::ParseValue(args[k].c_str(), k == 0 ? 1 : 0,
                                                  k == 0 ? 100000 : 255, &values[k]);
    if (!e.empty()) return flags.UsageError("%s %s", names[k], e.c_str());
  }
  trials = values[0];
  const char* su_dir = args.size() > 1 && args[1] != "-" ? args[1].c_str() : RBSLAM_MONO_SU_DIR;
  g_c2f.cells_per_level = static_cast<std::uint8_t>(values[2]);
  g_c2f.levels = static_cast<std::uint8_t>(values[3]);
  g_config.refine_local_maxima = static_cast<std::uint8_t>(values[4]);
  g_config.full_grid_local_maxima = static_cast<std::uint8_t>(values[5]);
  std::printf("PoseSearchConfig::refine_local_maxima = %d, full_grid_local_maxima = %d\n",
              g_config.refine_local_maxima, g_config.full_grid_local_maxima);
  std::printf("coarse-to-fine: %d levels, %d cells per level (Fast(): %d levels, %d cells)\n",
              g_c2f.levels, g_c2f.cells_per_level, rbslam::mono::CoarseToFineConfig::Fast().levels,
              rbslam::mono::CoarseToFineConfig::Fast().cells_per_level);
  std::printf("PoseSearch benchmark: N = 50, sigma = 0.5 px, grid +-10 deg at 1 deg, %d trials\n",
              trials);
  std::printf("(cpu = thread CPU time, wall = steady clock; step3/best ok = rotation within 1 deg)\n");
  std::printf("%-16s %8s %9s %9s %9s %9s %10s %9s %9s\n", "mode", "outliers", "cpu ms", "worst",
              "wall ms", "worst", "max rot.", "step3 ok", "best ok");
  const float rates[] = {0.1f, 0.5f, 0.7f};
  for (int scene = 0; scene < (interleaved_only ? 0 : 2); ++scene) {
  std::printf("scene: %s\n", scene == 0 ? "synthetic_scene.h defaults (depth 2-10 m, baseline 0.1-0.5 m)"
                                         : "wide parallax (depth 2-5 m, baseline 0.5-1 m)");
  const char* const names[] = {"full grid", "coarse-to-fine", "c2f Balanced()", "c2f Fast()",
                               "RANSAC-8pt 1000"};
  for (int mode = 0; mode < 5; ++mode) {
    for (float r : rates) {
      Stats st;
      Run(r, mode, scene == 1, trials, &st);
      if (mode == 4) {  // no rotation grid, no step 3
        std::printf("%-16s %7.0f%% %9.3f %9.3f %9.3f %9.3f %10s %9s %8.0f%%\n", names[mode],
                    100.0f * r, st.cpu_ms / st.runs, st.worst_cpu_ms, st.total_ms / st.runs,
                    st.worst_ms, "-", "-", 100.0 * st.found_best / st.runs);
        continue;
      }
      std::printf("%-16s %7.0f%% %9.3f %9.3f %9.3f %9.3f %10u %8.0f%% %8.0f%%\n",
                  names[mode], 100.0f * r,
                  st.cpu_ms / st.runs, st.worst_cpu_ms, st.total_ms / st.runs, st.worst_ms,
                  st.max_rotations,
                  100.0 * st.found_step3 / st.runs, 100.0 * st.found_best / st.runs);
    }
  }
  }
  InterleavedRows(rates, sizeof(rates) / sizeof(rates[0]), trials);
  KernelRow();
  std::printf("sizeof(PoseSearch<64,16>) = %zu bytes\n", sizeof(PoseSearch<64, 16>));
  std::printf("sizeof(PoseSearchCore)    = %zu bytes\n", sizeof(rbslam::mono::PoseSearchCore));
  std::printf("sizeof(TranslationVotes)  = %zu bytes\n", sizeof(rbslam::mono::TranslationVotes));
  std::printf("sizeof(MotionHypothesis)  = %zu bytes\n", sizeof(MotionHypothesis));
  LargestFrame(su_dir, true);
  LargestFrame(su_dir, false);
  return 0;
}
