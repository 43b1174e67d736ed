// TsukubaSource: the New Tsukuba Stereo Database sequence as stored in
// /work/shared/data/tsukuba (see its README): frame_00000.jpg, frame_00001.jpg, ... (colour
// JPEG, 640x480; read while consecutive numbers exist) and groundtruth.txt (one pose per frame;
// ReadTsukubaGroundTruth documents the convention, verified on the real frames by
// tests/port_file/tsukuba_test.cc). Timestamps: index * frame_period_s (the data carry none).
// Camera(): fx = fy = 615, cx = 320, cy = 240 at 640x480 (undistorted), scaled for
// downsampling (image_sequence.h); a frame of another size is DataLoss in Next().
// Open(): NotFound (no frame_00000.jpg), InvalidArgument (downsample, frame period).
// Size: see ImageSequenceSource.
#pragma once

#include <string>
#include <vector>

#include "rbslam/port_file/image_sequence.h"
#include "rbslam/port_file/trajectory_reader.h"

namespace rbslam::port_file {

/// The sequence's intrinsics at full resolution (640x480).
PinholeCamera<float> TsukubaCamera();

class TsukubaSource : public ImageSequenceSource {
 public:
  Status Open(const char* folder, int downsample = 1, double frame_period_s = 1.0);
  /// groundtruth.txt as world_T_camera (timestamps as the frames'); `raw` optional.
  Status ReadGroundTruth(std::vector<StampedPose>* poses,
                         std::vector<TsukubaRawPose>* raw = nullptr);

 private:
  std::string groundtruth_path_;
  double frame_period_s_ = 1.0;
};

}  // namespace rbslam::port_file
