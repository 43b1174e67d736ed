// Ground-truth / trajectory readers for the image data sets, returning camera-to-world (or
// body-to-world) poses with timestamps, in rbslam's Se3 convention: world_T_camera maps a point
// in camera axes to world axes, p_world = R p_camera + t, with t the camera centre in the world
// [m]. Camera axes are x right, y down, z forward (the pinhole model's).
//
//  * TUM RGB-D groundtruth.txt: `timestamp tx ty tz qx qy qz qw` (the pose of the colour
//    camera's optical centre in the motion-capture world, quaternion Hamilton x y z w). '#'
//    lines and blank lines are skipped.
//  * EuRoC / ASL state_groundtruth_estimate0/data.csv: `#timestamp [ns], p_RS_R_x [m],
//    p_RS_R_y, p_RS_R_z, q_RS_w, q_RS_x, q_RS_y, q_RS_z, ...` (more columns ignored): the IMU
//    body "S" in the world "R", i.e. world_T_body. Compose with the camera's T_BS (sensor.yaml,
//    EurocCameraInfo::body_T_camera) for world_T_camera.
//  * Tsukuba (New Tsukuba Stereo Database, /work/shared/data/tsukuba/groundtruth.txt): one line
//    per frame, `tx ty tz r11 r12 r13 r21 r22 r23 r31 r32 r33`, translation in centimetres,
//    R row-major, relative to the first frame. Convention (checked by the epipolar test in
//    tests/port_file/tsukuba_test.cc on the real frames): the camera centre is (tx, ty, tz) /
//    100 m in the first camera's axes, and the camera-to-world rotation is R_wc = S R S with
//    S = diag(1, -1, -1) (R is written in y-up, z-backward axes). Timestamps: the frame index
//    times `frame_period_s` (the data carry no times).
// Quaternions must have a norm within 1e-2 of 1 and are normalised; rotation matrices must be
// orthonormal within 1e-3 with determinant +1. Timestamps must not decrease.
// Errors: Unavailable (missing file), DataLoss (bad row: file, line and why), NotFound (no pose
// in the file).
#pragma once

#include <cstdint>
#include <vector>

#include "rbslam/base/status.h"
#include "rbslam/geometry/se3.h"
#include "rbslam/port_file/read_error.h"
#include "rbslam/port_file/text_source.h"

namespace rbslam::port_file {

struct StampedPose {
  double timestamp_s = 0.0;  ///< [s]
  Se3d world_T_camera;       ///< camera (or body, EuRoC) to world; translation [m]
  std::uint32_t line = 0;    ///< 1-based line of the file it came from
};

/// One Tsukuba ground-truth line as written.
struct TsukubaRawPose {
  Vec3d t_cm = Vec3d::Zero();      ///< (tx, ty, tz) [cm]
  Mat3d r = Mat3d::Identity();     ///< r11..r33, row-major as written [-]
};

/// The Tsukuba convention above: world_T_camera = (S R S, t / 100) with S = diag(1, -1, -1).
Se3d TsukubaToWorldTCamera(const TsukubaRawPose& raw);

/// Each reader takes a path or TextSource::Memory(bytes, size, name) (text_source.h).
Status ReadTumTrajectory(const TextSource& source, std::vector<StampedPose>* poses,
                         ReadError* error);
/// world_T_body (IMU) from EuRoC's state_groundtruth_estimate0/data.csv.
Status ReadEurocGroundTruth(const TextSource& source, std::vector<StampedPose>* poses,
                            ReadError* error);
/// Tsukuba ground truth converted with TsukubaToWorldTCamera; `raw` (optional) gets the lines
/// as written (for tests of the convention).
Status ReadTsukubaGroundTruth(const TextSource& source, std::vector<StampedPose>* poses,
                              ReadError* error, double frame_period_s = 1.0,
                              std::vector<TsukubaRawPose>* raw = nullptr);

}  // namespace rbslam::port_file
