// rbslam_mono: opening the input (a file sequence or a camera) and its ground truth.
#include <cerrno>
#include <sys/stat.h>

#include "mono_cli.h"
#include "rbslam/port_file/euroc_source.h"
#include "rbslam/port_file/folder_source.h"
#include "rbslam/port_file/image_resize.h"
#include "rbslam/port_file/tsukuba_source.h"
#include "rbslam/port_file/tum_source.h"
#ifdef RBSLAM_MONO_HAVE_V4L2
#include "rbslam/port_v4l2/v4l2_camera.h"
#endif

namespace rbslam::mono_cli {
namespace {

const char* StatusName(Status s) { return s.str(); }

Result<PinholeCamera<float>> FlagCamera(const Options& o, std::int32_t w, std::int32_t h) {
  return PinholeCamera<float>::Create(static_cast<float>(o.fx), static_cast<float>(o.fy),
                                      static_cast<float>(o.cx), static_cast<float>(o.cy), w, h,
                                      o.distortion);
}

}  // namespace

int OpenInput(const Options& o, InputData* in) {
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
      if (o.gyro) {
        port_file::ReadError e;
        const Status is = port_file::ReadEurocImu(s->imu_path().c_str(), &in->imu, &e);
        if (!is.ok() || in->imu.size() < 2) {
          return fail("--gyro: cannot read the IMU of", e, is.ok() ? Status::NotFound() : is);
        }
        in->body_R_camera = s->camera_info().body_T_camera.rotation().matrix();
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


bool IntegrateGyro(const std::vector<port_file::ImuSample>& imu, const Mat3d& body_R_camera,
                   double t0, double t1, std::size_t* cursor, So3f* out) {
  if (imu.size() < 2 || !(t1 >= t0) || t0 < imu.front().timestamp_s || t1 > imu.back().timestamp_s) {
    return false;
  }
  std::size_t i = *cursor < imu.size() ? *cursor : 0;
  if (imu[i].timestamp_s > t0) i = 0;
  while (i + 1 < imu.size() && imu[i + 1].timestamp_s <= t0) ++i;
  *cursor = i;
  // body(t0)_R_body(t1): the rate of sample i holds over [t_i, t_i+1).
  So3d body;
  double t = t0;
  while (t < t1 && i + 1 < imu.size()) {
    const double end = imu[i + 1].timestamp_s < t1 ? imu[i + 1].timestamp_s : t1;
    body = body * So3d::Exp(imu[i].gyro_rad_s * (end - t));
    t = end;
    if (end >= imu[i + 1].timestamp_s) ++i;
  }
  const So3d body_R_cam = So3d::FromMatrix(body_R_camera);
  *out = (body_R_cam.Inverse() * body * body_R_cam).cast<float>();
  return true;
}

}  // namespace rbslam::mono_cli
