// Optional OpenCV baseline (compiled only when CMake finds OpenCV): cv::findEssentialMat
// (Nister's 5-point inside RANSAC, or MAGSAC++ with cv::USAC_MAGSAC) + cv::recoverPose, wrapped behind a plain interface so the
// rest of the example stays free of OpenCV types and of C++ exceptions.
#pragma once

#include <cstddef>

#include "rbslam/geometry/so3.h"
#include "rbslam/geometry/types.h"

namespace rbslam::examples {

struct FivePointOptions {
  double probability = 0.999;  ///< RANSAC confidence [-]
  double threshold_px = 1.0;   ///< inlier threshold (distance to the epipolar line) [px]
  bool magsac = false;         ///< cv::USAC_MAGSAC (MAGSAC++) instead of cv::RANSAC [-]
};

/// True if this OpenCV has cv::USAC_MAGSAC (4.5 and later).
bool OpenCvHasMagsac();

/// Relative pose from pixel matches with intrinsics (fx, fy, cx, cy), in rbslam's convention
/// X1 = R X2 + t. Returns false if OpenCV found no pose (or threw). `inliers` (optional)
/// receives the number of matches recoverPose kept.
bool OpenCvFivePoint(const Vec2f* pixel1, const Vec2f* pixel2, std::size_t n, double fx,
                     double fy, double cx, double cy, const FivePointOptions& options,
                     So3f* camera1_R_camera2, Vec3f* camera1_t_camera2,
                     std::size_t* inliers = nullptr);

/// OpenCV's version string ("4.6.0").
const char* OpenCvVersion();

}  // namespace rbslam::examples
