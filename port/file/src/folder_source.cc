#include "rbslam/port_file/folder_source.h"

#include <dirent.h>
#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "text_table.h"

namespace rbslam::port_file {

Status ImageFolderSource::Open(const char* folder, int downsample, const char* timestamps_path) {
  RBSLAM_TRY(Reset(folder, downsample));
  ReadError& error = mutable_error();
  DIR* dir = ::opendir(list_path().c_str());
  if (dir == nullptr) {
    return error.Set(Status::Unavailable(), 0, "cannot open folder: %s", std::strerror(errno));
  }
  std::vector<std::string> names;
  for (dirent* entry = ::readdir(dir); entry != nullptr; entry = ::readdir(dir)) {
    if (entry->d_name[0] == '.' || !HasImageExtension(entry->d_name)) continue;
    const std::string path = list_path() + "/" + entry->d_name;
    struct stat st;
    if (::stat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
    names.emplace_back(entry->d_name);
  }
  ::closedir(dir);
  std::sort(names.begin(), names.end());
  if (names.empty()) return error.Set(Status::NotFound(), 0, "no image file in the folder");

  std::vector<double> stamps;
  std::vector<std::uint32_t> stamp_lines;
  if (timestamps_path != nullptr) {
    timestamps_path_ = timestamps_path;
    ReadError e;
    const Status s = internal::ForEachDataLine(
        timestamps_path_.c_str(), &e, [&](const char* line, std::uint32_t n, ReadError* err) {
          const internal::Fields f(line, '\0');
          double t = 0.0;
          if (f.size() < 1 || !internal::ParseDouble(f[0], &t)) {
            return err->Set(Status::DataLoss(), n, "timestamp '%.24s' is not a finite number",
                            f.size() > 0 ? f[0] : "");
          }
          if (!stamps.empty() && t < stamps.back()) {
            return err->Set(Status::DataLoss(), n, "timestamp %.9g before the previous %.9g", t,
                            stamps.back());
          }
          if (stamps.size() == names.size()) {
            return err->Set(Status::DataLoss(), n, "more timestamps than the %zu images",
                            names.size());
          }
          stamps.push_back(t);
          stamp_lines.push_back(n);
          return Status::Ok();
        });
    if (!s.ok()) {
      error = e;  // e.file is timestamps_path_
      return s;
    }
    if (stamps.size() != names.size()) {
      error = e;
      return error.Set(Status::DataLoss(), 0, "%zu timestamps for %zu images", stamps.size(),
                       names.size());
    }
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    Add(list_path() + "/" + names[i], stamps.empty() ? static_cast<double>(i) : stamps[i],
        stamp_lines.empty() ? 0U : stamp_lines[i]);
  }
  return Status::Ok();
}

}  // namespace rbslam::port_file
