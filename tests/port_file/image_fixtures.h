// Test fixtures for the image readers, made at run time: JPEG (libjpeg) and PNG (libpng)
// encoders into memory, PNM text, and file helpers. Tests only (they allocate freely).
#pragma once

#include <png.h>

#include <cstdio>
#include <cstdint>
#include <string>
#include <vector>

// jpeglib.h needs FILE and size_t first.
#include <jpeglib.h>

namespace rbslam::test {

using Bytes = std::vector<std::uint8_t>;

/// A deterministic test picture: channels (1 or 3) interleaved, width x height.
inline Bytes Pattern(int width, int height, int channels, int seed = 0) {
  Bytes p(static_cast<std::size_t>(width * height * channels));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) {
        const int v = (x * (7 + 5 * c) + y * (3 + 2 * c) + seed * 11 + ((x ^ y) & 5) * 9) & 255;
        p[static_cast<std::size_t>((y * width + x) * channels + c)] = static_cast<std::uint8_t>(v);
      }
    }
  }
  return p;
}

/// A smooth picture (JPEG-friendly): low-frequency ramps.
inline Bytes Smooth(int width, int height, int channels) {
  Bytes p(static_cast<std::size_t>(width * height * channels));
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) {
        const int v = 40 + (x * 150) / (width > 1 ? width - 1 : 1) + (y * 50) / (height > 1 ? height - 1 : 1) - 20 * c;
        p[static_cast<std::size_t>((y * width + x) * channels + c)] =
            static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : v));
      }
    }
  }
  return p;
}

inline Bytes EncodeJpeg(const Bytes& pixels, int width, int height, int channels, int quality,
                        bool progressive = false) {
  jpeg_compress_struct c;
  jpeg_error_mgr err;
  c.err = jpeg_std_error(&err);
  jpeg_create_compress(&c);
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  jpeg_mem_dest(&c, &buffer, &size);
  c.image_width = static_cast<JDIMENSION>(width);
  c.image_height = static_cast<JDIMENSION>(height);
  c.input_components = channels;
  c.in_color_space = channels == 3 ? JCS_RGB : JCS_GRAYSCALE;
  jpeg_set_defaults(&c);
  jpeg_set_quality(&c, quality, TRUE);
  if (progressive) jpeg_simple_progression(&c);
  jpeg_start_compress(&c, TRUE);
  while (c.next_scanline < c.image_height) {
    JSAMPROW row = const_cast<JSAMPROW>(pixels.data() +
                                        static_cast<std::size_t>(c.next_scanline) *
                                            static_cast<std::size_t>(width * channels));
    jpeg_write_scanlines(&c, &row, 1);
  }
  jpeg_finish_compress(&c);
  Bytes out(buffer, buffer + size);
  jpeg_destroy_compress(&c);
  std::free(buffer);
  return out;
}

struct PngSink {
  Bytes bytes;
};
inline void PngWrite(png_structp png, png_bytep data, png_size_t n) {
  auto* s = static_cast<PngSink*>(png_get_io_ptr(png));
  s->bytes.insert(s->bytes.end(), data, data + n);
}
inline void PngFlush(png_structp) {}

/// PNG of `rows` (already in the file's layout: color_type / bit_depth, 16-bit big-endian).
/// `palette` (RGB triples) for PNG_COLOR_TYPE_PALETTE.
inline Bytes EncodePng(const Bytes& rows, int width, int height, int color_type, int bit_depth,
                       bool interlaced = false, const Bytes& palette = Bytes()) {
  PngSink sink;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  png_set_write_fn(png, &sink, &PngWrite, &PngFlush);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height),
               bit_depth, color_type, interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  std::vector<png_color> pal;
  if (color_type == PNG_COLOR_TYPE_PALETTE) {
    for (std::size_t i = 0; i + 2 < palette.size(); i += 3) {
      pal.push_back(png_color{palette[i], palette[i + 1], palette[i + 2]});
    }
    png_set_PLTE(png, info, pal.data(), static_cast<int>(pal.size()));
  }
  png_write_info(png, info);
  const std::size_t rowbytes = png_get_rowbytes(png, info);
  std::vector<png_bytep> pointers(static_cast<std::size_t>(height));
  for (int y = 0; y < height; ++y) {
    pointers[static_cast<std::size_t>(y)] =
        const_cast<png_bytep>(rows.data() + static_cast<std::size_t>(y) * rowbytes);
  }
  png_write_image(png, pointers.data());
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return sink.bytes;
}

/// Binary PGM (channels 1) or PPM (3), maxval <= 255, with a comment in the header.
inline Bytes EncodePnm(const Bytes& pixels, int width, int height, int channels,
                       int maxval = 255) {
  char header[96];
  std::snprintf(header, sizeof(header), "P%d\n# rbslam test\n%d %d\n%d\n", channels == 3 ? 6 : 5,
                width, height, maxval);
  Bytes out(header, header + std::char_traits<char>::length(header));
  out.insert(out.end(), pixels.begin(), pixels.end());
  return out;
}

inline void WriteBytes(const std::string& path, const Bytes& bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) return;
  if (!bytes.empty()) std::fwrite(bytes.data(), 1, bytes.size(), f);
  std::fclose(f);
}

}  // namespace rbslam::test
