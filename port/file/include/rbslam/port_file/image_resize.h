// Resizing 8-bit grey images to any W x H, in integer arithmetic (the same pixels on every
// target), reading and writing through strided views.
//
//  * kArea: each output pixel is the average of the input area it covers, input pixels weighted
//    by their exact overlap (in units of 1 / (dst_w * dst_h) of an input pixel); rounds half up.
//    The right choice for shrinking (no aliasing); shrinking by exactly 2 equals the readers'
//    2x2 box downsampling, and an enlargement gives a (weighted) nearest-neighbour image.
//  * kBilinear: pixel-centre aligned, input position u = (x + 0.5) * src_w / dst_w - 0.5
//    (likewise v), clamped to the image, weights in 1/256 px steps, rounds half up. Smooth for
//    enlarging; shrinking by more than 2 aliases (use kArea).
// Same size: an exact copy with both methods.
// Errors: InvalidArgument for an empty source or destination, or src and dst overlapping in
// memory.
#pragma once

#include <cstdint>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/port_file/read_error.h"
#include "rbslam/vision/image_view.h"

namespace rbslam::port_file {

enum class ResizeMethod : std::uint8_t { kArea, kBilinear };

/// Resizes `src` into `dst` (whose width and height give the target size).
Status ResizeGrey(vision::ConstGreyView src, vision::GreyView dst,
                  ResizeMethod method = ResizeMethod::kArea);

/// Reads an image file (as ReadImageGrey) and resizes it to width x height into `storage`
/// (tightly packed). OutOfRange if width * height exceeds the storage; errors of the reader
/// otherwise (the full-size image goes through a temporary buffer).
Status ReadImageGreyResized(const char* path, std::int32_t width, std::int32_t height,
                            Span<std::uint8_t> storage, vision::GreyView* out, ReadError* error,
                            ResizeMethod method = ResizeMethod::kArea);

}  // namespace rbslam::port_file
