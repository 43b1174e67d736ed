// rbslam_mono: end-to-end monocular SLAM on an image sequence or a camera.
//   frames (port_file / port_v4l2 FrameSource) -> vision::FeatureTracker (KLT tracks, <= 64)
//   -> mono_slam::MonoSlam (RBPF on the exhaustive pose search) -> TUM trajectory, PLY map,
//   SVG plot and, with ground truth, ATE / RPE after a Sim(3) alignment (mono_eval).
//
// Usage: rbslam_mono (--tsukuba DIR | --images DIR --fx --fy --cx --cy [...] | --tum DIR
//        --fx ... | --euroc DIR | --device /dev/videoN --fx ...) [options]; see Usage() below.
// Exit codes: 0 ok, 2 bad arguments, 3 unreadable data / unwritable output, 4 the filter never
// initialised a map.
// Hosted: std:: allowed (examples). The filter and the tracker live in static storage.
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <sys/stat.h>
#include <vector>

#include "mono_eval/evaluate.h"
#include "mono_eval/svg_plot.h"
#include "mono_eval/trajectory_io.h"
#include "rbslam/mono_slam/mono_slam.h"
#include "rbslam/port_file/euroc_source.h"
#include "rbslam/port_file/folder_source.h"
#include "rbslam/port_file/image_resize.h"
#include "rbslam/port_file/tsukuba_source.h"
#include "rbslam/port_file/tum_source.h"
#include "rbslam/vision/feature_tracker.h"
#ifdef RBSLAM_MONO_HAVE_V4L2
#include "rbslam/port_v4l2/v4l2_camera.h"
#endif

namespace {

using namespace rbslam;
using mono_slam::KeyframePoint;
using mono_slam::LandmarkPoint;
using mono_slam::MonoSlamTelemetry;
using mono_slam::TrackObservation;

constexpr int kExitOk = 0;
constexpr int kExitArgs = 2;
constexpr int kExitData = 3;
constexpr int kExitNoInit = 4;

// Capacities: EuRoC's 752x480 fits; the filter takes at most 64 observations per frame.
constexpr std::int32_t kMaxWidth = 768;
constexpr std::int32_t kMaxHeight = 576;
constexpr int kFeatures = 64;
using Config = mono_slam::MonoSlamConfig<64, kFeatures, 256, 8192, 4096, 8>;
using Tracker = vision::FeatureTracker<kFeatures, kMaxWidth, kMaxHeight, 4>;

Tracker g_tracker;
mono_slam::MonoSlam<Config> g_slam;

enum class Input { kNone, kTsukuba, kImages, kTum, kEuroc, kDevice };

struct Options {
  Input input = Input::kNone;
  std::string path;
  std::string timestamps;
  double fx = 0, fy = 0, cx = 0, cy = 0;
  bool has_fx = false, has_fy = false, has_cx = false, has_cy = false;
  RadTanDistortion<float> distortion;
  bool half = false;
  long max_frames = -1;
  int keyframe_every = 0;  // 0: automatic
  int init_gap = -1;       // fixed mode: frames between key frames 1 and 2 (-1: = every * 2)
  int particles = 20;
  bool full_grid = false;
  std::uint64_t seed = 1;
  std::string out = ".";
  int features = kFeatures;
  float pixel_sigma = 1.0f;  // the filter's default is 0.5 px (simulation); see README
  float parallax = -1.0f;       // automatic key frames: parallax proxy [rad] (-1: default)
  float init_parallax = -1.0f;  // [rad]
  float min_inlier_fraction = -1.0f;  // map-consistency check (-1: the filter's default)
  bool quiet = false;
};

std::uint64_t NowNs() {
  timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::uint64_t>(ts.tv_sec) * 1000000000ull +
         static_cast<std::uint64_t>(ts.tv_nsec);
}
double ThreadCpuS() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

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
      "  --features N       tracker target, 8..64 (default 64)\n"
      "  --pixel-sigma S    feature noise [px] (default 1.0; the filter's own default 0.5)\n"
      "  --full-grid        full rotation grid (default coarse-to-fine)\n"
      "  --min-inlier-fraction F  map-consistency check: a key frame fails when its best\n"
      "                     candidate has fewer landmarks in the gate (default 0.3; 0 = off)\n"
      "  --seed S           filter seed (default 1)\n"
      "  --out DIR          output folder (default .; created if missing)\n"
      "  --quiet            no progress lines\n"
      "outputs in DIR: trajectory.txt and keyframes.txt (TUM, key frames of the best\n"
      "particle), landmarks.ply, map.svg, telemetry.csv\n"
      "exit: 0 ok, 2 bad arguments, 3 unreadable data, 4 tracking never initialised\n");
}

bool ParseDouble(const char* s, double* v) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  errno = 0;
  const double d = std::strtod(s, &end);
  if (errno != 0 || end == s || *end != '\0' || !std::isfinite(d)) return false;
  *v = d;
  return true;
}
bool ParseLong(const char* s, long lo, long hi, long* v) {
  if (s == nullptr || *s == '\0') return false;
  char* end = nullptr;
  errno = 0;
  const long d = std::strtol(s, &end, 10);
  if (errno != 0 || end == s || *end != '\0' || d < lo || d > hi) return false;
  *v = d;
  return true;
}

// Returns kExitOk or kExitArgs (message printed).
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
      if (!need() || !ParseDouble(v, &d)) return false;
      *dst = d;
      if (flag != nullptr) *flag = true;
      ++i;
      return true;
    };
    auto integer = [&](long lo, long hi, long* dst) {
      if (!need() || !ParseLong(v, lo, hi, dst)) return false;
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
      o->full_grid = true;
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
      if (!integer(8, kFeatures, &n)) return bad(" needs an integer in 8..64", a);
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
#ifndef RBSLAM_MONO_HAVE_V4L2
  if (o->input == Input::kDevice) {
    std::fprintf(stderr, "rbslam_mono: --device: built without V4L2 support (rbslam::port_v4l2)\n");
    return kExitArgs;
  }
#endif
  return kExitOk;
}

// mkdir -p.
bool MakeDir(const std::string& dir) {
  for (std::size_t pos = 1; pos <= dir.size(); ++pos) {
    if (pos < dir.size() && dir[pos] != '/') continue;
    const std::string part = dir.substr(0, pos);
    struct stat st;
    if (stat(part.c_str(), &st) == 0) {
      if (!S_ISDIR(st.st_mode)) return false;
    } else if (mkdir(part.c_str(), 0755) != 0 && errno != EEXIST) {
      return false;
    }
  }
  return true;
}

const char* StatusName(Status s) { return s.str(); }

// Everything the run needs from its input.
struct Input_ {
  std::unique_ptr<port_file::FrameSource> source;
  port_file::ImageSequenceSource* sequence = nullptr;  // when it is a file sequence
  PinholeCamera<float> camera;       // at the delivered resolution (after --half)
  bool resize_half = false;          // the camera source: downsample here
  std::vector<port_file::StampedPose> gt;  // world_T_camera
  bool gt_camera_axes = false;       // ground-truth world in camera axes (y down, z forward)
  std::string name;
};

Result<PinholeCamera<float>> FlagCamera(const Options& o, std::int32_t w, std::int32_t h) {
  return PinholeCamera<float>::Create(static_cast<float>(o.fx), static_cast<float>(o.fy),
                                      static_cast<float>(o.cx), static_cast<float>(o.cy), w, h,
                                      o.distortion);
}

int OpenInput(const Options& o, Input_* in) {
  const int ds = o.half ? 2 : 1;
  auto fail = [&](const char* what, const port_file::ReadError& e, Status s) {
    std::fprintf(stderr, "rbslam_mono: %s '%s': %s%s%s%s%s\n", what, o.path.c_str(),
                 StatusName(s), e.file != nullptr && e.file[0] != '\0' ? " (" : "",
                 e.file != nullptr ? e.file : "", e.file != nullptr && e.file[0] != '\0' ? ")" : "",
                 e.reason[0] != '\0' ? (std::string(": ") + e.reason).c_str() : "");
    return kExitData;
  };
  // A file sequence whose camera comes from the flags (full-resolution size from frame 0).
  auto flag_camera = [&](port_file::ImageSequenceSource* seq) {
    port_file::ImageSize size;
    const Status s = seq->FrameSize(0, &size);
    if (!s.ok()) return fail("cannot read the first frame of", seq->error(), s);
    auto full = FlagCamera(o, size.width * ds, size.height * ds);
    if (!full.ok()) {
      std::fprintf(stderr, "rbslam_mono: invalid intrinsics\n");
      return kExitArgs;
    }
    auto cam = port_file::ScaleForDownsample(full.value(), ds);
    if (!cam.ok()) return kExitArgs;
    seq->SetCamera(cam.value());
    return kExitOk;
  };
  switch (o.input) {
    case Input::kTsukuba: {
      auto* s = new port_file::TsukubaSource();
      in->source.reset(s);
      in->sequence = s;
      in->name = "Tsukuba";
      const Status st = s->Open(o.path.c_str(), ds);
      if (!st.ok()) return fail("cannot open Tsukuba folder", s->error(), st);
      const Status g = s->ReadGroundTruth(&in->gt);
      if (!g.ok()) {
        std::fprintf(stderr, "rbslam_mono: warning: no ground truth (%s): %s\n", g.str(),
                     s->error().reason);
        in->gt.clear();
      }
      in->gt_camera_axes = true;
      break;
    }
    case Input::kImages: {
      auto* s = new port_file::ImageFolderSource();
      in->source.reset(s);
      in->sequence = s;
      in->name = "images";
      const Status st =
          s->Open(o.path.c_str(), ds, o.timestamps.empty() ? nullptr : o.timestamps.c_str());
      if (!st.ok()) return fail("cannot open image folder", s->error(), st);
      const int r = flag_camera(s);
      if (r != kExitOk) return r;
      break;
    }
    case Input::kTum: {
      auto* s = new port_file::TumSource();
      in->source.reset(s);
      in->sequence = s;
      in->name = "TUM";
      const Status st = s->Open(o.path.c_str(), ds);
      if (!st.ok()) return fail("cannot open TUM folder", s->error(), st);
      const int r = flag_camera(s);
      if (r != kExitOk) return r;
      if (!s->ReadGroundTruth(&in->gt).ok()) {
        std::fprintf(stderr, "rbslam_mono: warning: no readable groundtruth.txt\n");
        in->gt.clear();
      }
      break;
    }
    case Input::kEuroc: {
      auto* s = new port_file::EurocSource();
      in->source.reset(s);
      in->sequence = s;
      in->name = "EuRoC";
      const Status st = s->Open(o.path.c_str(), ds);
      if (!st.ok()) return fail("cannot open EuRoC folder", s->error(), st);
      if (!s->ReadCameraGroundTruth(&in->gt).ok()) {
        std::fprintf(stderr, "rbslam_mono: warning: no readable EuRoC ground truth\n");
        in->gt.clear();
      }
      break;
    }
    case Input::kDevice: {
#ifdef RBSLAM_MONO_HAVE_V4L2
      auto* cam = new port_v4l2::V4l2Camera();
      in->source.reset(cam);
      in->name = "V4L2";
      port_v4l2::V4l2Options vo;
      const Status st = cam->Open(o.path.c_str(), vo);
      if (!st.ok()) return fail("cannot open camera", cam->error(), st);
      auto full = FlagCamera(o, cam->width(), cam->height());
      if (!full.ok()) {
        std::fprintf(stderr, "rbslam_mono: invalid intrinsics\n");
        return kExitArgs;
      }
      auto scaled = port_file::ScaleForDownsample(full.value(), ds);
      if (!scaled.ok()) return kExitArgs;
      in->camera = scaled.value();
      in->resize_half = o.half;
      return kExitOk;
#else
      return kExitArgs;
#endif
    }
    case Input::kNone:
      return kExitArgs;
  }
  auto cam = in->source->Camera();
  if (!cam.ok()) {
    std::fprintf(stderr, "rbslam_mono: the input has no camera intrinsics\n");
    return kExitArgs;
  }
  in->camera = cam.value();
  return kExitOk;
}

// The best particle's key frames and landmarks at one moment.
struct Snap {
  int best = -1;
  std::vector<KeyframePoint> keyframes;
  std::vector<LandmarkPoint> landmarks;
};

void Snapshot(Snap* s) {
  s->best = g_slam.best_particle();
  s->keyframes.resize(static_cast<std::size_t>(g_slam.TrajectoryLength(s->best)));
  s->keyframes.resize(static_cast<std::size_t>(g_slam.CopyTrajectory(
      s->best, Span<KeyframePoint>(s->keyframes.data(), s->keyframes.size()))));
  s->landmarks.resize(static_cast<std::size_t>(Config::kMaxLandmarks));
  s->landmarks.resize(static_cast<std::size_t>(g_slam.CopyLandmarks(
      s->best, Span<LandmarkPoint>(s->landmarks.data(), s->landmarks.size()))));
}

struct FrameLog {
  std::int64_t frame = 0;
  double timestamp_s = 0;
  int tracks = 0;
  int new_tracks = 0;
  bool keyframe = false;
  Status status;
  MonoSlamTelemetry tel;
  double ms = 0;
};

mono_eval::StampedPose ToEval(const KeyframePoint& k) {
  return {k.timestamp_s, k.world_T_camera.cast<double>()};
}

bool WriteTum(const std::string& path, const std::vector<mono_eval::StampedPose>& poses,
              const char* comment) {
  const Status s = mono_eval::WriteTumTrajectory(path.c_str(), poses, comment);
  if (!s.ok()) std::fprintf(stderr, "rbslam_mono: %s: cannot write\n", path.c_str());
  return s.ok();
}

bool WritePly(const std::string& path, const std::vector<LandmarkPoint>& lms) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "rbslam_mono: %s: cannot write\n", path.c_str());
    return false;
  }
  std::fprintf(f,
               "ply\nformat ascii 1.0\ncomment rbslam_mono: landmarks of the best particle, "
               "world = first key frame's camera, scale units; cov_* = covariance diagonal "
               "[units^2]\nelement vertex %zu\nproperty float x\nproperty float y\n"
               "property float z\nproperty float cov_xx\nproperty float cov_yy\n"
               "property float cov_zz\nproperty uint track_id\nproperty ushort views\n"
               "end_header\n",
               lms.size());
  for (const LandmarkPoint& l : lms) {
    std::fprintf(f, "%.6g %.6g %.6g %.6g %.6g %.6g %u %u\n", l.world_p.x(), l.world_p.y(),
                 l.world_p.z(), l.covariance.v[0], l.covariance.v[3], l.covariance.v[5],
                 l.track_id, static_cast<unsigned>(l.views));
  }
  const bool ok = std::fclose(f) == 0;
  if (!ok) std::fprintf(stderr, "rbslam_mono: %s: write error\n", path.c_str());
  return ok;
}

bool WriteTelemetry(const std::string& path, const std::vector<FrameLog>& log) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) {
    std::fprintf(stderr, "rbslam_mono: %s: cannot write\n", path.c_str());
    return false;
  }
  std::fprintf(f,
               "frame,timestamp,tracks,new_tracks,keyframe,status,initialised,keyframes,segments,"
               "matches,hypotheses,candidates,neff,landmarks,pool_in_use,scale,scale_fallbacks,"
               "failures,rotations,search_ms,propose_ms,resample_ms,landmarks_ms,frame_ms\n");
  for (const FrameLog& l : log) {
    const MonoSlamTelemetry& t = l.tel;
    std::fprintf(f, "%lld,%.6f,%d,%d,%d,%s,%d,%u,%u,%d,%d,%d,%.3f,%d,%d,%.5f,%u,%u,%u,%.3f,%.3f,%.3f,%.3f,%.3f\n",
                 static_cast<long long>(l.frame), l.timestamp_s, l.tracks, l.new_tracks,
                 l.keyframe ? 1 : 0, l.status.str(), t.initialised ? 1 : 0, t.keyframes,
                 t.segments, t.matches, t.hypotheses, t.candidates, static_cast<double>(t.neff),
                 t.landmarks, t.pool_in_use, static_cast<double>(t.scale), t.scale_fallbacks,
                 t.failures, t.rotations_scored, 1e-6 * static_cast<double>(t.time_search_ns),
                 1e-6 * static_cast<double>(t.time_propose_ns),
                 1e-6 * static_cast<double>(t.time_resample_ns),
                 1e-6 * static_cast<double>(t.time_landmarks_ns), l.ms);
  }
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  {
    const int r = ParseArgs(argc, argv, &o);
    if (r != kExitOk) return r;
  }
  Input_ in;
  {
    const int r = OpenInput(o, &in);
    if (r != kExitOk) return r;
  }
  const PinholeCamera<float>& cam = in.camera;
  if (cam.width() > kMaxWidth || cam.height() > kMaxHeight) {
    std::fprintf(stderr, "rbslam_mono: frames of %dx%d exceed the %dx%d capacity (try --half)\n",
                 cam.width(), cam.height(), kMaxWidth, kMaxHeight);
    return kExitData;
  }
  if (!MakeDir(o.out)) {
    std::fprintf(stderr, "rbslam_mono: --out %s: cannot create the folder\n", o.out.c_str());
    return kExitData;
  }

  // Front end.
  vision::FeatureTrackerParams tp;
  tp.target_features = o.features;
  tp.min_features = 0;
  tp.klt.window = 21;
  tp.klt.max_level = 3;
  tp.klt.forward_backward_threshold = 1.0f;
  tp.klt.reject_not_converged = true;
  tp.detector.min_distance = cam.width() >= 500 ? 20.0f : 10.0f;
  tp.detector.quality_level = 0.01f;
  tp.detector.grid_cols = 8;
  tp.detector.grid_rows = 6;
  tp.detector.max_per_cell = 3;
  tp.replenish_radius = tp.detector.min_distance;
  tp.edge_margin = 10.0f;
  {
    const Status s = g_tracker.Configure(cam, tp);
    if (!s.ok()) {
      std::fprintf(stderr, "rbslam_mono: tracker configuration rejected: %s\n", s.str());
      return kExitArgs;
    }
  }
  // Filter.
  mono_slam::MonoSlamParams mp;
  mp.particles = o.particles;
  mp.seed = o.seed;
  mp.pixel_sigma = o.pixel_sigma;
  mp.search_mode = o.full_grid ? mono_slam::SearchMode::kFullGrid
                               : mono_slam::SearchMode::kCoarseToFine;
  if (o.keyframe_every > 0) {
    mp.keyframes.mode = mono_slam::KeyframeMode::kFixed;
    mp.keyframes.every = o.keyframe_every;
    mp.keyframes.init_gap = o.init_gap > 0 ? o.init_gap : 2 * o.keyframe_every;
  }
  if (o.parallax > 0) mp.keyframes.parallax_rad = o.parallax;
  if (o.init_parallax > 0) mp.keyframes.init_parallax_rad = o.init_parallax;
  if (o.min_inlier_fraction >= 0) mp.min_landmark_inlier_fraction = o.min_inlier_fraction;
  {
    const Status s = g_slam.Init(mp, cam);
    if (!s.ok()) {
      std::fprintf(stderr, "rbslam_mono: filter parameters rejected: %s\n", s.str());
      return kExitArgs;
    }
  }
  g_slam.SetClock(&NowNs);

  std::printf("rbslam_mono: %s %s, %dx%d, fx %.1f fy %.1f cx %.1f cy %.1f, %d particles, %s, "
              "%s key frames\n",
              in.name.c_str(), o.path.c_str(), cam.width(), cam.height(),
              static_cast<double>(cam.fx()), static_cast<double>(cam.fy()),
              static_cast<double>(cam.cx()), static_cast<double>(cam.cy()), o.particles,
              o.full_grid ? "full grid" : "coarse-to-fine",
              o.keyframe_every > 0 ? ("every " + std::to_string(o.keyframe_every) + " (init gap " +
                                      std::to_string(mp.keyframes.init_gap) + ")")
                                         .c_str()
                                   : "automatic");
  std::fflush(stdout);

  std::vector<std::uint8_t> storage(static_cast<std::size_t>(kMaxWidth) * kMaxHeight * 4);
  std::vector<std::uint8_t> half_storage(static_cast<std::size_t>(kMaxWidth) * kMaxHeight);
  std::vector<TrackObservation> obs;
  obs.reserve(kFeatures);
  std::vector<FrameLog> log;
  const std::int64_t total = in.source->frame_count();
  std::int64_t frames = 0;
  std::int64_t read_errors = 0;
  int consecutive_errors = 0;
  bool ever_initialised = false;
  Snap snap;
  double cpu_track = 0, cpu_filter = 0;
  const auto wall0 = std::chrono::steady_clock::now();
  auto last_print = wall0;
  double window_ms = 0;
  int window_frames = 0;
  std::uint32_t kf_failures = 0;  // failed key frames (cumulative)
  double last_timestamp = -1e300;

  while (o.max_frames < 0 || frames < o.max_frames) {
    port_file::Frame frame;
    const Status rs = in.source->Next(Span<std::uint8_t>(storage.data(), storage.size()), &frame);
    if (rs.code() == StatusCode::kNotFound) break;
    if (!rs.ok()) {
      ++read_errors;
      const port_file::ReadError& e = in.source->error();
      std::fprintf(stderr, "rbslam_mono: frame skipped (%s): %s: %s\n", rs.str(),
                   e.file != nullptr ? e.file : "", e.reason);
      if (++consecutive_errors >= 10 || in.sequence == nullptr) {
        if (frames == 0 || consecutive_errors >= 10) {
          std::fprintf(stderr, "rbslam_mono: too many unreadable frames, stopping\n");
          if (frames == 0) return kExitData;
          break;
        }
      }
      continue;
    }
    consecutive_errors = 0;
    vision::ConstGreyView image = frame.image;
    if (in.resize_half) {
      vision::GreyView dst(half_storage.data(), cam.width(), cam.height(), cam.width());
      if (!port_file::ResizeGrey(frame.image, dst).ok()) {
        std::fprintf(stderr, "rbslam_mono: cannot downsample the camera frame\n");
        return kExitData;
      }
      image = vision::ConstGreyView(half_storage.data(), cam.width(), cam.height(), cam.width());
    }
    if (image.width() != cam.width() || image.height() != cam.height()) {
      std::fprintf(stderr, "rbslam_mono: frame %lld is %dx%d, the camera %dx%d\n",
                   static_cast<long long>(frame.index), image.width(), image.height(),
                   cam.width(), cam.height());
      return kExitData;
    }
    double ts = frame.timestamp_s;
    if (!(ts > last_timestamp)) ts = last_timestamp + 1e-6;  // the filter needs increasing time
    last_timestamp = ts;

    const std::uint64_t t0 = NowNs();
    const double c0 = ThreadCpuS();
    const Status ts_status = g_tracker.Process(image);
    const double c1 = ThreadCpuS();
    if (!ts_status.ok()) {
      std::fprintf(stderr, "rbslam_mono: tracker failed on frame %lld: %s\n",
                   static_cast<long long>(frame.index), ts_status.str());
      return kExitData;
    }
    obs.clear();
    int fresh = 0;
    for (const vision::TrackedFeature& f : g_tracker.features()) {
      if (obs.size() >= static_cast<std::size_t>(Config::kMaxFeatures)) break;
      obs.push_back({f.id, f.pixel});
      if (f.age == 0) ++fresh;
    }
    const Status fs =
        g_slam.AddFrame(Span<const TrackObservation>(obs.data(), obs.size()), ts);
    const double c2 = ThreadCpuS();
    const std::uint64_t t1 = NowNs();
    cpu_track += c1 - c0;
    cpu_filter += c2 - c1;
    const MonoSlamTelemetry& tel = g_slam.telemetry();
    if (tel.initialised) ever_initialised = true;
    // The filter drops its particles when it re-initialises after a loss (until the new
    // segment initialises, nothing can be copied out): keep the best particle's trajectory and
    // map as of its last successful key frame.
    if (fs.ok() && tel.keyframe && g_slam.has_map()) Snapshot(&snap);
    FrameLog fl;
    fl.frame = frame.index;
    fl.timestamp_s = ts;
    fl.tracks = static_cast<int>(obs.size());
    fl.new_tracks = fresh;
    fl.keyframe = tel.keyframe;
    fl.status = fs;
    fl.tel = tel;
    fl.ms = 1e-6 * static_cast<double>(t1 - t0);
    if (!fs.ok()) {
      ++kf_failures;
    }
    log.push_back(fl);
    ++frames;
    window_ms += fl.ms;
    ++window_frames;
    const auto now = std::chrono::steady_clock::now();
    if (!o.quiet && (now - last_print > std::chrono::seconds(1))) {
      std::fprintf(stderr,
                   "frame %lld%s%s  kf %u  seg %u  hyp %d  Neff %.1f  lm %d  fail %u  %s  "
                   "%.1f ms/frame\n",
                   static_cast<long long>(frame.index), total > 0 ? "/" : "",
                   total > 0 ? std::to_string(total).c_str() : "", tel.keyframes, tel.segments,
                   tel.hypotheses, static_cast<double>(tel.neff), tel.landmarks, kf_failures,
                   fs.str(), window_ms / window_frames);
      last_print = now;
      window_ms = 0;
      window_frames = 0;
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (frames == 0) {
    std::fprintf(stderr, "rbslam_mono: no frame read from '%s'\n", o.path.c_str());
    return kExitData;
  }
  WriteTelemetry(o.out + "/telemetry.csv", log);

  // Key-frame statistics.
  int kf_ok = 0, kf_failed = 0;
  int fail_notfound = 0, fail_degenerate = 0, fail_other = 0;
  for (const FrameLog& l : log) {
    if (l.status.ok()) {
      if (l.keyframe) ++kf_ok;
    } else {
      ++kf_failed;
      if (l.status.code() == StatusCode::kNotFound) ++fail_notfound;
      else if (l.status.code() == StatusCode::kDegenerate) ++fail_degenerate;
      else ++fail_other;
    }
  }
  const MonoSlamTelemetry& tel = g_slam.telemetry();
  std::printf("frames %lld (read errors %lld), key frames %u, segments %u, failed key frames %d "
              "(NotFound %d, Degenerate %d, other %d)\n",
              static_cast<long long>(frames), static_cast<long long>(read_errors), tel.keyframes,
              tel.segments, kf_failed, fail_notfound, fail_degenerate, fail_other);
  const double fps_all = static_cast<double>(frames) / wall_s;
  const double fps_proc = static_cast<double>(frames) / (cpu_track + cpu_filter);
  std::printf("time: wall %.2f s (%.1f fps with decoding), tracker %.2f s + filter %.2f s CPU "
              "(%.1f fps, one core; %.2f ms/frame tracker, %.2f ms/frame filter)\n",
              wall_s, fps_all, cpu_track, cpu_filter, fps_proc,
              1e3 * cpu_track / static_cast<double>(frames),
              1e3 * cpu_filter / static_cast<double>(frames));
  if (!ever_initialised || snap.best < 0) {
    std::fprintf(stderr,
                 "rbslam_mono: tracking never initialised (no map after %lld frames; last "
                 "status %s, %d tracks common with the first key frame; see %s/telemetry.csv)\n",
                 static_cast<long long>(frames), tel.last_status.str(), tel.matches,
                 o.out.c_str());
    return kExitNoInit;
  }

  // Results of the best particle.
  if (g_slam.has_map()) Snapshot(&snap);  // else: the last successful key frame's
  const int best = snap.best;
  const std::vector<KeyframePoint>& kfs = snap.keyframes;
  const std::vector<LandmarkPoint>& lms = snap.landmarks;
  if (!g_slam.has_map()) {
    std::printf("note: the filter was re-initialising at the end; results as of its last "
                "successful key frame\n");
  }
  std::vector<mono_eval::StampedPose> est;
  for (const KeyframePoint& k : kfs) est.push_back(ToEval(k));
  const char* comment =
      "rbslam_mono: key frames of the best particle (camera-to-world, world = first key frame, "
      "arbitrary scale); non-key frames are not localised by the filter";
  bool write_ok = WriteTum(o.out + "/trajectory.txt", est, comment);
  write_ok = WriteTum(o.out + "/keyframes.txt", est, comment) && write_ok;
  write_ok = WritePly(o.out + "/landmarks.ply", lms) && write_ok;
  std::uint32_t segments_in_path = 0;
  for (std::size_t k = 0; k < kfs.size(); ++k) {
    if (k == 0 || kfs[k].segment != kfs[k - 1].segment) ++segments_in_path;
  }
  std::printf("best particle %d: %zu key frames (%u segments), %zu landmarks\n", best,
              kfs.size(), segments_in_path, lms.size());

  // Evaluation against the ground truth.
  mono_eval::Plot plot;
  mono_eval::PlotOptions po;
  po.title = "rbslam_mono: " + in.name + " " + std::to_string(cam.width()) + "x" +
             std::to_string(cam.height()) + ", " + std::to_string(o.particles) + " particles";
  if (in.gt_camera_axes || in.gt.empty()) {  // camera axes: x right, y down, z forward
    po.top_axes[0] = 0;
    po.top_axes[1] = 2;
    po.side_axes[0] = 2;
    po.side_axes[1] = 1;
    po.side_flip[1] = true;
    po.top_name = "top view";
    po.side_name = "side view";
  }
  mono_eval::Sim3 S;  // estimate -> plot frame
  bool aligned = false;
  if (!in.gt.empty()) {
    std::vector<mono_eval::StampedPose> gt;
    for (const port_file::StampedPose& p : in.gt) gt.push_back({p.timestamp_s, p.world_T_camera});
    mono_eval::EvalOptions eo;
    mono_eval::EvalResult er;
    std::string err;
    const Status es = mono_eval::Evaluate(gt, est, eo, &er, &err);
    mono_eval::PlotPath gp;
    for (const auto& p : gt) gp.positions.push_back(p.world_T_body.translation());
    gp.label = "ground truth";
    gp.color = "#2ca02c";
    gp.dashed = true;
    plot.paths.push_back(gp);
    if (es.ok()) {
      aligned = true;
      S = er.alignment.gt_S_est;
      std::printf("ATE (Sim(3), %zu key frames): rmse %.2f cm = %.2f %% of the %.3f m path "
                  "(mean %.2f cm, max %.2f cm), scale %.4f\n",
                  er.ate.count, 100 * er.ate.rmse_m, er.ate.rmse_percent, er.ate.path_length_m,
                  100 * er.ate.mean_m, 100 * er.ate.max_m, S.scale);
      std::printf("RPE (consecutive key frames, %zu pairs): trans rmse %.2f cm, rot rmse %.2f deg\n",
                  er.rpe.count, 100 * er.rpe.trans_rmse_m, er.rpe.rot_rmse_rad * 180.0 / M_PI);
      char cap[256];
      std::snprintf(cap, sizeof cap, "ATE %.2f cm = %.2f %% of %.2f m (Sim(3), %zu key frames)",
                    100 * er.ate.rmse_m, er.ate.rmse_percent, er.ate.path_length_m,
                    er.ate.count);
      plot.captions.push_back(cap);
    } else {
      std::printf("ATE: not computed (%s)\n", err.c_str());
    }
    if (segments_in_path > 1) {  // each segment has its own scale: each one alone
      for (std::size_t b = 0; b < kfs.size();) {
        std::size_t e = b + 1;
        while (e < kfs.size() && kfs[e].segment == kfs[b].segment) ++e;
        std::vector<mono_eval::StampedPose> seg(est.begin() + static_cast<long>(b),
                                                est.begin() + static_cast<long>(e));
        mono_eval::EvalResult sr;
        std::string serr;
        if (mono_eval::Evaluate(gt, seg, eo, &sr, &serr).ok()) {
          std::printf("  segment %u alone (%zu key frames, frames %u..%u): ATE rmse %.2f cm = "
                      "%.2f %% of its %.3f m path\n",
                      kfs[b].segment, sr.ate.count, kfs[b].frame, kfs[e - 1].frame,
                      100 * sr.ate.rmse_m, sr.ate.rmse_percent, sr.ate.path_length_m);
        } else {
          std::printf("  segment %u (frames %u..%u): ATE not computed (%s)\n", kfs[b].segment,
                      kfs[b].frame, kfs[e - 1].frame, serr.c_str());
        }
        b = e;
      }
    }
  } else {
    std::printf("ATE: no ground truth for this input\n");
  }
  {
    char cap[256];
    std::snprintf(cap, sizeof cap, "%lld frames, %u key frames, %u segments, %d failed, %.1f fps",
                  static_cast<long long>(frames), tel.keyframes, tel.segments, kf_failed,
                  fps_proc);
    plot.captions.push_back(cap);
  }
  mono_eval::PlotPath ep;
  for (const auto& p : est) ep.positions.push_back(S * p.world_T_body.translation());
  ep.label = aligned ? "estimate (key frames, Sim(3)-aligned)" : "estimate (key frames)";
  ep.color = "#d62728";
  plot.paths.push_back(ep);
  mono_eval::PlotPoints lp;
  const Mat3d sr = S.scale * S.rotation;
  // The plot leaves out far outliers (beyond 3x the median distance from the key frames'
  // centroid) so that they do not shrink the picture; landmarks.ply keeps every landmark.
  Vec3d centroid = Vec3d::Zero();
  for (const Vec3d& p : ep.positions) centroid += p;
  if (!ep.positions.empty()) centroid /= static_cast<double>(ep.positions.size());
  std::vector<double> dist;
  for (const LandmarkPoint& l : lms) dist.push_back((S * l.world_p.cast<double>() - centroid).norm());
  double limit = 1e300;
  if (!dist.empty()) {
    std::vector<double> sorted = dist;
    std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2),
                     sorted.end());
    limit = 3.0 * sorted[sorted.size() / 2];
  }
  std::size_t left_out = 0;
  for (std::size_t k = 0; k < lms.size(); ++k) {
    if (!(dist[k] <= limit)) {
      ++left_out;
      continue;
    }
    lp.positions.push_back(S * lms[k].world_p.cast<double>());
    lp.covariances.push_back(sr * lms[k].covariance.Full().cast<double>() * sr.transpose());
  }
  lp.label = "landmarks (best particle)";
  if (left_out > 0) {
    plot.captions.push_back(std::to_string(left_out) +
                            " far landmarks (> 3x the median distance) not drawn");
  }
  lp.radius_px = 1.5;
  if (!lp.positions.empty()) plot.points.push_back(lp);
  std::string err;
  po.draw_ellipses = false;
  const Status ps = mono_eval::WriteSvgPlot((o.out + "/map.svg").c_str(), plot, po, &err);
  if (!ps.ok()) {
    std::fprintf(stderr, "rbslam_mono: map.svg: %s\n", err.c_str());
    write_ok = false;
  }
  std::printf("wrote %s/{trajectory.txt,keyframes.txt,landmarks.ply,map.svg,telemetry.csv}\n",
              o.out.c_str());
  return write_ok ? kExitOk : kExitData;
}
