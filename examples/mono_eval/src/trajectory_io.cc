#include "mono_eval/trajectory_io.h"

#include <cstdio>

#include "read_error_text.h"
#include "rbslam/port_file/trajectory_reader.h"

namespace rbslam::mono_eval {

Status ReadTrajectory(const port_file::TextSource& source, TrajectoryFormat format,
                      std::vector<StampedPose>* poses, std::string* error,
                      double frame_period_s) {
  std::vector<port_file::StampedPose> in;
  port_file::ReadError e;
  Status s;
  switch (format) {
    case TrajectoryFormat::kTum: s = port_file::ReadTumTrajectory(source, &in, &e); break;
    case TrajectoryFormat::kEuroc: s = port_file::ReadEurocGroundTruth(source, &in, &e); break;
    case TrajectoryFormat::kTsukuba:
      s = port_file::ReadTsukubaGroundTruth(source, &in, &e, frame_period_s);
      break;
  }
  // port_file's NotFound is "no pose in the file" (the only NotFound its readers return after a
  // clean read): an empty trajectory here.
  if (s == Status::NotFound()) s = Status::Ok();
  // port_file refuses decreasing timestamps; equal ones are refused here.
  for (std::size_t i = 1; s.ok() && i < in.size(); ++i) {
    if (!(in[i].timestamp_s > in[i - 1].timestamp_s)) {
      e.file = source.name();
      s = e.Set(Status::DataLoss(), in[i].line,
                "timestamp %.9f repeats the previous row's (times must increase)",
                in[i].timestamp_s);
    }
  }
  if (!s.ok()) {
    *error = internal::ReadErrorText(e, s);
    return s;
  }
  poses->clear();
  for (const port_file::StampedPose& p : in) poses->push_back({p.timestamp_s, p.world_T_camera});
  return Status::Ok();
}

Status ReadTumTrajectory(const port_file::TextSource& source, std::vector<StampedPose>* poses,
                         std::string* error) {
  return ReadTrajectory(source, TrajectoryFormat::kTum, poses, error);
}

Status WriteTumTrajectory(const char* path, const std::vector<StampedPose>& poses,
                          const char* comment) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return Status::Unavailable();
  if (comment != nullptr) std::fprintf(f, "# %s\n", comment);
  std::fprintf(f, "# timestamp tx ty tz qx qy qz qw\n");
  for (const StampedPose& p : poses) {
    const Eigen::Quaterniond& q = p.world_T_body.rotation().quaternion();
    const Vec3d& t = p.world_T_body.translation();
    std::fprintf(f, "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.timestamp_s, t.x(), t.y(),
                 t.z(), q.x(), q.y(), q.z(), q.w());
  }
  const bool ok = std::ferror(f) == 0;
  return (std::fclose(f) == 0 && ok) ? Status::Ok() : Status::Unavailable();
}

}  // namespace rbslam::mono_eval
