// rbslam_fig3: reproduces Fig. 3 of Tomono (ICRA 2007) — success rate of two-view rotation
// estimation against the outlier rate, for the exhaustive pose-space search (voting) and the
// RANSAC eight-point baseline (plus OpenCV's 5-point RANSAC when built with OpenCV).
//
// Setup (tests/mono/synthetic_scene.h): 50 points, 320x240 camera with f = 300 px, depths
// 2-10 m, baseline 0.1-0.5 m in a random direction, roll/pitch/yaw uniform in +-8 deg, pixel
// noise sigma in {0, 0.5} px on both images, outliers = random pixels in image 2 at 10%..70%.
// Success: |d roll|, |d pitch|, |d yaw| all <= 1 deg.
//
// Usage: rbslam_fig3 [flags] (every flag, its range and default: --help).
// Writes DIR/fig3.csv, DIR/fig3_timing.csv and DIR/fig3.svg and prints the table and the mean
// time per trial; --parallax-study instead runs the baseline sweep and writes DIR/parallax.csv.
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "cli/flags.h"
#include "fig3_study.h"
#include "mono/synthetic_scene.h"
#include "rbslam/base/static_vector.h"
#include "rbslam/mono/pose_search.h"
#include "rbslam/mono/ransac_eight_point.h"

#if RBSLAM_HAVE_OPENCV
#include "opencv_five_point.h"
#endif

namespace {

using rbslam::So3f;
using rbslam::Vec3f;
using rbslam::mono::MotionHypothesis;
using rbslam::mono::PoseSearch;
using rbslam::mono::RansacEightPoint;
using rbslam::mono::RansacEightPointConfig;
using rbslam::mono::RansacSample;
using rbslam::mono::RotationCandidate;
using rbslam::mono::RotationSearchRegion;
using rbslam::test::SyntheticScene;
using rbslam::test::SyntheticSceneConfig;

enum Method : int {
  kVoteStep3 = 0,   // any step-3 candidate of the full grid (the paper's criterion)
  kVoteBest,        // the top refined hypothesis of the full grid
  kVoteAnyRefined,  // any refined hypothesis of the full grid
  kC2fStep3,        // any step-3 candidate of the coarse-to-fine search
  kC2fBest,         // the top refined hypothesis of the coarse-to-fine search
  kRansacBest,      // the top-scored RANSAC-8pt sample
  kRansacAll,       // any of the RANSAC-8pt samples
  kOpenCv,          // cv::findEssentialMat (5-point RANSAC) + cv::recoverPose
  kOpenCvMagsac,    // the same with cv::USAC_MAGSAC (MAGSAC++)
  kNumMethods
};
const char* const kMethodNames[kNumMethods] = {
    "voting step3 (any)", "voting best refined", "voting any refined", "c2f step3 (any)",
    "c2f best refined",   "RANSAC-8pt best",     "RANSAC-8pt all",     "OpenCV 5pt",
    "OpenCV MAGSAC"};
const char* const kMethodKeys[kNumMethods] = {"vote_step3", "vote_best",   "vote_any_refined",
                                              "c2f_step3",  "c2f_best",    "ransac_best",
                                              "ransac_all", "opencv_5pt", "opencv_magsac"};
const char* const kMethodColors[kNumMethods] = {"#d62728", "#ff7f0e", "#e377c2", "#9467bd",
                                                "#8c564b", "#1f77b4", "#17becf", "#2ca02c",
                                                "#7f7f7f"};
const char* const kMethodDash[kNumMethods] = {"", "6,3", "2,3", "", "6,3", "", "2,3", "", "6,3"};

// Timed components (one call may feed two methods).
enum Timer : int { kTimeVote = 0, kTimeC2f, kTimeRansac, kTimeOpenCv, kTimeMagsac, kNumTimers };
const char* const kTimerNames[kNumTimers] = {"voting full grid (Search)",
                                             "voting coarse-to-fine", "RANSAC-8pt",
                                             "OpenCV 5pt + recoverPose", "OpenCV MAGSAC + recoverPose"};

const float kSigmas[] = {0.0f, 0.5f};
constexpr int kNumSigmas = 2;
constexpr int kNumRates = 7;  // 10% .. 70%
int g_rates = kNumRates;     // rates actually run (--rates)

struct Cell {
  int trials = 0;
  int success[kNumMethods] = {};
  double seconds[kNumTimers] = {};
  int timed[kNumTimers] = {};
  long candidates_full = 0;  // step-3 candidates summed over trials
  long candidates_c2f = 0;
  int search_failed = 0;  // searches that returned an error (counted as failures)
  int c2f_failed = 0;     // the same for the coarse-to-fine search
  double parallax_deg = 0.0;  // median inlier parallax of the scene, summed over trials
};

struct Options {
  int trials = 200;
  std::string out_dir = "fig3_out";
  std::uint64_t seed = 2007;
  std::uint32_t ransac_samples = 1000;
  float ransac_threshold_px = 1.0f;
  float tolerance_deg = 1.0f;
  bool opencv = true;
  bool full = true;    // run the full-grid search (--no-full skips it)
  bool ransac = true;  // run RANSAC (--no-ransac skips it)
  bool parallax_study = false;  // --parallax-study: the baseline sweep instead of Fig. 3
  bool study = false;  // --study: the high-outlier diagnostics instead of Fig. 3
  bool quant_study = false;  // --quant-study: the grid quantisation diagnostics instead
  rbslam::mono::CoarseToFineConfig c2f;  // --c2f-* flags
  rbslam::mono::PoseSearchConfig search;  // --min-inliers, --h1
  int rates = 7;  // outlier rates 10%, 20%, ... (first `rates` of the 7)
  int from_rate = 1;  // skip the rates below 10·from_rate % (same seeds for the others)
  SyntheticSceneConfig scene;  // depth, baseline, angle range (the defaults are the setup above)
};

/// A uint8 field of the search configurations as an int flag within [lo, hi].
rbslam::cli::Flags::Apply U8(std::uint8_t* dst, int lo, int hi) {
  return [=](const char* const* v) {
    int x = 0;
    std::string e = rbslam::cli::ParseValue(v[0], lo, hi, &x);
    if (e.empty()) *dst = static_cast<std::uint8_t>(x);
    return e;
  };
}

/// "--depth MIN MAX": 0 < MIN <= MAX, each within [lo, hi] m.
rbslam::cli::Flags::Apply MinMax(float* dst_lo, float* dst_hi, float lo, float hi) {
  return [=](const char* const* v) -> std::string {
    float a = 0.0f, b = 0.0f;
    std::string e = rbslam::cli::ParseValue(v[0], lo, hi, "m", &a);
    if (e.empty()) e = rbslam::cli::ParseValue(v[1], lo, hi, "m", &b);
    if (!e.empty()) return e;
    if (b < a) return std::string(v[0]) + " " + v[1] + ": needs MIN <= MAX";
    *dst_lo = a;
    *dst_hi = b;
    return "";
  };
}

/// Returns -1 to go on, else the exit code (0 after --help).
int ParseOptions(int argc, char** argv, Options* o) {
  namespace cli = rbslam::cli;
  cli::Flags f("rbslam_fig3", "[flags]",
               "Tomono ICRA 2007 Fig. 3: success rate of two-view rotation estimation against\n"
               "the outlier rate, pose-space search (full grid, coarse-to-fine) and RANSAC.");
  int ransac_samples = static_cast<int>(o->ransac_samples);
  int points = static_cast<int>(o->scene.num_points);
  int min_inliers = o->search.min_inliers;
  bool c2f_fast = false, no_opencv = false, no_full = false, no_ransac = false;
  f.Int("--trials", &o->trials, 1, 1000000, "trials per cell");
  f.Text("--out", &o->out_dir, "DIR", "output folder (created)");
  f.Uint64("--seed", &o->seed, "first seed");
  f.Int("--ransac-samples", &ransac_samples, 1, static_cast<int>(RansacEightPoint::kMaxSamples),
        "RANSAC-8pt samples");
  f.Float("--ransac-threshold-px", &o->ransac_threshold_px, 1e-3f, 100.0f, "px",
          "RANSAC Sampson threshold");
  f.Float("--tolerance-deg", &o->tolerance_deg, 1e-3f, 90.0f, "deg", "success: every angle within");
  f.Int("--rates", &o->rates, 1, kNumRates, "only the first K outlier rates (10..10K %)");
  f.Int("--from-rate", &o->from_rate, 1, kNumRates,
        "skip the outlier rates below 10K % (their columns read 0; the seeds of the others stay)");
  f.Custom("--depth", 2, "MIN MAX", "2 10", "scene depth [1e-3, 1e4] m",
           MinMax(&o->scene.min_depth_m, &o->scene.max_depth_m, 1e-3f, 1e4f));
  f.Custom("--baseline", 2, "MIN MAX", "0.1 0.5", "baseline [1e-4, 1e3] m",
           MinMax(&o->scene.min_baseline_m, &o->scene.max_baseline_m, 1e-4f, 1e3f));
  f.Float("--max-angle-deg", &o->scene.max_angle_deg, 0.0f, 10.0f, "deg",
          "roll/pitch/yaw uniform in +-A");
  f.Int("--points", &points, 5, 64, "points per scene");
  f.Switch("--no-opencv", &no_opencv, "skip OpenCV's 5-point RANSAC and MAGSAC");
  f.Switch("--no-full", &no_full, "skip the full-grid search");
  f.Switch("--no-ransac", &no_ransac, "skip RANSAC-8pt");
  f.Switch("--parallax-study", &o->parallax_study,
           "instead of Fig. 3: sigma 0.5 px, 30 % and 50 % outliers at baselines 0.1-0.5, "
           "0.3-0.7, 0.5-1.0 m; writes DIR/parallax.csv");
  f.Switch("--study", &o->study, "instead of Fig. 3: the high-outlier diagnostics");
  f.Switch("--quant-study", &o->quant_study,
           "instead of Fig. 3: the vote at the exact truth against its nearest 1 and 0.5 deg cells");
  f.Switch("--c2f-fast", &c2f_fast, "CoarseToFineConfig::Fast() (other --c2f-* apply on top)");
  f.Switch("--c2f-no-nms", &o->c2f.coarse_nms, "coarse level without non-maximum suppression", false);
  f.Switch("--c2f-nms", &o->c2f.coarse_nms, "coarse level with non-maximum suppression");
  f.Int("--min-inliers", &min_inliers, 1, 50, "PoseSearchConfig::min_inliers");
  f.Custom("--refine-maxima", 1, "K", "", "PoseSearchConfig::refine_local_maxima [0, 255]",
           U8(&o->search.refine_local_maxima, 0, 255));
  f.Custom("--full-maxima", 1, "K", "", "PoseSearchConfig::full_grid_local_maxima [0, 255]",
           U8(&o->search.full_grid_local_maxima, 0, 255));
  f.Custom("--seed-scale", 1, "K", "",
           "PoseSearchConfig::seed_threshold_scale [0, 255] (0: refine from the peak bin's points)",
           U8(&o->search.seed_threshold_scale, 0, 255));
  f.Float("--h1", &o->search.h1, 1e-3f, 0.999f, "", "step-3 threshold");
  const std::pair<const char*, std::uint8_t*> c2f_ints[] = {
      {"--c2f-levels", &o->c2f.levels}, {"--c2f-cells", &o->c2f.cells_per_level},
      {"--c2f-last-cells", &o->c2f.last_level_cells}, {"--c2f-half-cells", &o->c2f.half_step_cells},
      {"--c2f-points", &o->c2f.coarse_points}, {"--c2f-refined-blocks", &o->c2f.refined_blocks},
      {"--c2f-lattice-maxima", &o->c2f.lattice_maxima}};
  for (const auto& c : c2f_ints) {
    f.Custom(c.first, 1, "N", "", "CoarseToFineConfig field [0, 255]", U8(c.second, 0, 255));
  }
  f.Float("--c2f-bin-scale", &o->c2f.coarse_bin_scale, 1e-3f, 100.0f, "", "CoarseToFineConfig");
  f.Float("--c2f-zp-scale", &o->c2f.coarse_zero_parallax_scale, 0.0f, 100.0f, "", "CoarseToFineConfig");
  f.Float("--c2f-h1", &o->c2f.final_h1, 1e-3f, 1.0f, "", "CoarseToFineConfig");
  f.Section("outputs", "  DIR/fig3.csv, DIR/fig3_timing.csv, DIR/fig3.svg (or DIR/parallax.csv); the table on stdout");
  f.ExitCodes({{cli::kExitOk, nullptr}, {cli::kExitUsage, nullptr},
               {cli::kExitIo, "an output not written"}});
  if (int rc = 0; !f.Parse(argc, argv, &rc)) return rc;
  if (c2f_fast) {
    // Fast() first, then the explicit --c2f-* values given with it.
    const Options given = *o;
    o->c2f = rbslam::mono::CoarseToFineConfig::Fast();
    if (f.Given("--c2f-no-nms") || f.Given("--c2f-nms")) o->c2f.coarse_nms = given.c2f.coarse_nms;
    auto keep = [&](const char* name, auto member) {
      if (f.Given(name)) o->c2f.*member = given.c2f.*member;
    };
    keep("--c2f-levels", &rbslam::mono::CoarseToFineConfig::levels);
    keep("--c2f-cells", &rbslam::mono::CoarseToFineConfig::cells_per_level);
    keep("--c2f-last-cells", &rbslam::mono::CoarseToFineConfig::last_level_cells);
    keep("--c2f-half-cells", &rbslam::mono::CoarseToFineConfig::half_step_cells);
    keep("--c2f-points", &rbslam::mono::CoarseToFineConfig::coarse_points);
    keep("--c2f-refined-blocks", &rbslam::mono::CoarseToFineConfig::refined_blocks);
    keep("--c2f-lattice-maxima", &rbslam::mono::CoarseToFineConfig::lattice_maxima);
    keep("--c2f-bin-scale", &rbslam::mono::CoarseToFineConfig::coarse_bin_scale);
    keep("--c2f-zp-scale", &rbslam::mono::CoarseToFineConfig::coarse_zero_parallax_scale);
    keep("--c2f-h1", &rbslam::mono::CoarseToFineConfig::final_h1);
  }
  o->ransac_samples = static_cast<std::uint32_t>(ransac_samples);
  o->scene.num_points = static_cast<std::size_t>(points);
  o->search.min_inliers = static_cast<std::uint8_t>(min_inliers);
  o->opencv = !no_opencv;
  o->full = !no_full;
  o->ransac = !no_ransac;
  return -1;
}

// Timing uses this thread's CPU time (CLOCK_THREAD_CPUTIME_ID), so other processes on a
// shared machine do not inflate it.
struct CpuClock {
  using time_point = double;
  static double now() {
    timespec ts{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  }
};
double Seconds(double a, double b) { return b - a; }

bool AnyCandidateWithin(rbslam::Span<const RotationCandidate> candidates, const So3f& truth,
                        float tol) {
  for (const RotationCandidate& c : candidates) {
    if (rbslam::test::RotationWithin(c.camera1_R_camera2, truth, tol)) return true;
  }
  return false;
}

// Large objects live in static storage.
SyntheticScene g_scene;
PoseSearch<64, 16> g_search;
rbslam::StaticVector<MotionHypothesis, 16> g_hypotheses;
RansacEightPoint g_ransac;
std::vector<RansacSample> g_samples;

void RunTrial(const Options& o, const SyntheticSceneConfig& scene_config, std::uint64_t seed,
              bool use_opencv, Cell* cell) {
  rbslam::Pcg32 rng(seed);
  if (!rbslam::test::MakeSyntheticScene(scene_config, &rng, &g_scene)) {
    std::fprintf(stderr, "rbslam_fig3: could not build scene (seed %llu)\n",
                 static_cast<unsigned long long>(seed));
    std::exit(2);
  }
  const So3f& truth = g_scene.camera1_R_camera2;
  {
    // Median parallax (angle between q1 and R q2) of the true inliers.
    float angles[SyntheticScene::kCapacity];
    std::size_t n = 0;
    const rbslam::Mat3f R = truth.matrix();
    for (std::size_t i = 0; i < g_scene.size; ++i) {
      if (!g_scene.inlier[i]) continue;
      const Vec3f rq2 = R * g_scene.q2[i];
      angles[n++] = std::atan2(g_scene.q1[i].cross(rq2).norm(), g_scene.q1[i].dot(rq2));
    }
    if (n > 0) {
      std::nth_element(angles, angles + n / 2, angles + n);
      cell->parallax_deg += static_cast<double>(rbslam::test::SceneRadToDeg(angles[n / 2]));
    }
  }
  const float tol = o.tolerance_deg;
  const auto q1 = g_scene.bearings1();
  const auto q2 = g_scene.bearings2();
  const RotationSearchRegion region = RotationSearchRegion::Identity(10.0f, 1.0f);
  const rbslam::mono::PoseSearchConfig& config = o.search;
  ++cell->trials;

  // Voting, full grid.
  auto t0 = CpuClock::now();
  rbslam::Status s = o.full ? g_search.Search(q1, q2, region, config, &g_hypotheses)
                            : rbslam::Status::NotFound();
  auto t1 = CpuClock::now();
  cell->seconds[kTimeVote] += Seconds(t0, t1);
  ++cell->timed[kTimeVote];
  if (s.ok()) {
    cell->candidates_full += static_cast<long>(g_search.candidates().size());
    if (AnyCandidateWithin(g_search.candidates(), truth, tol)) ++cell->success[kVoteStep3];
    if (!g_hypotheses.empty() &&
        rbslam::test::RotationWithin(g_hypotheses[0].camera1_R_camera2, truth, tol)) {
      ++cell->success[kVoteBest];
    }
    for (std::size_t k = 0; k < g_hypotheses.size(); ++k) {
      if (rbslam::test::RotationWithin(g_hypotheses[k].camera1_R_camera2, truth, tol)) {
        ++cell->success[kVoteAnyRefined];
        break;
      }
    }
  } else {
    ++cell->search_failed;
  }

  // Voting, coarse-to-fine.
  const rbslam::mono::CoarseToFineConfig c2f = o.c2f;
  t0 = CpuClock::now();
  s = g_search.SearchCoarseToFine(q1, q2, region, config, c2f, &g_hypotheses);
  t1 = CpuClock::now();
  cell->seconds[kTimeC2f] += Seconds(t0, t1);
  ++cell->timed[kTimeC2f];
  if (s.ok()) {
    cell->candidates_c2f += static_cast<long>(g_search.candidates().size());
    if (AnyCandidateWithin(g_search.candidates(), truth, tol)) ++cell->success[kC2fStep3];
    if (!g_hypotheses.empty() &&
        rbslam::test::RotationWithin(g_hypotheses[0].camera1_R_camera2, truth, tol)) {
      ++cell->success[kC2fBest];
    }
  } else {
    ++cell->c2f_failed;
  }

  // RANSAC + normalised 8-point.
  if (!o.ransac) return;
  RansacEightPointConfig rc;
  rc.num_samples = o.ransac_samples;
  rc.inlier_threshold = o.ransac_threshold_px / scene_config.focal_px;
  g_ransac.Reseed(seed ^ 0x9e3779b97f4a7c15ULL);
  t0 = CpuClock::now();
  const auto r = g_ransac.Estimate(q1, q2, rc,
                                   rbslam::Span<RansacSample>(g_samples.data(), rc.num_samples));
  t1 = CpuClock::now();
  cell->seconds[kTimeRansac] += Seconds(t0, t1);
  ++cell->timed[kTimeRansac];
  if (r.ok()) {
    if (rbslam::test::RotationWithin(r.value().best.camera1_R_camera2, truth, tol)) {
      ++cell->success[kRansacBest];
    }
    for (std::uint32_t k = 0; k < rc.num_samples; ++k) {
      const RansacSample& sample = g_samples[k];
      if (sample.valid && rbslam::test::RotationWithin(sample.pose.camera1_R_camera2, truth, tol)) {
        ++cell->success[kRansacAll];
        break;
      }
    }
  }

#if RBSLAM_HAVE_OPENCV
  if (use_opencv) {
    const rbslam::PinholeCamera<float> camera = rbslam::test::SceneCamera(scene_config);
    So3f rotation;
    Vec3f translation;
    rbslam::examples::FivePointOptions five;
    five.probability = 0.999;
    five.threshold_px = 1.0;
    t0 = CpuClock::now();
    const bool ok = rbslam::examples::OpenCvFivePoint(
        g_scene.pixel1.data(), g_scene.pixel2.data(), g_scene.size, camera.fx(), camera.fy(),
        camera.cx(), camera.cy(), five, &rotation, &translation);
    t1 = CpuClock::now();
    cell->seconds[kTimeOpenCv] += Seconds(t0, t1);
    ++cell->timed[kTimeOpenCv];
    if (ok && rbslam::test::RotationWithin(rotation, truth, tol)) ++cell->success[kOpenCv];
    if (rbslam::examples::OpenCvHasMagsac()) {
      five.magsac = true;
      t0 = CpuClock::now();
      const bool ok_magsac = rbslam::examples::OpenCvFivePoint(
          g_scene.pixel1.data(), g_scene.pixel2.data(), g_scene.size, camera.fx(), camera.fy(),
          camera.cx(), camera.cy(), five, &rotation, &translation);
      t1 = CpuClock::now();
      cell->seconds[kTimeMagsac] += Seconds(t0, t1);
      ++cell->timed[kTimeMagsac];
      if (ok_magsac && rbslam::test::RotationWithin(rotation, truth, tol)) {
        ++cell->success[kOpenCvMagsac];
      }
    }
  }
#else
  (void)use_opencv;
#endif
}

double Rate(const Cell& c, int m) {
  return c.trials > 0 ? 100.0 * c.success[m] / c.trials : 0.0;
}

bool WriteSvg(const std::string& path, const Cell cells[kNumSigmas][kNumRates], bool opencv,
              int trials) {
  std::ofstream f(path);
  const int panel_w = 430;
  const int panel_h = 330;
  const int margin_l = 60;
  const int margin_t = 40;
  const int plot_w = 330;
  const int plot_h = 250;
  const int legend_h = 90;
  const int width = 2 * panel_w + 20;
  const int height = panel_h + legend_h;
  f << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n";
  f << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int si = 0; si < kNumSigmas; ++si) {
    const int ox = si * (panel_w + 20) + margin_l;
    const int oy = margin_t;
    auto x_of = [&](double rate) { return ox + (rate - 10.0) / 60.0 * plot_w; };
    auto y_of = [&](double pct) { return oy + plot_h - pct / 100.0 * plot_h; };
    char title[96];
    std::snprintf(title, sizeof(title), "noise sigma = %.1f px (%d trials per point)",
                  static_cast<double>(kSigmas[si]), trials);
    f << "<text x=\"" << ox + plot_w / 2 << "\" y=\"" << oy - 15
      << "\" text-anchor=\"middle\" font-size=\"14\">" << title << "</text>\n";
    // Grid and axes.
    for (int p = 0; p <= 100; p += 20) {
      f << "<line x1=\"" << ox << "\" y1=\"" << y_of(p) << "\" x2=\"" << ox + plot_w
        << "\" y2=\"" << y_of(p) << "\" stroke=\"#ddd\"/>\n";
      f << "<text x=\"" << ox - 8 << "\" y=\"" << y_of(p) + 4 << "\" text-anchor=\"end\">" << p
        << "</text>\n";
    }
    for (int k = 0; k < g_rates; ++k) {
      const int rate = 10 * (k + 1);
      f << "<line x1=\"" << x_of(rate) << "\" y1=\"" << oy << "\" x2=\"" << x_of(rate)
        << "\" y2=\"" << oy + plot_h << "\" stroke=\"#eee\"/>\n";
      f << "<text x=\"" << x_of(rate) << "\" y=\"" << oy + plot_h + 16
        << "\" text-anchor=\"middle\">" << rate << "</text>\n";
    }
    f << "<rect x=\"" << ox << "\" y=\"" << oy << "\" width=\"" << plot_w << "\" height=\""
      << plot_h << "\" fill=\"none\" stroke=\"black\"/>\n";
    f << "<text x=\"" << ox + plot_w / 2 << "\" y=\"" << oy + plot_h + 34
      << "\" text-anchor=\"middle\">outlier rate [%]</text>\n";
    f << "<text x=\"" << ox - 42 << "\" y=\"" << oy + plot_h / 2 << "\" text-anchor=\"middle\""
      << " transform=\"rotate(-90 " << ox - 42 << " " << oy + plot_h / 2
      << ")\">success rate [%]</text>\n";
    for (int m = 0; m < kNumMethods; ++m) {
      if ((m == kOpenCv || m == kOpenCvMagsac) && !opencv) continue;
      f << "<polyline fill=\"none\" stroke=\"" << kMethodColors[m] << "\" stroke-width=\"2\"";
      if (kMethodDash[m][0] != '\0') f << " stroke-dasharray=\"" << kMethodDash[m] << "\"";
      f << " points=\"";
      for (int k = 0; k < g_rates; ++k) {
        f << x_of(10 * (k + 1)) << "," << y_of(Rate(cells[si][k], m)) << " ";
      }
      f << "\"/>\n";
      for (int k = 0; k < g_rates; ++k) {
        f << "<circle cx=\"" << x_of(10 * (k + 1)) << "\" cy=\"" << y_of(Rate(cells[si][k], m))
          << "\" r=\"3\" fill=\"" << kMethodColors[m] << "\"/>\n";
      }
    }
  }
  // Legend below both panels.
  int li = 0;
  for (int m = 0; m < kNumMethods; ++m) {
    if ((m == kOpenCv || m == kOpenCvMagsac) && !opencv) continue;
    const int lx = margin_l + (li % 3) * 260;
    const int ly = panel_h + 20 + (li / 3) * 22;
    f << "<line x1=\"" << lx << "\" y1=\"" << ly << "\" x2=\"" << lx + 30 << "\" y2=\"" << ly
      << "\" stroke=\"" << kMethodColors[m] << "\" stroke-width=\"2\"";
    if (kMethodDash[m][0] != '\0') f << " stroke-dasharray=\"" << kMethodDash[m] << "\"";
    f << "/>\n<text x=\"" << lx + 38 << "\" y=\"" << ly + 4 << "\">" << kMethodNames[m]
      << "</text>\n";
    ++li;
  }
  f << "</svg>\n";
  f.close();
  return !f.fail();
}

// The parallax study: success at a few baselines (sigma = 0.5 px, 30 % and 50 % outliers).
int ParallaxStudy(const Options& o, bool opencv) {
  const float baselines[][2] = {{0.1f, 0.5f}, {0.3f, 0.7f}, {0.5f, 1.0f}};
  constexpr int kNumBaselines = 3;
  const float rates[] = {0.3f, 0.5f};
  constexpr int kNumStudyRates = 2;
  static Cell cells[kNumBaselines][kNumStudyRates];
  std::vector<int> methods = {kVoteStep3, kVoteBest, kC2fStep3, kC2fBest, kRansacBest, kRansacAll};
  if (opencv) {
    methods.push_back(kOpenCv);
    methods.push_back(kOpenCvMagsac);
  }
  for (int bi = 0; bi < kNumBaselines; ++bi) {
    for (int ri = 0; ri < kNumStudyRates; ++ri) {
      SyntheticSceneConfig sc = o.scene;
      sc.min_baseline_m = baselines[bi][0];
      sc.max_baseline_m = baselines[bi][1];
      sc.noise_px = 0.5f;
      sc.outlier_fraction = rates[ri];
      for (int trial = 0; trial < o.trials; ++trial) {
        const std::uint64_t seed = o.seed * 1000003ULL + static_cast<std::uint64_t>(bi) * 100003ULL +
                                   static_cast<std::uint64_t>(ri) * 10007ULL +
                                   static_cast<std::uint64_t>(trial) + 77ULL;
        RunTrial(o, sc, seed, opencv, &cells[bi][ri]);
      }
      std::fprintf(stderr, "rbslam_fig3: baseline %.1f-%.1f m, %d%% outliers done\n",
                   static_cast<double>(baselines[bi][0]), static_cast<double>(baselines[bi][1]),
                   static_cast<int>(100.0f * rates[ri] + 0.5f));
    }
  }
  std::printf("\nparallax study: sigma = 0.5 px, depth %g-%g m, %d trials per cell; success [%%]\n",
              static_cast<double>(o.scene.min_depth_m), static_cast<double>(o.scene.max_depth_m),
              o.trials);
  std::printf("%-12s %8s %11s", "baseline [m]", "outliers", "parallax[deg]");
  for (int m : methods) std::printf(" %10s", kMethodKeys[m]);
  std::printf("\n");
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  const std::string path = o.out_dir + "/parallax.csv";
  std::ofstream csv(path);
  csv << "baseline_min_m,baseline_max_m,outlier_rate,median_inlier_parallax_deg";
  for (int m : methods) csv << "," << kMethodKeys[m];
  csv << ",trials\n";
  for (int bi = 0; bi < kNumBaselines; ++bi) {
    for (int ri = 0; ri < kNumStudyRates; ++ri) {
      const Cell& c = cells[bi][ri];
      const double parallax = c.parallax_deg / std::max(1, c.trials);
      std::printf("%4.1f-%-7.1f %7.0f%% %13.2f", static_cast<double>(baselines[bi][0]),
                  static_cast<double>(baselines[bi][1]), 100.0 * static_cast<double>(rates[ri]),
                  parallax);
      csv << baselines[bi][0] << "," << baselines[bi][1] << "," << rates[ri] << "," << parallax;
      for (int m : methods) {
        std::printf(" %10.1f", Rate(c, m));
        csv << "," << Rate(c, m);
      }
      std::printf("\n");
      csv << "," << c.trials << "\n";
    }
  }
  csv.close();
  std::printf("(parallax = mean over trials of the median angle between q1 and R q2 of the true "
              "inliers)\n");
  if (csv.fail()) {
    std::fprintf(stderr, "rbslam_fig3: %s: cannot write\n", path.c_str());
    return rbslam::cli::kExitIo;
  }
  std::printf("wrote %s\n", path.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  if (const int rc = ParseOptions(argc, argv, &o); rc >= 0) return rc;
  bool opencv = false;
#if RBSLAM_HAVE_OPENCV
  opencv = o.opencv;
#endif
  g_samples.resize(o.ransac_samples);
  g_rates = o.rates;
  static Cell cells[kNumSigmas][kNumRates];

  std::printf("rbslam_fig3: Tomono ICRA 2007 Fig. 3 — %d trials per cell, seed %llu\n", o.trials,
              static_cast<unsigned long long>(o.seed));
  std::printf("scene: %zu points, 320x240 px, f = 300 px, depth %g-%g m, baseline %g-%g m,\n"
              "       roll/pitch/yaw uniform in +-%g deg; voting grid +-10 deg at 1 deg;\n"
              "       RANSAC-8pt %u samples, Sampson threshold %.2f px; success: all angles "
              "within %.2f deg\n",
              o.scene.num_points, static_cast<double>(o.scene.min_depth_m),
              static_cast<double>(o.scene.max_depth_m),
              static_cast<double>(o.scene.min_baseline_m),
              static_cast<double>(o.scene.max_baseline_m),
              static_cast<double>(o.scene.max_angle_deg), o.ransac_samples, static_cast<double>(o.ransac_threshold_px),
              static_cast<double>(o.tolerance_deg));
  std::printf("coarse-to-fine: %d levels, %d cells per level (last %d), %d half-step cells,\n"
              "                %s, %d coarse points (0: all), %d refined blocks, bin scale %g,\n"
              "                parallax-floor scale %g, final h1 %g (0: h1 = 0.7)\n",
              o.c2f.levels, o.c2f.cells_per_level, o.c2f.last_level_cells, o.c2f.half_step_cells,
              o.c2f.coarse_nms ? "NMS" : "no NMS", o.c2f.coarse_points, o.c2f.refined_blocks,
              static_cast<double>(o.c2f.coarse_bin_scale),
              static_cast<double>(o.c2f.coarse_zero_parallax_scale),
              static_cast<double>(o.c2f.final_h1));
#if RBSLAM_HAVE_OPENCV
  std::printf("OpenCV %s: %s\n", rbslam::examples::OpenCvVersion(),
              opencv ? (rbslam::examples::OpenCvHasMagsac()
                            ? "findEssentialMat(RANSAC and USAC_MAGSAC, 0.999, 1 px) + recoverPose"
                            : "findEssentialMat(RANSAC, 0.999, 1 px) + recoverPose")
                     : "disabled");
#else
  std::printf("OpenCV: not found at build time (method skipped)\n");
#endif
  std::fflush(stdout);

  if (o.parallax_study) return ParallaxStudy(o, opencv);
  if (o.study || o.quant_study) {
    rbslam::examples::StudyOptions so;
    so.trials = o.trials;
    so.seed = o.seed;
    so.tolerance_deg = o.tolerance_deg;
    so.scene = o.scene;
    so.search = o.search;
    so.c2f = o.c2f;
    return o.quant_study ? rbslam::examples::RunQuantStudy(so) : rbslam::examples::RunStudy(so);
  }

  for (int si = 0; si < kNumSigmas; ++si) {
    for (int k = o.from_rate - 1; k < o.rates; ++k) {
      SyntheticSceneConfig sc = o.scene;
      sc.noise_px = kSigmas[si];
      sc.outlier_fraction = 0.1f * static_cast<float>(k + 1);
      for (int trial = 0; trial < o.trials; ++trial) {
        const std::uint64_t seed = o.seed * 1000003ULL + static_cast<std::uint64_t>(si) * 100003ULL +
                                   static_cast<std::uint64_t>(k) * 10007ULL +
                                   static_cast<std::uint64_t>(trial);
        RunTrial(o, sc, seed, opencv, &cells[si][k]);
      }
      std::fprintf(stderr, "rbslam_fig3: sigma %.1f px, %d%% outliers done\n",
                   static_cast<double>(kSigmas[si]), 10 * (k + 1));
    }
  }

  // Table.
  for (int si = 0; si < kNumSigmas; ++si) {
    std::printf("\nsuccess rate [%%], sigma = %.1f px\n", static_cast<double>(kSigmas[si]));
    std::printf("%-22s", "method \\ outliers");
    for (int k = 0; k < g_rates; ++k) std::printf("%6d%%", 10 * (k + 1));
    std::printf("\n");
    for (int m = 0; m < kNumMethods; ++m) {
      if ((m == kOpenCv || m == kOpenCvMagsac) && !opencv) continue;
      std::printf("%-22s", kMethodNames[m]);
      for (int k = 0; k < g_rates; ++k) std::printf("%7.1f", Rate(cells[si][k], m));
      std::printf("\n");
    }
    std::printf("%-22s", "mean #cand. full");
    for (int k = 0; k < g_rates; ++k) {
      std::printf("%7.2f", static_cast<double>(cells[si][k].candidates_full) / std::max(1, cells[si][k].trials));
    }
    std::printf("\n%-22s", "mean #cand. c2f");
    for (int k = 0; k < g_rates; ++k) {
      std::printf("%7.2f", static_cast<double>(cells[si][k].candidates_c2f) / std::max(1, cells[si][k].trials));
    }
    std::printf("\n%-22s", "full search errors");
    for (int k = 0; k < g_rates; ++k) std::printf("%7d", cells[si][k].search_failed);
    std::printf("\n%-22s", "c2f search errors");
    for (int k = 0; k < g_rates; ++k) std::printf("%7d", cells[si][k].c2f_failed);
    std::printf("\n");
  }

  // Timing.
  std::printf("\nmean time per trial [ms] (one host core)\n");
  std::printf("%-28s", "component \\ outliers");
  for (int k = 0; k < g_rates; ++k) std::printf("%6d%%", 10 * (k + 1));
  std::printf("%9s\n", "all");
  for (int tm = 0; tm < kNumTimers; ++tm) {
    if ((tm == kTimeOpenCv || tm == kTimeMagsac) && !opencv) continue;
    for (int si = 0; si < kNumSigmas; ++si) {
      char label[64];
      std::snprintf(label, sizeof(label), "%s s=%.1f", kTimerNames[tm],
                    static_cast<double>(kSigmas[si]));
      std::printf("%-28s", label);
      double total = 0.0;
      int count = 0;
      for (int k = 0; k < g_rates; ++k) {
        const Cell& c = cells[si][k];
        std::printf("%7.2f", c.timed[tm] > 0 ? 1e3 * c.seconds[tm] / c.timed[tm] : 0.0);
        total += c.seconds[tm];
        count += c.timed[tm];
      }
      std::printf("%9.2f\n", count > 0 ? 1e3 * total / count : 0.0);
    }
  }

  // CSV and SVG.
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  const std::string csv_path = o.out_dir + "/fig3.csv";
  const std::string svg_path = o.out_dir + "/fig3.svg";
  const std::string timing_path = o.out_dir + "/fig3_timing.csv";
  {
    std::ofstream csv(csv_path);
    csv << "sigma_px,outlier_rate,method,success_rate_percent,successes,trials\n";
    for (int si = 0; si < kNumSigmas; ++si) {
      for (int k = 0; k < g_rates; ++k) {
        for (int m = 0; m < kNumMethods; ++m) {
          if ((m == kOpenCv || m == kOpenCvMagsac) && !opencv) continue;
          const Cell& c = cells[si][k];
          csv << kSigmas[si] << "," << 0.1 * (k + 1) << "," << kMethodKeys[m] << "," << Rate(c, m)
              << "," << c.success[m] << "," << c.trials << "\n";
        }
      }
    }
    std::ofstream timing(timing_path);
    timing << "sigma_px,outlier_rate,component,mean_ms_per_trial\n";
    for (int si = 0; si < kNumSigmas; ++si) {
      for (int k = 0; k < g_rates; ++k) {
        for (int tm = 0; tm < kNumTimers; ++tm) {
          if ((tm == kTimeOpenCv || tm == kTimeMagsac) && !opencv) continue;
          const Cell& c = cells[si][k];
          timing << kSigmas[si] << "," << 0.1 * (k + 1) << ",\"" << kTimerNames[tm] << "\","
                 << (c.timed[tm] > 0 ? 1e3 * c.seconds[tm] / c.timed[tm] : 0.0) << "\n";
        }
      }
    }
    csv.close();
    timing.close();
    if (csv.fail() || timing.fail()) {
      std::fprintf(stderr, "rbslam_fig3: cannot write %s\n",
                   (csv.fail() ? csv_path : timing_path).c_str());
      return rbslam::cli::kExitIo;
    }
  }
  if (!WriteSvg(svg_path, cells, opencv, o.trials)) {
    std::fprintf(stderr, "rbslam_fig3: cannot write %s\n", svg_path.c_str());
    return rbslam::cli::kExitIo;
  }
  std::printf("\nwrote %s, %s and %s\n", csv_path.c_str(), timing_path.c_str(),
              svg_path.c_str());
  return 0;
}
