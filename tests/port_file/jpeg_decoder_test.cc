// DecodeJpegGrey (JPEG from memory): good images, sizes, downsampling, storage limits, and
// corrupt / truncated data (fixtures encoded with libjpeg at run time).
#include <doctest/doctest.h>

#include <cstdlib>
#include <cstring>

#include "image_fixtures.h"
#include "rbslam/port_file/image_reader.h"

using rbslam::Span;
using rbslam::Status;
using rbslam::vision::GreyView;
using namespace rbslam::port_file;
using namespace rbslam::test;

namespace {
Span<const std::uint8_t> View(const Bytes& b) { return Span<const std::uint8_t>(b.data(), b.size()); }
Span<std::uint8_t> Storage(Bytes& b) { return Span<std::uint8_t>(b.data(), b.size()); }

int MaxAbsDiff(const GreyView& img, const Bytes& ref) {
  int worst = 0;
  for (int y = 0; y < img.height(); ++y) {
    for (int x = 0; x < img.width(); ++x) {
      const int d = std::abs(int{img.at(x, y)} - int{ref[static_cast<std::size_t>(y * img.width() + x)]});
      if (d > worst) worst = d;
    }
  }
  return worst;
}
}  // namespace

TEST_CASE("DecodeJpegGrey: a grey JPEG decodes to its pixels (quality 100), tightly packed") {
  const int w = 37, h = 23;  // not multiples of 8 or 16
  const Bytes pixels = Smooth(w, h, 1);
  const Bytes jpeg = EncodeJpeg(pixels, w, h, 1, 100);
  Bytes storage(w * h);
  GreyView out;
  ReadError error;
  REQUIRE(DecodeJpegGrey(View(jpeg), Storage(storage), &out, &error).ok());
  CHECK(out.width() == w);
  CHECK(out.height() == h);
  CHECK(out.stride_bytes() == w);
  CHECK(out.data() == storage.data());
  CHECK(MaxAbsDiff(out, pixels) <= 2);
  CHECK(error.status.ok());
  CHECK(std::strcmp(error.file, "(memory)") == 0);
}

TEST_CASE("DecodeJpegGrey: a colour JPEG gives its BT.601 luma; progressive too") {
  const int w = 32, h = 16;
  Bytes rgb(static_cast<std::size_t>(w * h * 3));
  for (std::size_t i = 0; i < rgb.size(); i += 3) {
    rgb[i] = 200;
    rgb[i + 1] = 100;
    rgb[i + 2] = 50;
  }
  const int expected = RgbToGrey(200, 100, 50);  // (77*200 + 150*100 + 29*50 + 128) >> 8 = 124
  CHECK(expected == 124);
  for (bool progressive : {false, true}) {
    const Bytes jpeg = EncodeJpeg(rgb, w, h, 3, 95, progressive);
    Bytes storage(w * h, 0);
    GreyView out;
    REQUIRE(DecodeJpegGrey(View(jpeg), Storage(storage), &out, nullptr).ok());
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) CHECK(std::abs(int{out.at(x, y)} - expected) <= 2);
    }
  }
}

TEST_CASE("DecodeJpegGrey: downsample 2 is the 2x2 box average of the full decode (odd sizes)") {
  const int w = 41, h = 29;
  const Bytes jpeg = EncodeJpeg(Pattern(w, h, 1), w, h, 1, 90);
  Bytes full(w * h);
  GreyView big;
  REQUIRE(DecodeJpegGrey(View(jpeg), Storage(full), &big, nullptr).ok());
  Bytes half(w * h);
  GreyView small;
  REQUIRE(DecodeJpegGrey(View(jpeg), Storage(half), &small, nullptr, 2).ok());
  CHECK(small.width() == 20);
  CHECK(small.height() == 14);
  CHECK(small.stride_bytes() == 20);
  for (int y = 0; y < small.height(); ++y) {
    for (int x = 0; x < small.width(); ++x) {
      const int sum = big.at(2 * x, 2 * y) + big.at(2 * x + 1, 2 * y) + big.at(2 * x, 2 * y + 1) +
                      big.at(2 * x + 1, 2 * y + 1);
      REQUIRE(int{small.at(x, y)} == (sum + 2) / 4);
    }
  }
  // Exactly 20 x 14 bytes is enough; one less is not.
  Bytes exact(20 * 14);
  CHECK(DecodeJpegGrey(View(jpeg), Storage(exact), &small, nullptr, 2).ok());
  Bytes short_by_one(20 * 14 - 1);
  CHECK(DecodeJpegGrey(View(jpeg), Storage(short_by_one), &small, nullptr, 2) ==
        Status::OutOfRange());
  CHECK(DecodeJpegGrey(View(jpeg), Storage(full), &small, nullptr, 3) ==
        Status::InvalidArgument());
}

TEST_CASE("DecodeJpegGrey: storage one byte short is OutOfRange and leaves `out` untouched") {
  const int w = 16, h = 8;
  const Bytes jpeg = EncodeJpeg(Pattern(w, h, 1), w, h, 1, 90);
  Bytes storage(w * h - 1);
  std::uint8_t sentinel = 7;
  GreyView out(&sentinel, 1, 1);
  ReadError error;
  CHECK(DecodeJpegGrey(View(jpeg), Storage(storage), &out, &error) == Status::OutOfRange());
  CHECK(out.data() == &sentinel);
  CHECK(std::strstr(error.reason, "128 bytes") != nullptr);
  Bytes empty_storage;
  CHECK(DecodeJpegGrey(View(jpeg), Storage(empty_storage), &out, &error) == Status::OutOfRange());
}

TEST_CASE("DecodeJpegGrey: every truncation and garbage is DataLoss, never a crash") {
  const int w = 48, h = 32;
  const Bytes jpeg = EncodeJpeg(Pattern(w, h, 3), w, h, 3, 85);
  Bytes storage(w * h);
  GreyView out;
  ReadError error;
  REQUIRE(DecodeJpegGrey(View(jpeg), Storage(storage), &out, &error).ok());
  int checked = 0;
  // Cut anywhere before the final EOI marker (the last 2 bytes).
  for (std::size_t n = 0; n + 2 < jpeg.size(); n += (n < 700 ? 1 : 7)) {
    Bytes cut(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(n));
    GreyView o;
    const Status s = DecodeJpegGrey(View(cut), Storage(storage), &o, &error);
    INFO("cut at ", n, " of ", jpeg.size(), ": ", error.reason);
    REQUIRE(s == Status::DataLoss());
    CHECK(error.reason[0] != '\0');
    ++checked;
  }
  CHECK(checked > 100);
  // Truncated in the entropy-coded data: the reason is libjpeg's premature-end warning.
  Bytes half(jpeg.begin(), jpeg.begin() + static_cast<std::ptrdiff_t>(jpeg.size() * 3 / 4));
  CHECK(DecodeJpegGrey(View(half), Storage(storage), &out, &error) == Status::DataLoss());
  CHECK(std::strstr(error.reason, "JPEG") != nullptr);

  Bytes garbage(jpeg.begin(), jpeg.begin() + 3);  // a JPEG magic then noise
  for (int i = 0; i < 500; ++i) garbage.push_back(static_cast<std::uint8_t>((i * 37 + 11) & 255));
  CHECK(DecodeJpegGrey(View(garbage), Storage(storage), &out, &error) == Status::DataLoss());
  Bytes text = {'h', 'e', 'l', 'l', 'o'};
  CHECK(DecodeJpegGrey(View(text), Storage(storage), &out, &error) == Status::DataLoss());
  CHECK(DecodeJpegGrey(Span<const std::uint8_t>(), Storage(storage), &out, &error) ==
        Status::DataLoss());
  // Flipped bytes in the scan: either decoded (the damage was harmless) or DataLoss.
  for (std::size_t at = jpeg.size() / 2; at + 2 < jpeg.size(); at += 13) {
    Bytes bad = jpeg;
    bad[at] = static_cast<std::uint8_t>(bad[at] ^ 0x5A);
    const Status s = DecodeJpegGrey(View(bad), Storage(storage), &out, &error);
    CHECK((s.ok() || s == Status::DataLoss()));
  }
}

TEST_CASE("ImageDecoder reuses its buffers: many decodes of different sizes give the same pixels") {
  ImageDecoder decoder;
  const Bytes a = EncodeJpeg(Pattern(64, 48, 1), 64, 48, 1, 90);
  const Bytes b = EncodeJpeg(Pattern(9, 5, 1, 3), 9, 5, 1, 90);
  Bytes s1(64 * 48), s2(64 * 48);
  GreyView first, again;
  REQUIRE(decoder.DecodeJpeg(View(a), Storage(s1), &first, nullptr, 2).ok());
  REQUIRE(decoder.DecodeJpeg(View(b), Storage(s2), &again, nullptr, 2).ok());
  CHECK(again.width() == 4);
  REQUIRE(decoder.DecodeJpeg(View(a), Storage(s2), &again, nullptr, 2).ok());
  CHECK(std::memcmp(s1.data(), s2.data(), 32 * 24) == 0);
}
