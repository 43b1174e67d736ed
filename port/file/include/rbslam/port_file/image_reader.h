// Image readers: PGM/PPM (own parser), PNG (libpng), JPEG (libjpeg-turbo), from a file or from
// memory, always delivered as 8-bit grey, tightly packed (stride = width) in caller storage,
// optionally box-downsampled by 2.
//
// Formats (ReadImageGrey / DecodeImageGrey pick one from the content's magic bytes, never from
// the file name):
//  * PNM: P5 / P2 (grey) and P6 / P3 (RGB), binary and ASCII; '#' comments in the header;
//    maxval 1..65535 (two bytes per binary sample, big-endian, above 255). Samples are scaled to
//    8 bits as v8 = (v * 255 + maxval / 2) / maxval (integer division: rounds half up), so
//    maxval 255 is the identity. A sample above maxval is DataLoss.
//  * PNG: every colour type (grey, grey + alpha, RGB, RGBA, palette, 1/2/4/8/16-bit, tRNS),
//    interlaced or not. Alpha is ignored (not composited). 16-bit samples are scaled to 8 bits
//    by libpng's png_set_scale_16 (v8 = round(v16 * 255 / 65535)).
//  * JPEG: baseline and progressive. Colour JPEGs are decoded straight to their luma plane
//    (libjpeg's JCS_GRAYSCALE output: the Y of JFIF YCbCr, which is BT.601 luma by definition of
//    the format). That equals RgbToGrey() of the decoded RGB up to rounding except where the
//    YCbCr -> RGB conversion clips a channel (measured on a Tsukuba frame: mean |difference|
//    0.002, max 7 grey levels; tests/port_file/real_images_test.cc).
//    Any libjpeg warning (corrupt or truncated data: "Premature end of JPEG file", "Corrupt JPEG
//    data") is treated as an error (DataLoss).
//
// RGB -> grey (PNM, PNG): ITU-R BT.601 luma weights 0.299, 0.587, 0.114 in 8-bit fixed point,
//   Y = (77 R + 150 G + 29 B + 128) >> 8
// (weights sum to 256, so grey stays grey and white stays 255; +128 rounds half up). See
// RgbToGrey().
//
// Downsample by 2: a 2x2 box average, Y = (a + b + c + d + 2) >> 2 (rounds half up), output
// floor(W / 2) x floor(H / 2); the last column / row of an odd-sized image is dropped. A 1-pixel
// wide or high image cannot be downsampled (OutOfRange).
//
// Errors (Status, with ReadError::reason; ReadError::file is the path, or "(memory)"):
//   Unavailable  the file cannot be opened or read;
//   DataLoss     unknown magic bytes, corrupt or truncated data, bad header fields;
//   OutOfRange   the (downsampled) image is larger than `storage`, or wider / higher than
//                kMaxImageSide;
//   InvalidArgument  downsample not 1 or 2.
// On error `*out` is left untouched; `storage` may have been partly written.
// ReadError::line is the 1-based text line for PNM header / ASCII errors, 0 otherwise.
//
// Memory: the decoders keep their own row buffers in an ImageDecoder (std::vector, grown to the
// largest image seen and then reused: no allocation per frame after the first of a size);
// libpng and libjpeg allocate and free their own working state per image. The free functions
// use a temporary ImageDecoder. Interlaced PNGs need one full-resolution buffer (W x H x
// channels); everything else is decoded row by row.
// Size: ImageDecoder is two std::vector (48 bytes on 64-bit hosts).
#pragma once

#include <cstdint>
#include <vector>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/port_file/read_error.h"
#include "rbslam/vision/image_view.h"

namespace rbslam::port_file {

/// Largest accepted width or height [px] (JPEG's own limit is 65500).
inline constexpr std::int32_t kMaxImageSide = 32768;

enum class ImageFormat : std::uint8_t { kUnknown, kPnm, kPng, kJpeg };

/// The format named by the first bytes of a file (at least 8 bytes for PNG, 3 for JPEG, 2 for
/// PNM); kUnknown otherwise.
ImageFormat DetectImageFormat(Span<const std::uint8_t> head);

/// ITU-R BT.601 luma in 8-bit fixed point: (77 r + 150 g + 29 b + 128) >> 8.
constexpr std::uint8_t RgbToGrey(std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  return static_cast<std::uint8_t>((77U * r + 150U * g + 29U * b + 128U) >> 8);
}

/// Width and height [px] of an image as delivered with `downsample` (1 or 2).
struct ImageSize {
  std::int32_t width = 0;   ///< [px]
  std::int32_t height = 0;  ///< [px]
};

/// Reusable decoder state (row buffers, the file's bytes). Not thread-safe; one per thread or
/// per source.
class ImageDecoder {
 public:
  /// Decodes an image in memory (any supported format) to grey into `storage`.
  Status Decode(Span<const std::uint8_t> data, Span<std::uint8_t> storage, vision::GreyView* out,
                ReadError* error, int downsample = 1);
  /// Reads a whole file and decodes it.
  Status Read(const char* path, Span<std::uint8_t> storage, vision::GreyView* out,
              ReadError* error, int downsample = 1);
  /// Size of the image in a file as Read() would deliver it, decoding only the header.
  Status ReadSize(const char* path, ImageSize* size, ReadError* error, int downsample = 1);

  Status DecodeJpeg(Span<const std::uint8_t> jpeg, Span<std::uint8_t> storage,
                    vision::GreyView* out, ReadError* error, int downsample = 1);
  Status DecodePng(Span<const std::uint8_t> png, Span<std::uint8_t> storage,
                   vision::GreyView* out, ReadError* error, int downsample = 1);
  Status DecodePnm(Span<const std::uint8_t> pnm, Span<std::uint8_t> storage,
                   vision::GreyView* out, ReadError* error, int downsample = 1);

 private:
  /// `storage` null: header only (size). Dispatches on the magic bytes.
  Status DecodeAny(Span<const std::uint8_t> data, Span<std::uint8_t> storage,
                   vision::GreyView* out, ImageSize* size, ReadError* error, int downsample);
  Status ReadFile(const char* path, ReadError* error);

  std::vector<std::uint8_t> rows_;  ///< row / pair buffers, full image for interlaced PNG
  std::vector<std::uint8_t> file_;  ///< the bytes of the last file read
};

/// JPEG in memory -> 8-bit grey in `storage` (tightly packed). OutOfRange if larger than the
/// storage, DataLoss on corrupt / truncated data (libjpeg warnings included). `error` may be
/// null.
Status DecodeJpegGrey(Span<const std::uint8_t> jpeg, Span<std::uint8_t> storage,
                      vision::GreyView* out, ReadError* error, int downsample = 1);
/// PNG in memory -> grey (see the header comment).
Status DecodePngGrey(Span<const std::uint8_t> png, Span<std::uint8_t> storage,
                     vision::GreyView* out, ReadError* error, int downsample = 1);
/// PGM / PPM in memory -> grey.
Status DecodePnmGrey(Span<const std::uint8_t> pnm, Span<std::uint8_t> storage,
                     vision::GreyView* out, ReadError* error, int downsample = 1);
/// Any supported format in memory, chosen by its magic bytes.
Status DecodeImageGrey(Span<const std::uint8_t> data, Span<std::uint8_t> storage,
                       vision::GreyView* out, ReadError* error, int downsample = 1);

/// Reads the image file at `path` (PNM, PNG or JPEG, chosen by its magic bytes) to grey.
Status ReadImageGrey(const char* path, Span<std::uint8_t> storage, vision::GreyView* out,
                     ReadError* error, int downsample = 1 /*1 or 2*/);
/// Size of the image file at `path` as ReadImageGrey would deliver it (header only).
Status ReadImageSize(const char* path, ImageSize* size, ReadError* error, int downsample = 1);

}  // namespace rbslam::port_file
