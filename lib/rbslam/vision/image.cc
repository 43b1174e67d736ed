#include "rbslam/vision/image.h"

#include <cstring>

namespace rbslam::vision {

Status IImage::Resize(std::int32_t width, std::int32_t height) {
  if (width < 0 || height < 0) return Status::InvalidArgument();
  if (width > capacity_width_ || height > capacity_height_) return Status::OutOfRange();
  width_ = width;
  height_ = height;
  return Status::Ok();
}

Status IImage::CopyFrom(ConstGreyView source) {
  if (source.empty() || source.data() == nullptr) return Status::InvalidArgument();
  if (source.width() > capacity_width_ || source.height() > capacity_height_) {
    return Status::OutOfRange();
  }
  width_ = source.width();
  height_ = source.height();
  const std::size_t row_bytes = static_cast<std::size_t>(width_);
  for (std::int32_t y = 0; y < height_; ++y) {
    std::memcpy(storage_ + static_cast<std::size_t>(y) * row_bytes, source.row(y), row_bytes);
  }
  return Status::Ok();
}

}  // namespace rbslam::vision
