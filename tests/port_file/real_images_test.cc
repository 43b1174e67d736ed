// The image readers on the real files of RBSLAM_DATA_DIR (or ../shared/data; skipped when
// absent): the TUM pairs (640x480 RGB PNG) against an independent libpng RGB decode + RgbToGrey,
// bit for bit; a Tsukuba JPEG's luma against its RGB decode; truncated copies of both.
#include <doctest/doctest.h>
#include <png.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "image_fixtures.h"
#include "rbslam/port_file/folder_source.h"
#include "rbslam/port_file/image_reader.h"
#include "test_files.h"

using rbslam::Span;
using rbslam::Status;
using rbslam::vision::GreyView;
using namespace rbslam::port_file;
using namespace rbslam::test;

namespace {
std::string DataFile(const char* rel) {
  return rbslam::test::SharedDataPath(rel);
}
}  // namespace

TEST_CASE("Real PNGs (TUM pairs): grey equals libpng's RGB decode through RgbToGrey exactly") {
  const char* const kNames[] = {"fr1_1_1.png", "fr1_1_2.png", "fr1_2_1.png",
                                "fr1_2_2.png", "fr2_1_1.png", "fr2_1_2.png"};
  const std::string first = DataFile("tum_pairs/fr1_1_1.png");
  if (first.empty()) {
    MESSAGE("skipping: tum_pairs/ not found (set RBSLAM_DATA_DIR)");
    return;
  }
  std::vector<std::uint8_t> storage(640 * 480);
  Span<std::uint8_t> span(storage.data(), storage.size());
  for (const char* name : kNames) {
    const std::string path = DataFile((std::string("tum_pairs/") + name).c_str());
    REQUIRE(!path.empty());
    GreyView grey;
    ReadError e;
    REQUIRE(ReadImageGrey(path.c_str(), span, &grey, &e).ok());
    REQUIRE(grey.width() == 640);
    REQUIRE(grey.height() == 480);
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    REQUIRE(png_image_begin_read_from_file(&image, path.c_str()) != 0);
    image.format = PNG_FORMAT_RGB;
    std::vector<std::uint8_t> rgb(PNG_IMAGE_SIZE(image));
    REQUIRE(png_image_finish_read(&image, nullptr, rgb.data(), 0, nullptr) != 0);
    std::size_t mismatches = 0;
    for (int i = 0; i < 640 * 480; ++i) {
      const std::uint8_t* p = &rgb[static_cast<std::size_t>(3 * i)];
      if (grey.data()[i] != RgbToGrey(p[0], p[1], p[2])) ++mismatches;
    }
    CAPTURE(name);
    CHECK(mismatches == 0);
  }
  // Truncated copies of a real file: DataLoss, never a crash.
  const Bytes whole = [&] {
    const std::string s = ReadAll(first);
    return Bytes(s.begin(), s.end());
  }();
  REQUIRE(whole.size() > 100000);
  GreyView out;
  ReadError e;
  for (std::size_t n : {std::size_t{7}, std::size_t{40}, std::size_t{5000}, whole.size() / 2,
                        whole.size() - 13, whole.size() - 1}) {
    const Bytes cut(whole.begin(), whole.begin() + static_cast<std::ptrdiff_t>(n));
    CAPTURE(n);
    CHECK(DecodeImageGrey(Span<const std::uint8_t>(cut.data(), cut.size()), span, &out, &e) ==
          Status::DataLoss());
  }
  // The folder as a sequence: 6 frames in name order.
  ImageFolderSource folder;
  REQUIRE(folder.Open(first.substr(0, first.rfind('/')).c_str(), 2).ok());
  CHECK(folder.frame_count() == 6);
  Frame f;
  REQUIRE(folder.Next(span, &f).ok());
  CHECK(f.image.width() == 320);
  CHECK(folder.frame_path(5).find("fr2_1_2.png") != std::string::npos);
}

TEST_CASE("Real JPEG (Tsukuba frame): luma = RgbToGrey of the RGB decode but where RGB clips") {
  const std::string path = DataFile("tsukuba/frame_00000.jpg");
  if (path.empty()) {
    MESSAGE("skipping: tsukuba/ not found (set RBSLAM_DATA_DIR)");
    return;
  }
  const std::string s = ReadAll(path);
  const Bytes jpeg(s.begin(), s.end());
  std::vector<std::uint8_t> storage(640 * 480);
  Span<std::uint8_t> span(storage.data(), storage.size());
  GreyView grey;
  ReadError e;
  REQUIRE(DecodeJpegGrey(Span<const std::uint8_t>(jpeg.data(), jpeg.size()), span, &grey, &e).ok());
  // Independent RGB decode (libjpeg, default error handling: the file is known good).
  jpeg_decompress_struct c;
  jpeg_error_mgr err;
  c.err = jpeg_std_error(&err);
  jpeg_create_decompress(&c);
  jpeg_mem_src(&c, jpeg.data(), static_cast<unsigned long>(jpeg.size()));
  REQUIRE(jpeg_read_header(&c, TRUE) == JPEG_HEADER_OK);
  c.out_color_space = JCS_RGB;
  c.dct_method = JDCT_ISLOW;
  jpeg_start_decompress(&c);
  std::vector<std::uint8_t> row(640 * 3);
  int worst = 0;
  double sum = 0.0;
  while (c.output_scanline < c.output_height) {
    const int y = static_cast<int>(c.output_scanline);
    JSAMPROW r = row.data();
    jpeg_read_scanlines(&c, &r, 1);
    for (int x = 0; x < 640; ++x) {
      const int g = RgbToGrey(row[3 * x], row[3 * x + 1], row[3 * x + 2]);
      const int d = std::abs(g - grey.at(x, y));
      worst = d > worst ? d : worst;
      sum += d;
    }
  }
  jpeg_finish_decompress(&c);
  jpeg_destroy_decompress(&c);
  MESSAGE("Tsukuba frame 0: |luma - RgbToGrey(RGB decode)| max ", worst, ", mean ",
          sum / (640.0 * 480.0));
  // They differ only where the YCbCr -> RGB conversion clips a channel to 0 or 255 (then the
  // RGB no longer holds the luma): measured max 7, mean 0.0023 grey levels.
  CHECK(worst <= 10);
  CHECK(sum / (640.0 * 480.0) < 0.05);
  for (std::size_t n : {std::size_t{3}, std::size_t{300}, jpeg.size() / 3, jpeg.size() - 2}) {
    const Bytes cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(n));
    CAPTURE(n);
    CHECK(DecodeJpegGrey(Span<const std::uint8_t>(cut.data(), cut.size()), span, &grey, &e) ==
          Status::DataLoss());
  }
}
