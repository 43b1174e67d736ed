// TumSource: a TUM RGB-D benchmark sequence folder: `rgb.txt` lists the colour frames, one
// `timestamp path` line each (path relative to the folder, e.g. `rgb/1305031102.175304.png`;
// '#' lines and blank lines skipped; timestamps [s] must not decrease); `groundtruth.txt` holds
// `timestamp tx ty tz qx qy qz qw` camera-to-world poses (ReadTumTrajectory). The benchmark's
// intrinsics depend on the sensor (freiburg1/2/3), so Camera() is NotFound unless SetCamera()
// was called (at the delivered resolution: use ScaleForDownsample()).
// Open(): Unavailable (no list file), DataLoss (bad row: file:line), NotFound (no frame).
// Size: see ImageSequenceSource.
#pragma once

#include <vector>

#include "rbslam/port_file/image_sequence.h"
#include "rbslam/port_file/trajectory_reader.h"

namespace rbslam::port_file {

class TumSource : public ImageSequenceSource {
 public:
  /// `list_name`: the list inside `folder` (rgb.txt; depth.txt lists 16-bit depth PNGs, which
  /// would be scaled to 8 bits: not useful).
  Status Open(const char* folder, int downsample = 1, const char* list_name = "rgb.txt");
  /// The folder's groundtruth.txt (world_T_camera).
  Status ReadGroundTruth(std::vector<StampedPose>* poses);

 private:
  std::string folder_;
  std::string groundtruth_path_;
};

}  // namespace rbslam::port_file
