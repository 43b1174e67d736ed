#include "rbslam/port_file/euroc_source.h"

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "text_table.h"

namespace rbslam::port_file {
namespace {

using internal::Fields;
using internal::ParseDouble;
using internal::ParseInt64;

bool IsFile(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

/// A `key: [a, b, ...]` list of the yaml, possibly over several lines.
struct YamlList {
  std::string text;       ///< between '[' and ']'
  std::uint32_t line = 0; ///< where the key was (0: absent)
  bool closed = false;    ///< ']' seen
};

Status ParseList(const YamlList& list, const char* key, std::size_t want, double* out,
                 ReadError* error) {
  if (list.line == 0) return error->Set(Status::DataLoss(), 0, "no '%s' entry", key);
  if (!list.closed) return error->Set(Status::DataLoss(), list.line, "'%s': no closing ']'", key);
  const Fields f(list.text.c_str(), ',');
  if (f.size() != want) {
    return error->Set(Status::DataLoss(), list.line, "'%s': %zu numbers, want %zu", key,
                      f.size(), want);
  }
  for (std::size_t i = 0; i < want; ++i) {
    if (!ParseDouble(f[i], &out[i])) {
      return error->Set(Status::DataLoss(), list.line, "'%s': item %zu ('%.16s') is not a number",
                        key, i + 1, f[i]);
    }
  }
  return Status::Ok();
}

/// The scalar text after `key:` (trimmed).
std::string Scalar(const char* rest) {
  while (*rest == ' ' || *rest == '\t') ++rest;
  std::string s(rest);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.pop_back();
  return s;
}

}  // namespace

Status ReadEurocSensorYaml(const TextSource& source, EurocCameraInfo* info, ReadError* error) {
  ReadError local;
  if (error == nullptr) error = &local;
  YamlList intrinsics, distortion, resolution, t_bs;
  YamlList* open_list = nullptr;
  std::string camera_model, distortion_model, rate;
  std::uint32_t camera_model_line = 0, distortion_model_line = 0, rate_line = 0;
  bool in_t_bs = false;
  const Status listed = internal::ForEachDataLine(source, error, [&](const char* raw, std::uint32_t n,
                                                       ReadError* e) {
    std::string line(raw);
    const std::size_t hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    if (open_list != nullptr) {  // continuation of a multi-line list
      if (line.find(':') != std::string::npos) {  // a new key: the list was never closed
        return e->Set(Status::DataLoss(), open_list->line, "list has no closing ']'");
      }
      const std::size_t close = line.find(']');
      open_list->text += ' ';
      open_list->text += line.substr(0, close);
      if (close != std::string::npos) {
        open_list->closed = true;
        open_list = nullptr;
      }
      return Status::Ok();
    }
    const bool indented = !line.empty() && (line[0] == ' ' || line[0] == '\t');
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) return Status::Ok();
    std::size_t key_begin = line.find_first_not_of(" \t");
    const std::string key = line.substr(key_begin, colon - key_begin);
    const char* rest = line.c_str() + colon + 1;
    if (!indented) in_t_bs = key == "T_BS";
    YamlList* list = nullptr;
    if (!indented && key == "intrinsics") list = &intrinsics;
    if (!indented && key == "distortion_coefficients") list = &distortion;
    if (!indented && key == "resolution") list = &resolution;
    if (indented && in_t_bs && key == "data") list = &t_bs;
    if (list != nullptr) {
      if (list->line != 0) return e->Set(Status::DataLoss(), n, "'%s' given twice", key.c_str());
      const char* open = std::strchr(rest, '[');
      if (open == nullptr) return e->Set(Status::DataLoss(), n, "'%s': no '[' list", key.c_str());
      list->line = n;
      const char* close = std::strchr(open, ']');
      list->text.assign(open + 1, close != nullptr ? close : open + std::strlen(open));
      list->closed = close != nullptr;
      if (!list->closed) open_list = list;
      return Status::Ok();
    }
    if (!indented && key == "camera_model") {
      camera_model = Scalar(rest);
      camera_model_line = n;
    } else if (!indented && key == "distortion_model") {
      distortion_model = Scalar(rest);
      distortion_model_line = n;
    } else if (!indented && key == "rate_hz") {
      rate = Scalar(rest);
      rate_line = n;
    }
    return Status::Ok();
  });
  if (!listed.ok()) return listed;
  double k[4] = {}, d[4] = {}, res[2] = {}, t[16] = {};
  RBSLAM_TRY(ParseList(intrinsics, "intrinsics", 4, k, error));
  RBSLAM_TRY(ParseList(resolution, "resolution", 2, res, error));
  RBSLAM_TRY(ParseList(t_bs, "T_BS data", 16, t, error));
  d[0] = d[1] = d[2] = d[3] = 0.0;
  if (distortion.line != 0) RBSLAM_TRY(ParseList(distortion, "distortion_coefficients", 4, d, error));
  if (camera_model_line != 0 && camera_model != "pinhole") {
    return error->Set(Status::DataLoss(), camera_model_line, "camera_model '%.32s' (not pinhole)",
                      camera_model.c_str());
  }
  if (distortion_model_line != 0 && distortion_model != "radial-tangential") {
    return error->Set(Status::DataLoss(), distortion_model_line,
                      "distortion_model '%.32s' (not radial-tangential)", distortion_model.c_str());
  }
  double rate_hz = 0.0;
  if (rate_line != 0 && (!ParseDouble(rate.c_str(), &rate_hz) || rate_hz < 0.0)) {
    return error->Set(Status::DataLoss(), rate_line, "rate_hz '%.24s'", rate.c_str());
  }
  if (!(res[0] >= 1.0 && res[0] <= kMaxImageSide && res[1] >= 1.0 && res[1] <= kMaxImageSide) ||
      res[0] != std::floor(res[0]) || res[1] != std::floor(res[1])) {
    return error->Set(Status::DataLoss(), resolution.line, "resolution %g x %g", res[0], res[1]);
  }
  for (double v : k) {
    if (!(std::fabs(v) < 1e7)) return error->Set(Status::DataLoss(), intrinsics.line, "intrinsic %g", v);
  }
  for (double v : d) {
    if (!(std::fabs(v) < 1e3)) {
      return error->Set(Status::DataLoss(), distortion.line, "distortion coefficient %g", v);
    }
  }
  RadTanDistortion<float> dist;
  dist.k1 = static_cast<float>(d[0]);
  dist.k2 = static_cast<float>(d[1]);
  dist.p1 = static_cast<float>(d[2]);
  dist.p2 = static_cast<float>(d[3]);
  Result<PinholeCamera<float>> cam = PinholeCamera<float>::Create(
      static_cast<float>(k[0]), static_cast<float>(k[1]), static_cast<float>(k[2]),
      static_cast<float>(k[3]), static_cast<std::int32_t>(res[0]), static_cast<std::int32_t>(res[1]),
      dist);
  if (!cam.ok()) {
    return error->Set(Status::DataLoss(), intrinsics.line, "invalid intrinsics [%g, %g, %g, %g]",
                      k[0], k[1], k[2], k[3]);
  }
  Mat3d r;
  for (int i = 0; i < 9; ++i) r(i / 3, i % 3) = t[(i / 3) * 4 + i % 3];
  const double orth = (r * r.transpose() - Mat3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orth <= 1e-3) || !(std::fabs(r.determinant() - 1.0) <= 1e-3) || t[12] != 0.0 ||
      t[13] != 0.0 || t[14] != 0.0 || t[15] != 1.0) {
    return error->Set(Status::DataLoss(), t_bs.line, "T_BS is not a rigid transform");
  }
  info->camera = cam.value();
  info->body_T_camera = Se3d(So3<double>::FromMatrix(r), Vec3d(t[3], t[7], t[11]));
  info->rate_hz = rate_hz;
  return Status::Ok();
}

Status EurocSource::Open(const char* root, int downsample, const char* camera) {
  const std::string base = root != nullptr ? root : "";
  const std::string cam = camera != nullptr ? camera : "cam0";
  mav0_ = IsFile(base + "/mav0/" + cam + "/data.csv") ? base + "/mav0" : base;
  const std::string list = mav0_ + "/" + cam + "/data.csv";
  yaml_path_ = mav0_ + "/" + cam + "/sensor.yaml";
  groundtruth_path_ = mav0_ + "/state_groundtruth_estimate0/data.csv";
  imu_path_ = mav0_ + "/imu0/data.csv";
  RBSLAM_TRY(Reset(list.c_str(), downsample));
  ReadError& error = mutable_error();
  EurocCameraInfo info;
  {
    ReadError e;
    const Status s = ReadEurocSensorYaml(yaml_path_.c_str(), &info, &e);
    if (!s.ok()) {
      error = e;  // e.file is yaml_path_
      return s;
    }
  }
  const std::string images = mav0_ + "/" + cam + "/data/";
  std::vector<std::string> paths;
  std::vector<double> stamps;
  std::vector<std::uint32_t> lines;
  std::int64_t last_ns = -1;
  const Status listed = internal::ForEachDataLine(
      list_path().c_str(), &error, [&](const char* line, std::uint32_t n, ReadError* e) {
        const Fields f(line, ',');
        if (f.size() != 2 || f[1][0] == '\0') {
          return e->Set(Status::DataLoss(), n, "%zu fields, want 2 (timestamp [ns],filename)",
                        f.size());
        }
        std::int64_t ns = 0;
        if (!ParseInt64(f[0], &ns) || ns < 0) {
          return e->Set(Status::DataLoss(), n, "timestamp '%.24s' is not a count of ns", f[0]);
        }
        if (ns < last_ns) {
          return e->Set(Status::DataLoss(), n, "timestamp %lld ns before the previous %lld",
                        static_cast<long long>(ns), static_cast<long long>(last_ns));
        }
        last_ns = ns;
        paths.push_back(images + f[1]);
        stamps.push_back(static_cast<double>(ns) * 1e-9);
        lines.push_back(n);
        return Status::Ok();
      });
  if (!listed.ok()) return listed;
  if (paths.empty()) return error.Set(Status::NotFound(), 0, "no frame listed");
  for (std::size_t i = 0; i < paths.size(); ++i) Add(std::move(paths[i]), stamps[i], lines[i]);
  info_ = info;
  return SetFullResolutionCamera(info.camera);
}

Status EurocSource::ReadGroundTruth(std::vector<StampedPose>* world_T_body) {
  return ReadEurocGroundTruth(groundtruth_path_.c_str(), world_T_body, &mutable_error());
}

Status EurocSource::ReadCameraGroundTruth(std::vector<StampedPose>* world_T_camera) {
  std::vector<StampedPose> poses;
  RBSLAM_TRY(ReadGroundTruth(&poses));
  for (StampedPose& p : poses) p.world_T_camera = p.world_T_camera * info_.body_T_camera;
  *world_T_camera = std::move(poses);
  return Status::Ok();
}

Status EurocImuReader::Open(const TextSource& source) {
  last_ns_ = INT64_MIN;
  return lines_.Open(source);
}

Status EurocImuReader::Next(ImuSample* out) {
  for (;;) {
    RBSLAM_TRY(lines_.Next());
    const char* line = lines_.line();
    while (*line == ' ' || *line == '\t') ++line;
    if (*line == '\0' || *line == '#' || *line == '\r') continue;
    ReadError& e = lines_.error();
    const std::uint32_t n = lines_.line_number();
    const Fields f(line, ',');
    if (f.size() != 7) {
      return e.Set(Status::DataLoss(), n, "%zu fields, want 7 (timestamp, w xyz, a xyz)",
                   f.size());
    }
    std::int64_t ns = 0;
    if (!ParseInt64(f[0], &ns) || ns < 0) {
      return e.Set(Status::DataLoss(), n, "timestamp '%.24s' is not a count of ns", f[0]);
    }
    if (ns <= last_ns_) {
      return e.Set(Status::DataLoss(), n, "timestamp %lld ns not after the previous %lld",
                   static_cast<long long>(ns), static_cast<long long>(last_ns_));
    }
    double v[6] = {};
    for (std::size_t i = 0; i < 6; ++i) {
      if (!ParseDouble(f[i + 1], &v[i])) {
        return e.Set(Status::DataLoss(), n, "field %zu ('%.24s') is not a finite number", i + 2,
                     f[i + 1]);
      }
    }
    last_ns_ = ns;
    out->timestamp_ns = ns;
    out->timestamp_s = static_cast<double>(ns) * 1e-9;
    out->gyro_rad_s = Vec3d(v[0], v[1], v[2]);
    out->accel_m_s2 = Vec3d(v[3], v[4], v[5]);
    out->line = n;
    return Status::Ok();
  }
}

Status ReadEurocImu(const TextSource& source, std::vector<ImuSample>* samples, ReadError* error) {
  auto reader = std::make_unique<EurocImuReader>();
  Status st = reader->Open(source);
  if (!st.ok()) {
    if (error != nullptr) *error = reader->error();
    return st;
  }
  std::vector<ImuSample> out;
  ImuSample s;
  while ((st = reader->Next(&s)).ok()) out.push_back(s);
  if (st != Status::NotFound()) {
    if (error != nullptr) *error = reader->error();
    return st;
  }
  if (out.empty()) {
    if (error != nullptr) {
      *error = reader->error();
      return error->Set(Status::NotFound(), 0, "no IMU sample");
    }
    return Status::NotFound();
  }
  if (error != nullptr) error->Clear();
  *samples = std::move(out);
  return Status::Ok();
}

}  // namespace rbslam::port_file
