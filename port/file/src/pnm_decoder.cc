// PNM back end: P2 / P5 (grey) and P3 / P6 (RGB), Netpbm's definitions: a header of magic,
// width, height and maxval separated by whitespace, '#' comments to the end of a line anywhere
// before maxval; binary rasters start after exactly one whitespace byte following maxval, with
// two big-endian bytes per sample when maxval > 255. Trailing bytes after the raster (a second
// image) are ignored.
#include <cstdio>

#include "grey_rows.h"

namespace rbslam::port_file::internal {
namespace {

bool IsSpace(std::uint8_t c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f';
}

/// A cursor over the bytes that counts lines (1-based) for the error messages.
class PnmCursor {
 public:
  explicit PnmCursor(Span<const std::uint8_t> data) : data_(data) {}

  /// Skips whitespace and comments, then reads an unsigned decimal number <= limit.
  /// DataLoss with a reason in `error` otherwise.
  Status Number(const char* what, std::uint32_t limit, std::uint32_t* value, ReadError* error) {
    while (pos_ < data_.size()) {
      const std::uint8_t c = data_[pos_];
      if (c == '#') {
        while (pos_ < data_.size() && data_[pos_] != '\n') ++pos_;
      } else if (IsSpace(c)) {
        if (c == '\n') ++line_;
        ++pos_;
      } else {
        break;
      }
    }
    if (pos_ >= data_.size()) {
      return error->Set(Status::DataLoss(), line_, "PNM: truncated before %s", what);
    }
    if (data_[pos_] < '0' || data_[pos_] > '9') {
      return error->Set(Status::DataLoss(), line_, "PNM: %s is not a number (byte 0x%02x)",
                        what, data_[pos_]);
    }
    std::uint64_t v = 0;
    while (pos_ < data_.size() && data_[pos_] >= '0' && data_[pos_] <= '9') {
      v = v * 10 + (data_[pos_] - '0');
      if (v > limit) {
        return error->Set(Status::DataLoss(), line_, "PNM: %s over %u", what, limit);
      }
      ++pos_;
    }
    if (pos_ < data_.size() && !IsSpace(data_[pos_]) && data_[pos_] != '#') {
      return error->Set(Status::DataLoss(), line_, "PNM: %s followed by byte 0x%02x", what,
                        data_[pos_]);
    }
    *value = static_cast<std::uint32_t>(v);
    return Status::Ok();
  }

  void Skip(std::size_t n) { pos_ += n; }
  [[nodiscard]] std::size_t pos() const { return pos_; }
  [[nodiscard]] std::size_t remaining() const { return data_.size() - pos_; }
  [[nodiscard]] std::uint32_t line() const { return line_; }
  [[nodiscard]] const std::uint8_t* here() const { return data_.data() + pos_; }

 private:
  Span<const std::uint8_t> data_;
  std::size_t pos_ = 0;
  std::uint32_t line_ = 1;
};

std::uint8_t Scale(std::uint32_t v, std::uint32_t maxval) {
  if (maxval == 255) return static_cast<std::uint8_t>(v);
  return static_cast<std::uint8_t>((v * 255U + maxval / 2U) / maxval);
}

}  // namespace

Status DecodePnmInto(Span<const std::uint8_t> data, const GreyTarget& target,
                     vision::GreyView* out, ReadError* error) {
  if (data.size() < 2 || data[0] != 'P') {
    return error->Set(Status::DataLoss(), 1, "PNM: bad magic");
  }
  const std::uint8_t kind = data[1];
  if (kind != '2' && kind != '3' && kind != '5' && kind != '6') {
    return error->Set(Status::DataLoss(), 1, "PNM: unsupported magic P%c", kind);
  }
  const bool ascii = kind == '2' || kind == '3';
  const std::uint32_t channels = (kind == '3' || kind == '6') ? 3U : 1U;
  PnmCursor cursor(data);
  cursor.Skip(2);
  if (cursor.remaining() > 0 && !IsSpace(*cursor.here()) && *cursor.here() != '#') {
    return error->Set(Status::DataLoss(), 1, "PNM: bad magic");
  }
  std::uint32_t width = 0, height = 0, maxval = 0;
  RBSLAM_TRY(cursor.Number("width", 1U << 30, &width, error));
  RBSLAM_TRY(cursor.Number("height", 1U << 30, &height, error));
  RBSLAM_TRY(cursor.Number("maxval", 65535U, &maxval, error));
  error->line = cursor.line();
  if (maxval == 0) return error->Set(Status::DataLoss(), cursor.line(), "PNM: maxval 0");
  if (target.size_only != nullptr) {
    return OutputSize(width, height, target.downsample, target.size_only, error);
  }
  GreyRowSink sink;
  RBSLAM_TRY(sink.Begin(static_cast<std::int32_t>(width), static_cast<std::int32_t>(height),
                        target, error));
  error->line = 0;
  const std::uint32_t bytes_per_sample = maxval > 255 ? 2U : 1U;
  if (!ascii) {
    if (cursor.remaining() < 1) {
      return error->Set(Status::DataLoss(), cursor.line(), "PNM: no raster");
    }
    cursor.Skip(1);  // the single whitespace byte after maxval
    // 64-bit: W x H x 3 x 2 can pass 4 GB on 32-bit hosts before the storage check bounds it.
    const std::uint64_t needed = std::uint64_t{width} * height * channels * bytes_per_sample;
    if (std::uint64_t{cursor.remaining()} < needed) {
      return error->Set(Status::DataLoss(), 0, "PNM: truncated raster (%llu of %llu bytes)",
                        static_cast<unsigned long long>(cursor.remaining()),
                        static_cast<unsigned long long>(needed));
    }
  }
  const std::uint8_t* p = cursor.here();
  for (std::uint32_t y = 0; y < height; ++y) {
    std::uint8_t* row = sink.Row();
    for (std::uint32_t x = 0; x < width; ++x) {
      std::uint8_t c[3] = {0, 0, 0};
      for (std::uint32_t k = 0; k < channels; ++k) {
        std::uint32_t v = 0;
        if (ascii) {
          if (!cursor.Number("sample", 65535U, &v, error).ok()) {
            char why[sizeof(error->reason)];
            std::snprintf(why, sizeof(why), "%s", error->reason + 5);  // without "PNM: "
            return error->Set(Status::DataLoss(), cursor.line(), "PNM: pixel (%u, %u): %s", x,
                              y, why);
          }
        } else if (bytes_per_sample == 2) {
          v = (static_cast<std::uint32_t>(p[0]) << 8) | p[1];
          p += 2;
        } else {
          v = *p++;
        }
        if (v > maxval) {
          return error->Set(Status::DataLoss(), ascii ? cursor.line() : 0,
                            "PNM: pixel (%u, %u) sample %u over maxval %u", x, y, v, maxval);
        }
        c[k] = Scale(v, maxval);
      }
      row[x] = channels == 1 ? c[0] : RgbToGrey(c[0], c[1], c[2]);
    }
    sink.Push();
  }
  *out = sink.View();
  return Status::Ok();
}

}  // namespace rbslam::port_file::internal
