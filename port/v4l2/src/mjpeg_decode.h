// Internal: one MJPEG frame -> packed grey of the negotiated size through port_file's JPEG
// decoder (DataLoss when the JPEG is corrupt, truncated or of another size, OutOfRange when
// the storage is too small), reason in *error.
#pragma once

#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/port_file/image_reader.h"
#include "rbslam/port_file/read_error.h"

namespace rbslam::port_v4l2::internal {

Status DecodeMjpeg(port_file::ImageDecoder& decoder, Span<const std::uint8_t> jpeg,
                   std::int32_t width, std::int32_t height, Span<std::uint8_t> storage,
                   port_file::ReadError* error);

}  // namespace rbslam::port_v4l2::internal
