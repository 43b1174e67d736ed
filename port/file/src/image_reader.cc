#include "rbslam/port_file/image_reader.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "grey_rows.h"

namespace rbslam::port_file {
namespace internal {

Status OutputSize(std::int64_t width, std::int64_t height, int downsample, ImageSize* size,
                  ReadError* error) {
  if (width <= 0 || height <= 0) {
    return error->Set(Status::DataLoss(), error->line, "image size %lldx%lld is empty",
                      static_cast<long long>(width), static_cast<long long>(height));
  }
  if (width > kMaxImageSide || height > kMaxImageSide) {
    return error->Set(Status::OutOfRange(), error->line, "image size %lldx%lld over %d px",
                      static_cast<long long>(width), static_cast<long long>(height),
                      static_cast<int>(kMaxImageSide));
  }
  if (downsample == 2 && (width < 2 || height < 2)) {
    return error->Set(Status::OutOfRange(), error->line,
                      "image size %lldx%lld too small to downsample by 2",
                      static_cast<long long>(width), static_cast<long long>(height));
  }
  size->width = static_cast<std::int32_t>(width / downsample);
  size->height = static_cast<std::int32_t>(height / downsample);
  return Status::Ok();
}

Status GreyRowSink::Begin(std::int32_t width, std::int32_t height, const GreyTarget& target,
                          ReadError* error, std::size_t extra_bytes) {
  ImageSize size;
  RBSLAM_TRY(OutputSize(width, height, target.downsample, &size, error));
  const std::size_t needed =
      static_cast<std::size_t>(size.width) * static_cast<std::size_t>(size.height);
  if (needed > target.storage.size()) {
    return error->Set(Status::OutOfRange(), 0, "image %dx%d needs %zu bytes, storage has %zu",
                      static_cast<int>(size.width), static_cast<int>(size.height), needed,
                      target.storage.size());
  }
  const std::size_t pair_bytes = 2 * static_cast<std::size_t>(width);
  std::vector<std::uint8_t>& scratch = *target.scratch;
  if (scratch.size() < pair_bytes + extra_bytes) scratch.resize(pair_bytes + extra_bytes);
  storage_ = target.storage.data();
  pair_ = scratch.data();
  extra_ = scratch.data() + pair_bytes;
  in_width_ = width;
  in_height_ = height;
  out_width_ = size.width;
  out_height_ = size.height;
  downsample_ = target.downsample;
  y_ = 0;
  return Status::Ok();
}

std::uint8_t* GreyRowSink::Row() const {
  if (y_ >= in_height_) return pair_;  // more rows than announced: write them nowhere harmful
  if (downsample_ == 1) return storage_ + static_cast<std::size_t>(y_) * static_cast<std::size_t>(in_width_);
  return pair_ + static_cast<std::size_t>(y_ & 1) * static_cast<std::size_t>(in_width_);
}

void GreyRowSink::Push() {
  if (y_ >= in_height_) return;
  if (downsample_ == 2 && (y_ & 1) == 1 && y_ / 2 < out_height_) {
    const std::uint8_t* a = pair_;
    const std::uint8_t* b = pair_ + in_width_;
    std::uint8_t* dst = storage_ + static_cast<std::size_t>(y_ / 2) * static_cast<std::size_t>(out_width_);
    for (std::int32_t x = 0; x < out_width_; ++x) {
      const unsigned sum = 2U + a[2 * x] + a[2 * x + 1] + b[2 * x] + b[2 * x + 1];
      dst[x] = static_cast<std::uint8_t>(sum >> 2);
    }
  }
  ++y_;
}

vision::GreyView GreyRowSink::View() const {
  return vision::GreyView(storage_, out_width_, out_height_);
}

}  // namespace internal

namespace {

const char kMemory[] = "(memory)";

Status CheckDownsample(int downsample, ReadError* error) {
  if (downsample == 1 || downsample == 2) return Status::Ok();
  return error->Set(Status::InvalidArgument(), 0, "downsample %d (must be 1 or 2)", downsample);
}

using Backend = Status (*)(Span<const std::uint8_t>, const internal::GreyTarget&,
                           vision::GreyView*, ReadError*);

Status RunBackend(Backend backend, Span<const std::uint8_t> data, Span<std::uint8_t> storage,
                  vision::GreyView* out, ImageSize* size, ReadError* error, int downsample,
                  std::vector<std::uint8_t>* scratch) {
  RBSLAM_TRY(CheckDownsample(downsample, error));
  internal::GreyTarget target;
  target.storage = storage;
  target.downsample = downsample;
  target.scratch = scratch;
  target.size_only = size;
  vision::GreyView view;
  RBSLAM_TRY(backend(data, target, &view, error));
  if (out != nullptr && size == nullptr) *out = view;
  return Status::Ok();
}

}  // namespace

ImageFormat DetectImageFormat(Span<const std::uint8_t> head) {
  static const std::uint8_t kPng[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (head.size() >= 8 && std::memcmp(head.data(), kPng, 8) == 0) return ImageFormat::kPng;
  if (head.size() >= 3 && head[0] == 0xFF && head[1] == 0xD8 && head[2] == 0xFF) {
    return ImageFormat::kJpeg;
  }
  if (head.size() >= 2 && head[0] == 'P' &&
      (head[1] == '2' || head[1] == '3' || head[1] == '5' || head[1] == '6')) {
    return ImageFormat::kPnm;
  }
  return ImageFormat::kUnknown;
}

Status ImageDecoder::DecodeAny(Span<const std::uint8_t> data, Span<std::uint8_t> storage,
                               vision::GreyView* out, ImageSize* size, ReadError* error,
                               int downsample) {
  switch (DetectImageFormat(data)) {
    case ImageFormat::kPnm:
      return RunBackend(&internal::DecodePnmInto, data, storage, out, size, error, downsample,
                        &rows_);
    case ImageFormat::kPng:
      return RunBackend(&internal::DecodePngInto, data, storage, out, size, error, downsample,
                        &rows_);
    case ImageFormat::kJpeg:
      return RunBackend(&internal::DecodeJpegInto, data, storage, out, size, error, downsample,
                        &rows_);
    case ImageFormat::kUnknown:
      break;
  }
  if (data.empty()) return error->Set(Status::DataLoss(), 0, "empty image data");
  return error->Set(Status::DataLoss(), 0,
                    "unknown image format (first bytes %02x %02x %02x %02x)",
                    data.size() > 0 ? data[0] : 0, data.size() > 1 ? data[1] : 0,
                    data.size() > 2 ? data[2] : 0, data.size() > 3 ? data[3] : 0);
}

Status ImageDecoder::Decode(Span<const std::uint8_t> data, Span<std::uint8_t> storage,
                            vision::GreyView* out, ReadError* error, int downsample) {
  ReadError local;
  if (error == nullptr) error = &local;
  error->Clear();
  error->file = kMemory;
  return DecodeAny(data, storage, out, nullptr, error, downsample);
}

Status ImageDecoder::DecodeJpeg(Span<const std::uint8_t> jpeg, Span<std::uint8_t> storage,
                                vision::GreyView* out, ReadError* error, int downsample) {
  ReadError local;
  if (error == nullptr) error = &local;
  error->Clear();
  error->file = kMemory;
  return RunBackend(&internal::DecodeJpegInto, jpeg, storage, out, nullptr, error, downsample,
                    &rows_);
}

Status ImageDecoder::DecodePng(Span<const std::uint8_t> png, Span<std::uint8_t> storage,
                               vision::GreyView* out, ReadError* error, int downsample) {
  ReadError local;
  if (error == nullptr) error = &local;
  error->Clear();
  error->file = kMemory;
  return RunBackend(&internal::DecodePngInto, png, storage, out, nullptr, error, downsample,
                    &rows_);
}

Status ImageDecoder::DecodePnm(Span<const std::uint8_t> pnm, Span<std::uint8_t> storage,
                               vision::GreyView* out, ReadError* error, int downsample) {
  ReadError local;
  if (error == nullptr) error = &local;
  error->Clear();
  error->file = kMemory;
  return RunBackend(&internal::DecodePnmInto, pnm, storage, out, nullptr, error, downsample,
                    &rows_);
}

Status ImageDecoder::ReadFile(const char* path, ReadError* error) {
  error->Clear();
  error->file = path != nullptr ? path : "";
  if (path == nullptr || path[0] == '\0') {
    return error->Set(Status::Unavailable(), 0, "no image path given");
  }
  std::FILE* f = std::fopen(path, "rb");
  if (f == nullptr) {
    return error->Set(Status::Unavailable(), 0, "cannot open: %s", std::strerror(errno));
  }
  struct stat st;
  if (::fstat(::fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
    std::fclose(f);
    return error->Set(Status::Unavailable(), 0, "not a regular file");
  }
  constexpr long long kMaxFileBytes = 512LL << 20;
  if (st.st_size > kMaxFileBytes) {
    std::fclose(f);
    return error->Set(Status::OutOfRange(), 0, "file of %lld bytes over the %lld-byte limit",
                      static_cast<long long>(st.st_size), kMaxFileBytes);
  }
  const std::size_t bytes = static_cast<std::size_t>(st.st_size);
  file_.resize(bytes);
  const std::size_t got = bytes > 0 ? std::fread(file_.data(), 1, bytes, f) : 0;
  const bool failed = std::ferror(f) != 0;
  std::fclose(f);
  if (failed || got != bytes) {
    return error->Set(Status::Unavailable(), 0, "read %zu of %zu bytes", got, bytes);
  }
  return Status::Ok();
}

Status ImageDecoder::Read(const char* path, Span<std::uint8_t> storage, vision::GreyView* out,
                          ReadError* error, int downsample) {
  ReadError local;
  if (error == nullptr) error = &local;
  RBSLAM_TRY(ReadFile(path, error));
  return DecodeAny(Span<const std::uint8_t>(file_.data(), file_.size()), storage, out, nullptr,
                   error, downsample);
}

Status ImageDecoder::ReadSize(const char* path, ImageSize* size, ReadError* error,
                              int downsample) {
  ReadError local;
  if (error == nullptr) error = &local;
  RBSLAM_TRY(ReadFile(path, error));
  ImageSize s;
  RBSLAM_TRY(DecodeAny(Span<const std::uint8_t>(file_.data(), file_.size()),
                       Span<std::uint8_t>(), nullptr, &s, error, downsample));
  if (size != nullptr) *size = s;
  return Status::Ok();
}

Status DecodeJpegGrey(Span<const std::uint8_t> jpeg, Span<std::uint8_t> storage,
                      vision::GreyView* out, ReadError* error, int downsample) {
  ImageDecoder decoder;
  return decoder.DecodeJpeg(jpeg, storage, out, error, downsample);
}

Status DecodePngGrey(Span<const std::uint8_t> png, Span<std::uint8_t> storage,
                     vision::GreyView* out, ReadError* error, int downsample) {
  ImageDecoder decoder;
  return decoder.DecodePng(png, storage, out, error, downsample);
}

Status DecodePnmGrey(Span<const std::uint8_t> pnm, Span<std::uint8_t> storage,
                     vision::GreyView* out, ReadError* error, int downsample) {
  ImageDecoder decoder;
  return decoder.DecodePnm(pnm, storage, out, error, downsample);
}

Status DecodeImageGrey(Span<const std::uint8_t> data, Span<std::uint8_t> storage,
                       vision::GreyView* out, ReadError* error, int downsample) {
  ImageDecoder decoder;
  return decoder.Decode(data, storage, out, error, downsample);
}

Status ReadImageGrey(const char* path, Span<std::uint8_t> storage, vision::GreyView* out,
                     ReadError* error, int downsample) {
  ImageDecoder decoder;
  return decoder.Read(path, storage, out, error, downsample);
}

Status ReadImageSize(const char* path, ImageSize* size, ReadError* error, int downsample) {
  ImageDecoder decoder;
  return decoder.ReadSize(path, size, error, downsample);
}

}  // namespace rbslam::port_file
