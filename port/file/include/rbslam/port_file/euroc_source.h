// EuRoC MAV / ASL data-set layout: <root>/mav0/ (or <root> itself when it is the mav0 folder):
//   <cam>/data.csv      `#timestamp [ns],filename` (images in <cam>/data/<filename>)
//   <cam>/sensor.yaml   T_BS (cam to body, 4x4 row-major `data: [...]`), rate_hz,
//                       resolution [w, h], camera_model pinhole, intrinsics [fu, fv, cu, cv],
//                       distortion_model radial-tangential, distortion_coefficients
//                       [k1, k2, p1, p2]
//   imu0/data.csv       `#timestamp [ns], w_RS_S_x [rad s^-1], w_RS_S_y, w_RS_S_z,
//                       a_RS_S_x [m s^-2], a_RS_S_y, a_RS_S_z`
//   state_groundtruth_estimate0/data.csv  world_T_body (ReadEurocGroundTruth)
// EurocSource: the camera's frames, timestamps ns * 1e-9 [s] (not decreasing); Camera() from
// sensor.yaml, scaled for downsampling (image_sequence.h). EurocImuReader streams the IMU file.
// Errors: Unavailable (missing file), DataLoss (bad row / yaml entry, with file:line), NotFound
// (no frame; end of the IMU stream).
// Size: EurocSource see ImageSequenceSource; EurocImuReader ~16 KB (its LineReader).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rbslam/geometry/se3.h"
#include "rbslam/port_file/image_sequence.h"
#include "rbslam/port_file/line_reader.h"
#include "rbslam/port_file/trajectory_reader.h"

namespace rbslam::port_file {

/// What sensor.yaml says about one camera.
struct EurocCameraInfo {
  PinholeCamera<float> camera;  ///< full resolution, radial-tangential distortion (k3 = 0)
  Se3d body_T_camera;           ///< T_BS: camera to IMU body; translation [m]
  double rate_hz = 0.0;         ///< [Hz] (0 when absent)
};

/// Parses a camera sensor.yaml (the subset above). DataLoss with file:line on a bad entry or a
/// missing intrinsics / resolution / T_BS; a camera_model other than pinhole or a distortion
/// model other than radial-tangential is DataLoss too.
Status ReadEurocSensorYaml(const TextSource& source, EurocCameraInfo* info, ReadError* error);

class EurocSource : public ImageSequenceSource {
 public:
  /// `camera`: "cam0" or "cam1".
  Status Open(const char* root, int downsample = 1, const char* camera = "cam0");
  [[nodiscard]] const EurocCameraInfo& camera_info() const { return info_; }  ///< full res
  /// mav0/state_groundtruth_estimate0/data.csv as world_T_body.
  Status ReadGroundTruth(std::vector<StampedPose>* world_T_body);
  /// The same, composed with T_BS: world_T_camera = world_T_body * body_T_camera.
  Status ReadCameraGroundTruth(std::vector<StampedPose>* world_T_camera);
  /// mav0/imu0/data.csv.
  [[nodiscard]] const std::string& imu_path() const { return imu_path_; }

 private:
  std::string mav0_;
  std::string yaml_path_;
  std::string groundtruth_path_;
  std::string imu_path_;
  EurocCameraInfo info_;
};

struct ImuSample {
  double timestamp_s = 0.0;              ///< [s]
  std::int64_t timestamp_ns = 0;         ///< [ns] as written
  Vec3d gyro_rad_s = Vec3d::Zero();      ///< w_RS_S, body angular rate in body axes [rad/s]
  Vec3d accel_m_s2 = Vec3d::Zero();      ///< a_RS_S, specific force in body axes [m/s^2]
  std::uint32_t line = 0;                ///< 1-based line in the file
};

/// Streams imu0/data.csv one sample at a time (timestamps strictly increasing).
class EurocImuReader {
 public:
  Status Open(const TextSource& source);
  /// Next sample; NotFound at the end; DataLoss on a bad row (error() has file:line).
  Status Next(ImuSample* out);
  [[nodiscard]] const ReadError& error() const { return lines_.error(); }

 private:
  LineReader lines_;
  std::int64_t last_ns_ = INT64_MIN;
};

/// Reads a whole IMU file.
Status ReadEurocImu(const TextSource& source, std::vector<ImuSample>* samples, ReadError* error);

}  // namespace rbslam::port_file
