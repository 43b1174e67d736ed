// PNM and PNG back ends, RGB -> grey, ReadImageGrey / ReadImageSize on files (fixtures written
// at run time into the temp dir, corrupted copies made from them).
#include <doctest/doctest.h>
#include <png.h>
#include <zlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <string>

#include "image_fixtures.h"
#include "rbslam/port_file/image_reader.h"
#include "test_files.h"

using rbslam::Span;
using rbslam::Status;
using rbslam::vision::GreyView;
using namespace rbslam::port_file;
using namespace rbslam::test;

namespace {
Span<const std::uint8_t> View(const Bytes& b) { return Span<const std::uint8_t>(b.data(), b.size()); }
Span<std::uint8_t> Storage(Bytes& b) { return Span<std::uint8_t>(b.data(), b.size()); }
Bytes Text(const std::string& s) { return Bytes(s.begin(), s.end()); }

/// Grey expected from interleaved 8-bit pixels of `channels` (1, 2: grey+alpha, 3, 4: RGBA).
Bytes ExpectedGrey(const Bytes& px, int channels) {
  Bytes g(px.size() / static_cast<std::size_t>(channels));
  for (std::size_t i = 0; i < g.size(); ++i) {
    const std::uint8_t* p = px.data() + i * static_cast<std::size_t>(channels);
    g[i] = channels <= 2 ? p[0] : RgbToGrey(p[0], p[1], p[2]);
  }
  return g;
}

bool Equal(const GreyView& v, const Bytes& ref) {
  if (static_cast<std::size_t>(v.width() * v.height()) != ref.size()) return false;
  return std::memcmp(v.data(), ref.data(), ref.size()) == 0;
}

Bytes Box2(const Bytes& g, int w, int h) {
  Bytes out(static_cast<std::size_t>((w / 2) * (h / 2)));
  for (int y = 0; y < h / 2; ++y) {
    for (int x = 0; x < w / 2; ++x) {
      const auto at = [&](int xx, int yy) { return int{g[static_cast<std::size_t>(yy * w + xx)]}; };
      const int s = at(2 * x, 2 * y) + at(2 * x + 1, 2 * y) + at(2 * x, 2 * y + 1) + at(2 * x + 1, 2 * y + 1);
      out[static_cast<std::size_t>(y * (w / 2) + x)] = static_cast<std::uint8_t>((s + 2) / 4);
    }
  }
  return out;
}
}  // namespace

TEST_CASE("RgbToGrey: BT.601 weights 77/150/29 of 256, rounding half up") {
  CHECK(RgbToGrey(0, 0, 0) == 0);
  CHECK(RgbToGrey(255, 255, 255) == 255);
  CHECK(RgbToGrey(255, 0, 0) == 77);   // (77*255 + 128) >> 8 = 19763 >> 8
  CHECK(RgbToGrey(0, 255, 0) == 149);  // (150*255 + 128) >> 8 = 38378 >> 8
  CHECK(RgbToGrey(0, 0, 255) == 29);   // (29*255 + 128) >> 8 = 7523 >> 8
  CHECK(RgbToGrey(10, 20, 30) == 18);  // (770 + 3000 + 870 + 128) >> 8 = 4768 >> 8
  for (int v = 0; v < 256; ++v) {
    const auto u = static_cast<std::uint8_t>(v);
    REQUIRE(RgbToGrey(u, u, u) == u);  // grey stays grey
  }
}

TEST_CASE("PNM: P5 and P6 binary, P2 and P3 ASCII with comments, exact pixels") {
  const int w = 7, h = 5;
  const Bytes grey = Pattern(w, h, 1);
  const Bytes rgb = Pattern(w, h, 3, 1);
  Bytes storage(w * h);
  GreyView out;
  REQUIRE(DecodePnmGrey(View(EncodePnm(grey, w, h, 1)), Storage(storage), &out, nullptr).ok());
  CHECK(out.width() == w);
  CHECK(out.height() == h);
  CHECK(Equal(out, grey));
  REQUIRE(DecodePnmGrey(View(EncodePnm(rgb, w, h, 3)), Storage(storage), &out, nullptr).ok());
  CHECK(Equal(out, ExpectedGrey(rgb, 3)));

  std::string p2 = "P2\n# a comment\n3 2 # inline comment\n255\n0 1 2\n253 254 255\n";
  REQUIRE(DecodePnmGrey(View(Text(p2)), Storage(storage), &out, nullptr).ok());
  CHECK(Equal(out, Bytes{0, 1, 2, 253, 254, 255}));
  std::string p3 = "P3 2 1 255\n255 0 0   10 20 30\n";
  REQUIRE(DecodePnmGrey(View(Text(p3)), Storage(storage), &out, nullptr).ok());
  CHECK(Equal(out, Bytes{77, 18}));
}

TEST_CASE("PNM: maxval scaling (16-bit big-endian, 15) rounds half up") {
  Bytes p16 = Text("P5\n3 1\n65535\n");
  for (int k : {0, 128, 255}) {
    const int v = k * 257;  // k * 257 / 65535 * 255 = k exactly
    p16.push_back(static_cast<std::uint8_t>(v >> 8));
    p16.push_back(static_cast<std::uint8_t>(v & 255));
  }
  Bytes storage(16);
  GreyView out;
  REQUIRE(DecodePnmGrey(View(p16), Storage(storage), &out, nullptr).ok());
  CHECK(Equal(out, Bytes{0, 128, 255}));
  // maxval 15: v8 = (v * 255 + 7) / 15 = 17 v.
  REQUIRE(DecodePnmGrey(View(Text("P2 4 1 15 0 1 8 15")), Storage(storage), &out, nullptr).ok());
  CHECK(Equal(out, Bytes{0, 17, 136, 255}));
  // maxval 1000: 500 -> (127500 + 500) / 1000 = 128; 996 -> 254480 / 1000 = 254.
  REQUIRE(DecodePnmGrey(View(Text("P2 2 1 1000 500 996")), Storage(storage), &out, nullptr).ok());
  CHECK(Equal(out, Bytes{128, 254}));
}

TEST_CASE("PNM: bad headers, samples over maxval, truncation: DataLoss with the line") {
  Bytes storage(64);
  GreyView out;
  ReadError e;
  CHECK(DecodePnmGrey(View(Text("P5\n3 x\n255\n")), Storage(storage), &out, &e) == Status::DataLoss());
  CHECK(e.line == 2);
  CHECK(std::strstr(e.reason, "height") != nullptr);
  CHECK(DecodePnmGrey(View(Text("P2\n2 2\n255\n1 2\n3 256\n")), Storage(storage), &out, &e) ==
        Status::DataLoss());
  CHECK(e.line == 5);
  CHECK(std::strstr(e.reason, "over maxval") != nullptr);
  CHECK(DecodePnmGrey(View(Text("P2\n2 2\n255\n1 2\n3\n")), Storage(storage), &out, &e) ==
        Status::DataLoss());
  CHECK(std::strstr(e.reason, "pixel (1, 1)") != nullptr);
  CHECK(DecodePnmGrey(View(Text("P2\n2 1\n0\n0 0\n")), Storage(storage), &out, &e) ==
        Status::DataLoss());
  CHECK(DecodePnmGrey(View(Text("P5\n2 1\n70000\n")), Storage(storage), &out, &e) ==
        Status::DataLoss());
  CHECK(DecodePnmGrey(View(Text("P7\n2 1\n255\n")), Storage(storage), &out, &e) ==
        Status::DataLoss());
  CHECK(DecodePnmGrey(View(Text("P5")), Storage(storage), &out, &e) == Status::DataLoss());
  CHECK(DecodePnmGrey(View(Text("P5\n0 3\n255\n")), Storage(storage), &out, &e) ==
        Status::DataLoss());
  CHECK(DecodePnmGrey(View(Text("P5\n40000 1\n255\n")), Storage(storage), &out, &e) ==
        Status::OutOfRange());
  CHECK(DecodePnmGrey(View(Text("P5\n9 9\n255\n")), Storage(storage), &out, &e) ==
        Status::OutOfRange());  // 81 > 64 bytes of storage
  const Bytes full = EncodePnm(Pattern(4, 4, 3), 4, 4, 3);
  for (std::size_t n = 0; n < full.size(); ++n) {
    Bytes cut(full.begin(), full.begin() + static_cast<std::ptrdiff_t>(n));
    REQUIRE(DecodePnmGrey(View(cut), Storage(storage), &out, &e) == Status::DataLoss());
  }
  REQUIRE(DecodePnmGrey(View(full), Storage(storage), &out, &e).ok());
}

TEST_CASE("PNG: every colour type and bit depth, interlaced too, to the exact grey") {
  const int w = 13, h = 9;
  Bytes storage(w * h);
  GreyView out;
  ReadError e;
  for (bool interlaced : {false, true}) {
    INFO("interlaced ", interlaced);
    const Bytes g = Pattern(w, h, 1);
    REQUIRE(DecodePngGrey(View(EncodePng(g, w, h, PNG_COLOR_TYPE_GRAY, 8, interlaced)),
                          Storage(storage), &out, &e).ok());
    CHECK(Equal(out, g));
    const Bytes ga = Pattern(w, h, 2, 2);
    REQUIRE(DecodePngGrey(View(EncodePng(ga, w, h, PNG_COLOR_TYPE_GRAY_ALPHA, 8, interlaced)),
                          Storage(storage), &out, &e).ok());
    CHECK(Equal(out, ExpectedGrey(ga, 2)));  // alpha ignored
    const Bytes rgb = Pattern(w, h, 3, 3);
    REQUIRE(DecodePngGrey(View(EncodePng(rgb, w, h, PNG_COLOR_TYPE_RGB, 8, interlaced)),
                          Storage(storage), &out, &e).ok());
    CHECK(Equal(out, ExpectedGrey(rgb, 3)));
    const Bytes rgba = Pattern(w, h, 4, 4);
    REQUIRE(DecodePngGrey(View(EncodePng(rgba, w, h, PNG_COLOR_TYPE_RGB_ALPHA, 8, interlaced)),
                          Storage(storage), &out, &e).ok());
    CHECK(Equal(out, ExpectedGrey(rgba, 4)));

    // 16-bit grey and RGB: samples k * 257 scale to k exactly.
    Bytes g16, rgb16, rgb8;
    for (std::size_t i = 0; i < g.size(); ++i) {
      g16.push_back(g[i]);
      g16.push_back(g[i]);
    }
    for (std::size_t i = 0; i < rgb.size(); ++i) {
      rgb16.push_back(rgb[i]);
      rgb16.push_back(rgb[i]);
    }
    REQUIRE(DecodePngGrey(View(EncodePng(g16, w, h, PNG_COLOR_TYPE_GRAY, 16, interlaced)),
                          Storage(storage), &out, &e).ok());
    CHECK(Equal(out, g));
    REQUIRE(DecodePngGrey(View(EncodePng(rgb16, w, h, PNG_COLOR_TYPE_RGB, 16, interlaced)),
                          Storage(storage), &out, &e).ok());
    CHECK(Equal(out, ExpectedGrey(rgb, 3)));

    // Palette (8-bit indices into 4 colours).
    const Bytes palette = {255, 0, 0, 0, 255, 0, 0, 0, 255, 10, 20, 30};
    Bytes idx(static_cast<std::size_t>(w * h)), expect(idx.size());
    for (std::size_t i = 0; i < idx.size(); ++i) {
      idx[i] = static_cast<std::uint8_t>((i * 7) % 4);
      expect[i] = RgbToGrey(palette[idx[i] * 3U], palette[idx[i] * 3U + 1], palette[idx[i] * 3U + 2]);
    }
    REQUIRE(DecodePngGrey(View(EncodePng(idx, w, h, PNG_COLOR_TYPE_PALETTE, 8, interlaced, palette)),
                          Storage(storage), &out, &e).ok());
    CHECK(Equal(out, expect));

    // 1-bit and 4-bit grey: 0/1 -> 0/255, 0..15 -> 17 v.
    const int w1 = 16;  // whole bytes per row
    Bytes bits(static_cast<std::size_t>(2 * h)), expect1(static_cast<std::size_t>(w1 * h));
    for (int y = 0; y < h; ++y) {
      bits[static_cast<std::size_t>(2 * y)] = static_cast<std::uint8_t>(0xA5 ^ y);
      bits[static_cast<std::size_t>(2 * y + 1)] = static_cast<std::uint8_t>(0x3C + y);
      for (int x = 0; x < w1; ++x) {
        const int byte = bits[static_cast<std::size_t>(2 * y + x / 8)];
        expect1[static_cast<std::size_t>(y * w1 + x)] = ((byte >> (7 - x % 8)) & 1) ? 255 : 0;
      }
    }
    Bytes storage1(w1 * h);
    REQUIRE(DecodePngGrey(View(EncodePng(bits, w1, h, PNG_COLOR_TYPE_GRAY, 1, interlaced)),
                          Storage(storage1), &out, &e).ok());
    CHECK(Equal(out, expect1));
    Bytes nib(static_cast<std::size_t>(8 * h)), expect4(static_cast<std::size_t>(w1 * h));
    for (std::size_t i = 0; i < nib.size(); ++i) {
      nib[i] = static_cast<std::uint8_t>((i * 29 + 3) & 255);
      expect4[2 * i] = static_cast<std::uint8_t>((nib[i] >> 4) * 17);
      expect4[2 * i + 1] = static_cast<std::uint8_t>((nib[i] & 15) * 17);
    }
    REQUIRE(DecodePngGrey(View(EncodePng(nib, w1, h, PNG_COLOR_TYPE_GRAY, 4, interlaced)),
                          Storage(storage1), &out, &e).ok());
    CHECK(Equal(out, expect4));
  }
}

TEST_CASE("PNG: downsample 2 (odd size), OutOfRange storage, truncation and corruption") {
  const int w = 15, h = 11;
  const Bytes rgb = Pattern(w, h, 3, 5);
  const Bytes png = EncodePng(rgb, w, h, PNG_COLOR_TYPE_RGB, 8);
  Bytes storage(w * h);
  GreyView out;
  ReadError e;
  REQUIRE(DecodePngGrey(View(png), Storage(storage), &out, &e, 2).ok());
  CHECK(out.width() == 7);
  CHECK(out.height() == 5);
  CHECK(Equal(out, Box2(ExpectedGrey(rgb, 3), w, h)));
  Bytes small(7 * 5 - 1);
  CHECK(DecodePngGrey(View(png), Storage(small), &out, &e, 2) == Status::OutOfRange());
  CHECK(DecodePngGrey(View(png), Storage(small), &out, &e) == Status::OutOfRange());
  for (std::size_t n = 0; n < png.size(); ++n) {
    Bytes cut(png.begin(), png.begin() + static_cast<std::ptrdiff_t>(n));
    GreyView o;
    INFO("cut at ", n, " of ", png.size());
    REQUIRE(DecodePngGrey(View(cut), Storage(storage), &o, &e) == Status::DataLoss());
    CHECK(o.data() == nullptr);
  }
  const Bytes ipng = EncodePng(rgb, w, h, PNG_COLOR_TYPE_RGB, 8, true);
  for (std::size_t n = 0; n < ipng.size(); n += 3) {
    Bytes cut(ipng.begin(), ipng.begin() + static_cast<std::ptrdiff_t>(n));
    REQUIRE(DecodePngGrey(View(cut), Storage(storage), &out, &e) == Status::DataLoss());
  }
  // A flipped byte inside IDAT breaks its CRC (a critical chunk): DataLoss.
  Bytes bad = png;
  bad[bad.size() - 20] ^= 0x40;
  CHECK(DecodePngGrey(View(bad), Storage(storage), &out, &e) == Status::DataLoss());
  CHECK(std::strstr(e.reason, "PNG") != nullptr);
  // Garbage after a valid signature.
  Bytes garbage(png.begin(), png.begin() + 8);
  for (int i = 0; i < 300; ++i) garbage.push_back(static_cast<std::uint8_t>(i * 91 + 7));
  CHECK(DecodePngGrey(View(garbage), Storage(storage), &out, &e) == Status::DataLoss());
}

TEST_CASE("ReadImageGrey: files by magic bytes (not name), errors with the path") {
  const int w = 12, h = 10;
  const Bytes rgb = Pattern(w, h, 3, 6);
  const Bytes grey = ExpectedGrey(rgb, 3);
  const std::string png = TempPath("img_a.jpg");  // a PNG despite the name
  const std::string pgm = TempPath("img_b.pgm");
  const std::string jpg = TempPath("img_c.png");  // a JPEG despite the name
  WriteBytes(png, EncodePng(rgb, w, h, PNG_COLOR_TYPE_RGB, 8));
  WriteBytes(pgm, EncodePnm(rgb, w, h, 3));
  WriteBytes(jpg, EncodeJpeg(Smooth(w, h, 1), w, h, 1, 100));
  Bytes storage(w * h);
  GreyView out;
  ReadError e;
  REQUIRE(ReadImageGrey(png.c_str(), Storage(storage), &out, &e).ok());
  CHECK(Equal(out, grey));
  REQUIRE(ReadImageGrey(pgm.c_str(), Storage(storage), &out, &e).ok());
  CHECK(Equal(out, grey));
  REQUIRE(ReadImageGrey(jpg.c_str(), Storage(storage), &out, &e, 2).ok());
  CHECK(out.width() == 6);
  ImageSize size;
  REQUIRE(ReadImageSize(jpg.c_str(), &size, &e).ok());
  CHECK(size.width == w);
  CHECK(size.height == h);
  REQUIRE(ReadImageSize(png.c_str(), &size, &e, 2).ok());
  CHECK(size.width == 6);
  CHECK(size.height == 5);
  REQUIRE(ReadImageSize(pgm.c_str(), &size, &e).ok());
  CHECK(size.height == h);

  const std::string missing = TempPath("no_such_image.png");
  CHECK(ReadImageGrey(missing.c_str(), Storage(storage), &out, &e) == Status::Unavailable());
  CHECK(std::string(e.file) == missing);
  CHECK(std::strstr(e.reason, "cannot open") != nullptr);
  CHECK(ReadImageGrey("/tmp", Storage(storage), &out, &e) == Status::Unavailable());
  CHECK(ReadImageGrey("", Storage(storage), &out, &e) == Status::Unavailable());
  CHECK(ReadImageGrey(nullptr, Storage(storage), &out, &e) == Status::Unavailable());
  const std::string text = TempPath("img_text.png");
  WriteText(text, "this is not an image\n");
  CHECK(ReadImageGrey(text.c_str(), Storage(storage), &out, &e) == Status::DataLoss());
  CHECK(std::strstr(e.reason, "unknown image format") != nullptr);
  const std::string empty = TempPath("img_empty.jpg");
  WriteText(empty, "");
  CHECK(ReadImageGrey(empty.c_str(), Storage(storage), &out, &e) == Status::DataLoss());
  Bytes tiny(5);
  CHECK(ReadImageGrey(png.c_str(), Storage(tiny), &out, &e) == Status::OutOfRange());
  CHECK(std::string(e.file) == png);
  CHECK(ReadImageGrey(png.c_str(), Storage(storage), &out, &e, 0) == Status::InvalidArgument());
  for (const std::string& p : {png, pgm, jpg, text, empty}) ::unlink(p.c_str());
}

namespace {
/// A PNG signature + IHDR chunk (valid CRC) for a width x height 8-bit RGB image, no data.
Bytes PngHeaderOnly(std::uint32_t width, std::uint32_t height) {
  Bytes b = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R'};
  for (std::uint32_t v : {width, height}) {
    for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(v >> s));
  }
  b.insert(b.end(), {8, 2, 0, 0, 0});  // 8-bit, RGB, deflate, adaptive filter, no interlace
  const uLong crc = crc32(0L, b.data() + 12, 17);
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(crc >> s));
  // An empty IDAT, so png_read_info() stops there (the pixel data are missing).
  const Bytes idat = {0, 0, 0, 0, 'I', 'D', 'A', 'T'};
  b.insert(b.end(), idat.begin(), idat.end());
  const uLong idat_crc = crc32(0L, idat.data() + 4, 4);
  for (int s = 24; s >= 0; s -= 8) b.push_back(static_cast<std::uint8_t>(idat_crc >> s));
  return b;
}
}  // namespace

TEST_CASE("Hostile headers: huge sizes are refused before any pixel buffer is allocated") {
  Bytes storage(64);
  GreyView out;
  ReadError e;
  // Over kMaxImageSide: libpng's user limit (set to kMaxImageSide) refuses it.
  CHECK(DecodePngGrey(View(PngHeaderOnly(40000, 10)), Storage(storage), &out, &e) ==
        Status::DataLoss());
  INFO(e.reason);
  CHECK(std::strstr(e.reason, "IHDR") != nullptr);  // libpng: "Invalid IHDR data"
  // Within the limits but larger than the storage: OutOfRange from the header alone.
  CHECK(DecodePngGrey(View(PngHeaderOnly(20000, 20000)), Storage(storage), &out, &e) ==
        Status::OutOfRange());
  ImageSize size;
  const std::string path = TempPath("huge_header.png");
  WriteBytes(path, PngHeaderOnly(20000, 20000));
  INFO(e.reason);
  REQUIRE(ReadImageSize(path.c_str(), &size, &e).ok());
  CHECK(size.width == 20000);
  ::unlink(path.c_str());
  // The same for PNM and a JPEG whose SOF0 claims 60000 x 60000.
  CHECK(DecodePnmGrey(View(Text("P5 30000 30000 255\n")), Storage(storage), &out, &e) ==
        Status::OutOfRange());
  Bytes jpeg = EncodeJpeg(Pattern(8, 8, 1), 8, 8, 1, 90);
  for (std::size_t i = 2; i + 8 < jpeg.size(); ++i) {
    if (jpeg[i] == 0xFF && jpeg[i + 1] == 0xC0) {  // SOF0: FF C0 len(2) precision(1) H(2) W(2)
      jpeg[i + 5] = 0xEA;
      jpeg[i + 6] = 0x60;
      jpeg[i + 7] = 0xEA;
      jpeg[i + 8] = 0x60;
      break;
    }
  }
  CHECK(DecodeJpegGrey(View(jpeg), Storage(storage), &out, &e) == Status::OutOfRange());
}

TEST_CASE("Random corruption of PNM, PNG and JPEG data never crashes (seeded byte flips)") {
  const int w = 24, h = 16;
  const Bytes rgb = Pattern(w, h, 3, 9);
  const Bytes files[] = {EncodePnm(rgb, w, h, 3), EncodePng(rgb, w, h, PNG_COLOR_TYPE_RGB, 8),
                         EncodePng(rgb, w, h, PNG_COLOR_TYPE_RGB, 8, true),
                         EncodeJpeg(rgb, w, h, 3, 80), EncodeJpeg(rgb, w, h, 3, 80, true)};
  Bytes storage(w * h);
  GreyView out;
  ReadError e;
  std::uint32_t state = 12345;
  auto next = [&state]() {
    state = state * 1664525U + 1013904223U;
    return state >> 8;
  };
  int ok = 0, data_loss = 0, other = 0;
  for (const Bytes& file : files) {
    for (int trial = 0; trial < 300; ++trial) {
      Bytes bad = file;
      const int flips = 1 + static_cast<int>(next() % 4);
      for (int k = 0; k < flips; ++k) {
        const std::size_t at = 2 + next() % (bad.size() - 2);  // keep the magic bytes
        bad[at] = static_cast<std::uint8_t>(next());
      }
      const Status s = DecodeImageGrey(View(bad), Storage(storage), &out, &e);
      if (s.ok()) {
        ++ok;
      } else if (s == Status::DataLoss()) {
        ++data_loss;
      } else {
        ++other;  // e.g. OutOfRange when a size field was hit
        CHECK((s == Status::OutOfRange()));
      }
    }
  }
  MESSAGE("random corruption: ", ok, " decoded, ", data_loss, " DataLoss, ", other, " other");
  CHECK(data_loss > 300);
}
