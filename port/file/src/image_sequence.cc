#include "rbslam/port_file/image_sequence.h"

#include <strings.h>

#include <cstring>
#include <utility>

namespace rbslam::port_file {

Result<PinholeCamera<float>> ScaleForDownsample(const PinholeCamera<float>& camera,
                                                int downsample) {
  if (downsample == 1) return camera;
  if (downsample != 2 || camera.width() < 2 || camera.height() < 2) {
    return Status::InvalidArgument();
  }
  return PinholeCamera<float>::Create(camera.fx() * 0.5f, camera.fy() * 0.5f,
                                      (camera.cx() - 0.5f) * 0.5f, (camera.cy() - 0.5f) * 0.5f,
                                      camera.width() / 2, camera.height() / 2,
                                      camera.distortion());
}

bool HasImageExtension(const char* name) {
  const char* dot = std::strrchr(name, '.');
  if (dot == nullptr || dot == name) return false;
  static const char* const kExtensions[] = {".png", ".jpg", ".jpeg", ".pgm", ".ppm", ".pnm"};
  for (const char* ext : kExtensions) {
    if (strcasecmp(dot, ext) == 0) return true;
  }
  return false;
}

Status ImageSequenceSource::Reset(const char* list_path, int downsample) {
  paths_.clear();
  timestamps_.clear();
  lines_.clear();
  next_ = 0;
  has_camera_ = false;
  list_path_ = list_path != nullptr ? list_path : "";
  error_.Clear();
  error_.file = list_path_.c_str();
  if (downsample != 1 && downsample != 2) {
    downsample_ = 1;
    return error_.Set(Status::InvalidArgument(), 0, "downsample %d (must be 1 or 2)",
                      downsample);
  }
  downsample_ = downsample;
  return Status::Ok();
}

void ImageSequenceSource::Add(std::string path, double timestamp_s, std::uint32_t list_line) {
  paths_.push_back(std::move(path));
  timestamps_.push_back(timestamp_s);
  lines_.push_back(list_line);
}

void ImageSequenceSource::SetCamera(const PinholeCamera<float>& camera) {
  camera_ = camera;
  has_camera_ = true;
}

Status ImageSequenceSource::SetFullResolutionCamera(const PinholeCamera<float>& camera) {
  Result<PinholeCamera<float>> scaled = ScaleForDownsample(camera, downsample_);
  if (!scaled.ok()) {
    return error_.Set(Status::InvalidArgument(), 0, "camera %dx%d cannot be downsampled",
                      static_cast<int>(camera.width()), static_cast<int>(camera.height()));
  }
  SetCamera(scaled.value());
  return Status::Ok();
}

Result<PinholeCamera<float>> ImageSequenceSource::Camera() const {
  if (!has_camera_) return Status::NotFound();
  return camera_;
}

Status ImageSequenceSource::Seek(std::int64_t index) {
  if (index < 0 || index > frame_count()) {
    error_.Clear();
    error_.file = list_path_.c_str();
    return error_.Set(Status::OutOfRange(), 0, "seek to frame %lld of %lld",
                      static_cast<long long>(index), static_cast<long long>(frame_count()));
  }
  next_ = static_cast<std::size_t>(index);
  return Status::Ok();
}

Status ImageSequenceSource::FrameSize(std::int64_t i, ImageSize* size) {
  if (i < 0 || i >= frame_count()) {
    error_.Clear();
    error_.file = list_path_.c_str();
    return error_.Set(Status::OutOfRange(), 0, "frame %lld of %lld", static_cast<long long>(i),
                      static_cast<long long>(frame_count()));
  }
  return decoder_.ReadSize(paths_[static_cast<std::size_t>(i)].c_str(), size, &error_,
                           downsample_);
}

Status ImageSequenceSource::Next(Span<std::uint8_t> storage, Frame* out) {
  if (next_ >= paths_.size()) {
    error_.Clear();
    error_.file = list_path_.c_str();
    return error_.Set(Status::NotFound(), 0, "end of sequence (%zu frames)", paths_.size());
  }
  const std::size_t i = next_++;
  vision::GreyView view;
  const Status s = decoder_.Read(paths_[i].c_str(), storage, &view, &error_, downsample_);
  if (!s.ok()) {
    if (lines_[i] > 0) {
      // Keep the decoder's reason, add where the frame was listed.
      const std::size_t len = std::strlen(error_.reason);
      std::snprintf(error_.reason + len, sizeof(error_.reason) - len, " (frame %zu, list line %u)",
                    i, lines_[i]);
    }
    return s;
  }
  if (has_camera_ && (view.width() != camera_.width() || view.height() != camera_.height())) {
    return error_.Set(Status::DataLoss(), 0, "frame %zu is %dx%d, the camera %dx%d", i,
                      static_cast<int>(view.width()), static_cast<int>(view.height()),
                      static_cast<int>(camera_.width()), static_cast<int>(camera_.height()));
  }
  out->image = view;
  out->timestamp_s = timestamps_[i];
  out->index = static_cast<std::int64_t>(i);
  return Status::Ok();
}

}  // namespace rbslam::port_file
