#include "mjpeg_decode.h"

#include <cstring>

namespace rbslam::port_v4l2::internal {

Status DecodeMjpeg(port_file::ImageDecoder& decoder, Span<const std::uint8_t> jpeg,
                   std::int32_t width, std::int32_t height, Span<std::uint8_t> storage,
                   port_file::ReadError* error) {
  if (jpeg.size() < 4) {
    return error->Set(Status::DataLoss(), 0, "MJPEG frame of %zu bytes", jpeg.size());
  }
  port_file::ReadError decode_error;
  vision::GreyView view;
  const Status status = decoder.DecodeJpeg(jpeg, storage, &view, &decode_error);
  if (!status.ok()) {
    // OutOfRange here means the JPEG is larger than the negotiated frame: a corrupt stream.
    return error->Set(Status::DataLoss(), 0, "MJPEG frame: %s", decode_error.reason);
  }
  if (view.width() != width || view.height() != height) {
    return error->Set(Status::DataLoss(), 0, "MJPEG frame is %dx%d, stream is %dx%d",
                      view.width(), view.height(), width, height);
  }
  return Status::Ok();
}

}  // namespace rbslam::port_v4l2::internal
