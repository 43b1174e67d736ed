#include "rbslam/port_file/tsukuba_source.h"

#include <sys/stat.h>

#include <cmath>
#include <cstdio>

namespace rbslam::port_file {

PinholeCamera<float> TsukubaCamera() {
  return PinholeCamera<float>::Create(615.0f, 615.0f, 320.0f, 240.0f, 640, 480).value();
}

Status TsukubaSource::Open(const char* folder, int downsample, double frame_period_s) {
  const std::string dir = folder != nullptr ? folder : "";
  groundtruth_path_ = dir + "/groundtruth.txt";
  RBSLAM_TRY(Reset(dir.c_str(), downsample));
  ReadError& error = mutable_error();
  if (!(frame_period_s > 0.0) || !std::isfinite(frame_period_s)) {
    return error.Set(Status::InvalidArgument(), 0, "frame period %g s", frame_period_s);
  }
  frame_period_s_ = frame_period_s;
  constexpr int kMaxFrames = 100000;  // frame_%05d
  for (int i = 0; i < kMaxFrames; ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "/frame_%05d.jpg", i);
    std::string path = dir + name;
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) break;
    Add(std::move(path), static_cast<double>(i) * frame_period_s, 0);
  }
  if (frame_count() == 0) return error.Set(Status::NotFound(), 0, "no frame_00000.jpg");
  return SetFullResolutionCamera(TsukubaCamera());
}

Status TsukubaSource::ReadGroundTruth(std::vector<StampedPose>* poses,
                                      std::vector<TsukubaRawPose>* raw) {
  return ReadTsukubaGroundTruth(groundtruth_path_.c_str(), poses, &mutable_error(),
                                frame_period_s_, raw);
}

}  // namespace rbslam::port_file
