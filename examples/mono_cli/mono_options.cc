// rbslam_mono: the command line.
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include "mono_cli.h"
#include "mono_eval/report.h"

namespace rbslam::mono_cli {
namespace {


}  // namespace

void Usage(FILE* f) {
  std::fprintf(
      f,
      "usage: rbslam_mono INPUT [options]\n"
      "input (exactly one):\n"
      "  --tsukuba DIR      New Tsukuba layout (frame_00000.jpg..., groundtruth.txt)\n"
      "  --images DIR       a folder of images (sorted by name); needs --fx --fy --cx --cy\n"
      "                     [--k1 --k2 --p1 --p2 --k3] at full resolution;\n"
      "                     timestamps = index unless --timestamps FILE\n"
      "  --tum DIR          TUM RGB-D folder (rgb.txt, groundtruth.txt); needs --fx ... too\n"
      "  --euroc DIR        EuRoC/ASL folder (mav0/cam0, ground truth)\n"
      "  --device DEV       V4L2 camera (/dev/videoN, 640x480 requested); needs --fx ...\n"
      "options:\n"
      "  --half             2x2 downsampling (640x480 -> 320x240)\n"
      "  --max-frames N     stop after N frames\n"
      "  --keyframe-every n fixed key frames every n frames (default: automatic)\n"
      "  --init-gap k       fixed key frames: frames between key frames 1 and 2 (default 2n)\n"
      "  --parallax R       automatic key frames: parallax proxy [rad] (default 0.025)\n"
      "  --init-parallax R  automatic: parallax to initialise [rad] (default 0.04)\n"
      "  --particles N      1..64 (default 20)\n"
      "  --features N       tracker target, 8..200 (default 150)\n"
      "  --pixel-sigma S    feature noise [px] (default 1.0; the filter's own default 0.5)\n"
      "  --search MODE      c2f (coarse-to-fine pose search, default), full (the whole\n"
      "                     rotation grid) or ransac (single hypothesis: 8-point RANSAC,\n"
      "                     the paper's baseline); --full-grid = --search full\n"
      "  --ransac-samples N RANSAC samples (default 1000)\n"
      "  --ransac-threshold PX  RANSAC inlier threshold [px] (default 1.0)\n"
      "  --proposal P       refined (default: each mixture component combined with the\n"
      "                     particle's landmarks before the draw) or motion (the paper's)\n"
      "  --no-frame-poses   key frames only (default: every frame localised in the map)\n"
      "  --loop K           play the sequence K times (1..100; a capacity test)\n"
      "  --gyro             EuRoC: the gyro integrated between frames (imu0, rotated by\n"
      "                     T_BS) centres the rotation search (default: constant velocity)\n"
      "  --min-inlier-fraction F  map-consistency check: a key frame fails when its best\n"
      "                     candidate has fewer landmarks in the gate (default 0.3; 0 = off)\n"
      "  --seed S           filter seed (default 1)\n"
      "  --out DIR          output folder (default .; created if missing)\n"
      "  --quiet            no progress lines\n"
      "outputs in DIR: trajectory.txt and keyframes.txt (TUM, key frames of the best\n"
      "particle), landmarks.ply, map.svg, telemetry.csv\n"
      "exit: 0 ok, 2 bad arguments, 3 unreadable data, 4 tracking never initialised\n");
}

int ParseArgs(int argc, char** argv, Options* o) {
  auto bad = [](const char* msg, const char* arg) {
    std::fprintf(stderr, "rbslam_mono: %s%s%s\n(run with --help for usage)\n", arg, msg,
                 "");
    return kExitArgs;
  };
  int inputs = 0;
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    const bool has_value = i + 1 < argc;
    const char* v = has_value ? argv[i + 1] : nullptr;
    auto need = [&]() { return has_value; };
    auto input = [&](Input kind) {
      if (!need()) return false;
      o->input = kind;
      o->path = v;
      ++inputs;
      ++i;
      return true;
    };
    auto number = [&](double* dst, bool* flag) {
      double d;
      if (!need() || !mono_eval::ParseDouble(v, -1e300, 1e300, &d)) return false;
      *dst = d;
      if (flag != nullptr) *flag = true;
      ++i;
      return true;
    };
    auto integer = [&](long lo, long hi, long* dst) {
      if (!need() || !mono_eval::ParseLong(v, lo, hi, dst)) return false;
      ++i;
      return true;
    };
    double d = 0;
    long n = 0;
    if (std::strcmp(a, "--help") == 0 || std::strcmp(a, "-h") == 0) {
      Usage(stdout);
      std::exit(kExitOk);
    } else if (std::strcmp(a, "--tsukuba") == 0) {
      if (!input(Input::kTsukuba)) return bad(" needs a folder", a);
    } else if (std::strcmp(a, "--images") == 0) {
      if (!input(Input::kImages)) return bad(" needs a folder", a);
    } else if (std::strcmp(a, "--tum") == 0) {
      if (!input(Input::kTum)) return bad(" needs a folder", a);
    } else if (std::strcmp(a, "--euroc") == 0) {
      if (!input(Input::kEuroc)) return bad(" needs a folder", a);
    } else if (std::strcmp(a, "--device") == 0) {
      if (!input(Input::kDevice)) return bad(" needs a device path", a);
    } else if (std::strcmp(a, "--timestamps") == 0) {
      if (!need()) return bad(" needs a file", a);
      o->timestamps = v;
      ++i;
    } else if (std::strcmp(a, "--out") == 0) {
      if (!need()) return bad(" needs a folder", a);
      o->out = v;
      ++i;
    } else if (std::strcmp(a, "--fx") == 0) {
      if (!number(&o->fx, &o->has_fx) || !(o->fx > 0)) return bad(" needs a number > 0", a);
    } else if (std::strcmp(a, "--fy") == 0) {
      if (!number(&o->fy, &o->has_fy) || !(o->fy > 0)) return bad(" needs a number > 0", a);
    } else if (std::strcmp(a, "--cx") == 0) {
      if (!number(&o->cx, &o->has_cx)) return bad(" needs a finite number", a);
    } else if (std::strcmp(a, "--cy") == 0) {
      if (!number(&o->cy, &o->has_cy)) return bad(" needs a finite number", a);
    } else if (std::strcmp(a, "--k1") == 0 || std::strcmp(a, "--k2") == 0 ||
               std::strcmp(a, "--p1") == 0 || std::strcmp(a, "--p2") == 0 ||
               std::strcmp(a, "--k3") == 0) {
      if (!number(&d, nullptr) || std::fabs(d) > 1e3) return bad(" needs a finite number", a);
      float* dst = a[2] == 'k' ? (a[3] == '1' ? &o->distortion.k1
                                  : a[3] == '2' ? &o->distortion.k2 : &o->distortion.k3)
                               : (a[3] == '1' ? &o->distortion.p1 : &o->distortion.p2);
      *dst = static_cast<float>(d);
    } else if (std::strcmp(a, "--half") == 0) {
      o->half = true;
    } else if (std::strcmp(a, "--full-grid") == 0) {
      o->search = Options::Search::kFullGrid;
    } else if (std::strcmp(a, "--search") == 0) {
      if (!need()) return bad(" needs c2f, full or ransac", a);
      if (std::strcmp(v, "c2f") == 0) {
        o->search = Options::Search::kCoarseToFine;
      } else if (std::strcmp(v, "full") == 0) {
        o->search = Options::Search::kFullGrid;
      } else if (std::strcmp(v, "ransac") == 0) {
        o->search = Options::Search::kRansac;
      } else {
        return bad(" needs c2f, full or ransac", a);
      }
      ++i;
    } else if (std::strcmp(a, "--ransac-samples") == 0) {
      if (!integer(1, 100000, &n)) return bad(" needs an integer in 1..100000", a);
      o->ransac_samples = static_cast<int>(n);
    } else if (std::strcmp(a, "--ransac-threshold") == 0) {
      if (!number(&d, nullptr) || !(d > 0) || d > 100) return bad(" needs a number in (0, 100]", a);
      o->ransac_threshold_px = static_cast<float>(d);
    } else if (std::strcmp(a, "--proposal") == 0) {
      if (!need() || (std::strcmp(v, "refined") != 0 && std::strcmp(v, "motion") != 0)) {
        return bad(" needs refined or motion", a);
      }
      o->refined = std::strcmp(v, "refined") == 0;
      ++i;
    } else if (std::strcmp(a, "--gyro") == 0) {
      o->gyro = true;
    } else if (std::strcmp(a, "--no-frame-poses") == 0) {
      o->frame_poses = false;
    } else if (std::strcmp(a, "--loop") == 0) {
      if (!integer(1, 100, &n)) return bad(" needs an integer in 1..100", a);
      o->loops = static_cast<int>(n);
    } else if (std::strcmp(a, "--quiet") == 0) {
      o->quiet = true;
    } else if (std::strcmp(a, "--max-frames") == 0) {
      if (!integer(1, 100000000L, &n)) return bad(" needs an integer >= 1", a);
      o->max_frames = n;
    } else if (std::strcmp(a, "--keyframe-every") == 0) {
      if (!integer(1, 1000, &n)) return bad(" needs an integer in 1..1000", a);
      o->keyframe_every = static_cast<int>(n);
    } else if (std::strcmp(a, "--init-gap") == 0) {
      if (!integer(1, 1000, &n)) return bad(" needs an integer in 1..1000", a);
      o->init_gap = static_cast<int>(n);
    } else if (std::strcmp(a, "--particles") == 0) {
      if (!integer(1, Config::kParticles, &n)) return bad(" needs an integer in 1..64", a);
      o->particles = static_cast<int>(n);
    } else if (std::strcmp(a, "--features") == 0) {
      if (!integer(8, kFeatures, &n)) return bad(" needs an integer in 8..200", a);
      o->features = static_cast<int>(n);
    } else if (std::strcmp(a, "--seed") == 0) {
      if (!integer(0, 2147483647L, &n)) return bad(" needs an integer >= 0", a);
      o->seed = static_cast<std::uint64_t>(n);
    } else if (std::strcmp(a, "--pixel-sigma") == 0) {
      if (!number(&d, nullptr) || !(d > 0) || d > 100) return bad(" needs a number in (0, 100]", a);
      o->pixel_sigma = static_cast<float>(d);
    } else if (std::strcmp(a, "--parallax") == 0) {
      if (!number(&d, nullptr) || !(d > 0) || d > 1) return bad(" needs a number in (0, 1]", a);
      o->parallax = static_cast<float>(d);
    } else if (std::strcmp(a, "--min-inlier-fraction") == 0) {
      if (!number(&d, nullptr) || !(d >= 0) || d > 1) return bad(" needs a number in [0, 1]", a);
      o->min_inlier_fraction = static_cast<float>(d);
    } else if (std::strcmp(a, "--init-parallax") == 0) {
      if (!number(&d, nullptr) || !(d > 0) || d > 1) return bad(" needs a number in (0, 1]", a);
      o->init_parallax = static_cast<float>(d);
    } else {
      std::fprintf(stderr, "rbslam_mono: unknown option '%s'\n(run with --help for usage)\n", a);
      return kExitArgs;
    }
  }
  if (inputs != 1) {
    std::fprintf(stderr,
                 "rbslam_mono: give exactly one input (--tsukuba, --images, --tum, --euroc or "
                 "--device)\n(run with --help for usage)\n");
    return kExitArgs;
  }
  const bool needs_k = o->input == Input::kImages || o->input == Input::kTum ||
                       o->input == Input::kDevice;
  if (needs_k && !(o->has_fx && o->has_fy && o->has_cx && o->has_cy)) {
    std::fprintf(stderr, "rbslam_mono: --fx, --fy, --cx and --cy are required for this input\n");
    return kExitArgs;
  }
  if (!o->timestamps.empty() && o->input != Input::kImages) {
    std::fprintf(stderr, "rbslam_mono: --timestamps only applies to --images\n");
    return kExitArgs;
  }
  if (o->gyro && o->input != Input::kEuroc) {
    std::fprintf(stderr, "rbslam_mono: --gyro needs an IMU stream (--euroc)\n");
    return kExitArgs;
  }
  if (o->loops > 1 && o->input == Input::kDevice) {
    std::fprintf(stderr, "rbslam_mono: --loop applies to file sequences, not to --device\n");
    return kExitArgs;
  }
#ifndef RBSLAM_MONO_HAVE_V4L2
  if (o->input == Input::kDevice) {
    std::fprintf(stderr, "rbslam_mono: --device: built without V4L2 support (rbslam::port_v4l2)\n");
    return kExitArgs;
  }
#endif
  return kExitOk;
}

}  // namespace rbslam::mono_cli
