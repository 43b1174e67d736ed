// PNG back end (libpng 1.6). libpng reports errors through the error callback, which must not
// return: it png_longjmp()s back to the setjmp() of the phase that was running, and the caller
// destroys the read structs on every path. The data come from memory through a read callback
// that raises a libpng error on reading past the end, so a truncated file is DataLoss.
// Transforms: palette -> RGB, grey 1/2/4 bits -> 8, 16 bits -> 8 (png_set_scale_16, rounding),
// alpha stripped; the rows are then grey or RGB (converted with RgbToGrey()).
#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>

#include "grey_rows.h"

namespace rbslam::port_file::internal {
namespace {

struct PngInput {
  const std::uint8_t* data = nullptr;  ///< the whole PNG file
  std::size_t size = 0;                ///< [bytes]
  std::size_t pos = 0;                 ///< next byte to read
  char message[96] = {};               ///< libpng's error text
};

void OnRead(png_structp png, png_bytep out, png_size_t n) {
  auto* in = static_cast<PngInput*>(png_get_io_ptr(png));
  if (n > in->size - in->pos) png_error(png, "truncated PNG data");
  std::memcpy(out, in->data + in->pos, n);
  in->pos += n;
}

void OnError(png_structp png, png_const_charp message) {
  auto* in = static_cast<PngInput*>(png_get_error_ptr(png));
  std::snprintf(in->message, sizeof(in->message), "%s", message != nullptr ? message : "?");
  png_longjmp(png, 1);
}

void OnWarning(png_structp /*png*/, png_const_charp /*message*/) {}  // benign: ignored

struct PngLayout {
  png_uint_32 width = 0;    ///< [px]
  png_uint_32 height = 0;   ///< [px]
  int channels = 0;         ///< after the transforms: 1 (grey) or 3 (RGB)
  std::size_t rowbytes = 0; ///< after the transforms [bytes]
  int interlaced = 0;       ///< Adam7
};

int ReadHeader(png_structp png, png_infop info, PngLayout* layout) {
  if (setjmp(png_jmpbuf(png)) != 0) return 1;
  png_read_info(png, info);
  const int color_type = png_get_color_type(png, info);
  const int bit_depth = png_get_bit_depth(png, info);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (bit_depth == 16) png_set_scale_16(png);
  if ((color_type & PNG_COLOR_MASK_ALPHA) != 0) png_set_strip_alpha(png);
  layout->interlaced = png_get_interlace_type(png, info) != PNG_INTERLACE_NONE;
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  layout->width = png_get_image_width(png, info);
  layout->height = png_get_image_height(png, info);
  layout->channels = png_get_channels(png, info);
  layout->rowbytes = png_get_rowbytes(png, info);
  return 0;
}

void ToGrey(const std::uint8_t* in, int channels, std::int32_t width, std::uint8_t* grey) {
  if (channels == 1) {
    std::memcpy(grey, in, static_cast<std::size_t>(width));
    return;
  }
  for (std::int32_t x = 0; x < width; ++x, in += 3) grey[x] = RgbToGrey(in[0], in[1], in[2]);
}

/// Row by row (not interlaced): each row lands in `row` (rowbytes) and is converted.
int ReadRows(png_structp png, const PngLayout* layout, std::uint8_t* row, GreyRowSink* sink) {
  if (setjmp(png_jmpbuf(png)) != 0) return 1;
  const auto width = static_cast<std::int32_t>(layout->width);
  for (png_uint_32 y = 0; y < layout->height; ++y) {
    png_read_row(png, row, nullptr);
    ToGrey(row, layout->channels, width, sink->Row());
    sink->Push();
  }
  png_read_end(png, nullptr);
  return 0;
}

/// Adam7: libpng fills the whole image `full` (height x rowbytes) over its passes.
int ReadInterlaced(png_structp png, const PngLayout* layout, std::uint8_t* full,
                   GreyRowSink* sink) {
  if (setjmp(png_jmpbuf(png)) != 0) return 1;
  const auto width = static_cast<std::int32_t>(layout->width);
  const int passes = png_set_interlace_handling(png);
  for (int pass = 0; pass < passes; ++pass) {
    for (png_uint_32 y = 0; y < layout->height; ++y) {
      png_read_row(png, full + static_cast<std::size_t>(y) * layout->rowbytes, nullptr);
    }
  }
  png_read_end(png, nullptr);
  for (png_uint_32 y = 0; y < layout->height; ++y) {
    ToGrey(full + static_cast<std::size_t>(y) * layout->rowbytes, layout->channels, width,
           sink->Row());
    sink->Push();
  }
  return 0;
}

}  // namespace

Status DecodePngInto(Span<const std::uint8_t> data, const GreyTarget& target,
                     vision::GreyView* out, ReadError* error) {
  if (data.size() < 8 || png_sig_cmp(data.data(), 0, 8) != 0) {
    return error->Set(Status::DataLoss(), 0, "PNG: bad signature");
  }
  PngInput input;
  input.data = data.data();
  input.size = data.size();
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, &input, &OnError, &OnWarning);
  if (png == nullptr) return error->Set(Status::Internal(), 0, "PNG: cannot create reader");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return error->Set(Status::Internal(), 0, "PNG: cannot create info");
  }
  png_set_read_fn(png, &input, &OnRead);
  png_set_user_limits(png, static_cast<png_uint_32>(kMaxImageSide),
                      static_cast<png_uint_32>(kMaxImageSide));
  PngLayout layout;
  if (ReadHeader(png, info, &layout) != 0) {
    png_destroy_read_struct(&png, &info, nullptr);
    return error->Set(Status::DataLoss(), 0, "PNG header: %s", input.message);
  }
  const auto width = static_cast<std::int64_t>(layout.width);
  const auto height = static_cast<std::int64_t>(layout.height);
  if (target.size_only != nullptr) {
    png_destroy_read_struct(&png, &info, nullptr);
    return OutputSize(width, height, target.downsample, target.size_only, error);
  }
  if ((layout.channels != 1 && layout.channels != 3) ||
      layout.rowbytes != static_cast<std::size_t>(width) * static_cast<std::size_t>(layout.channels)) {
    png_destroy_read_struct(&png, &info, nullptr);
    return error->Set(Status::DataLoss(), 0, "PNG: unexpected layout (%d channels)",
                      layout.channels);
  }
  GreyRowSink sink;
  // Checks the size first (OutputSize bounds it by kMaxImageSide), then sizes the buffers.
  ImageSize size;
  Status s = OutputSize(width, height, target.downsample, &size, error);
  if (s.ok()) {
    const std::size_t extra =
        layout.rowbytes * (layout.interlaced ? static_cast<std::size_t>(height) : 1U);
    s = sink.Begin(static_cast<std::int32_t>(width), static_cast<std::int32_t>(height), target,
                   error, extra);
  }
  if (!s.ok()) {
    png_destroy_read_struct(&png, &info, nullptr);
    return s;
  }
  const int result = layout.interlaced ? ReadInterlaced(png, &layout, sink.extra(), &sink)
                                       : ReadRows(png, &layout, sink.extra(), &sink);
  const std::int32_t rows = sink.rows_pushed();
  png_destroy_read_struct(&png, &info, nullptr);
  if (result != 0) {
    return error->Set(Status::DataLoss(), 0, "PNG (row %d of %d): %s", static_cast<int>(rows),
                      static_cast<int>(height), input.message);
  }
  *out = sink.View();
  return Status::Ok();
}

}  // namespace rbslam::port_file::internal
