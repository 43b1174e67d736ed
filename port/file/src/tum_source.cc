#include "rbslam/port_file/tum_source.h"

#include "text_table.h"

namespace rbslam::port_file {

Status TumSource::Open(const char* folder, int downsample, const char* list_name) {
  folder_ = folder != nullptr ? folder : "";
  const std::string list = folder_ + "/" + (list_name != nullptr ? list_name : "rgb.txt");
  groundtruth_path_ = folder_ + "/groundtruth.txt";
  RBSLAM_TRY(Reset(list.c_str(), downsample));
  ReadError& error = mutable_error();
  std::vector<std::string> paths;
  std::vector<double> stamps;
  std::vector<std::uint32_t> lines;
  const Status listed = internal::ForEachDataLine(
      list_path().c_str(), &error, [&](const char* line, std::uint32_t n, ReadError* e) {
        const internal::Fields f(line, '\0');
        if (f.size() != 2) {
          return e->Set(Status::DataLoss(), n, "%zu fields, want 2 (timestamp path)", f.size());
        }
        double t = 0.0;
        if (!internal::ParseDouble(f[0], &t)) {
          return e->Set(Status::DataLoss(), n, "timestamp '%.24s' is not a finite number", f[0]);
        }
        if (!stamps.empty() && t < stamps.back()) {
          return e->Set(Status::DataLoss(), n, "timestamp %.9g before the previous %.9g", t,
                        stamps.back());
        }
        paths.push_back(f[1][0] == '/' ? std::string(f[1]) : folder_ + "/" + f[1]);
        stamps.push_back(t);
        lines.push_back(n);
        return Status::Ok();
      });
  if (!listed.ok()) return listed;
  if (paths.empty()) return error.Set(Status::NotFound(), 0, "no frame listed");
  for (std::size_t i = 0; i < paths.size(); ++i) Add(std::move(paths[i]), stamps[i], lines[i]);
  return Status::Ok();
}

Status TumSource::ReadGroundTruth(std::vector<StampedPose>* poses) {
  return ReadTumTrajectory(groundtruth_path_.c_str(), poses, &mutable_error());
}

}  // namespace rbslam::port_file
