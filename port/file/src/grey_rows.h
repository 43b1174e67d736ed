// GreyRowSink: where the image back ends (PNM, PNG, JPEG) put their decoded rows. A back end
// produces full-resolution 8-bit grey rows one at a time (Row(), then Push()); the sink writes
// them into the caller's storage, either as they are or 2x2 box-averaged (downsample 2:
// Y = (a + b + c + d + 2) >> 2, output floor(W/2) x floor(H/2), the odd last row and column
// dropped). All buffers are set up in Begin() (which may grow the decoder's scratch vector);
// Row() and Push() never allocate, so they are safe between setjmp() and longjmp().
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rbslam/base/span.h"
#include "rbslam/base/status.h"
#include "rbslam/port_file/image_reader.h"
#include "rbslam/port_file/read_error.h"
#include "rbslam/vision/image_view.h"

namespace rbslam::port_file::internal {

/// What a back end decodes into. `size_only` set: parse the header only and fill it.
struct GreyTarget {
  Span<std::uint8_t> storage;               ///< caller's pixel storage (tightly packed)
  int downsample = 1;                       ///< 1 or 2 [-]
  std::vector<std::uint8_t>* scratch = nullptr;  ///< the decoder's reusable row buffers
  ImageSize* size_only = nullptr;           ///< header-only request (no pixels written)
};

/// The delivered size of a W x H image with `downsample`; OutOfRange (with a reason) when a side
/// is <= 0, above kMaxImageSide, or 1 px with downsample 2.
Status OutputSize(std::int64_t width, std::int64_t height, int downsample, ImageSize* size,
                  ReadError* error);

class GreyRowSink {
 public:
  /// Checks the size against the storage, sets up the row buffers plus `extra_bytes` for the
  /// back end (extra()).
  Status Begin(std::int32_t width, std::int32_t height, const GreyTarget& target,
               ReadError* error, std::size_t extra_bytes = 0);
  /// Buffer for the back end's own rows (extra_bytes long).
  [[nodiscard]] std::uint8_t* extra() const { return extra_; }
  /// Where the next full-resolution grey row (width bytes) goes.
  std::uint8_t* Row() const;
  /// The row from Row() is complete.
  void Push();
  /// The delivered image (valid once every row was pushed).
  [[nodiscard]] vision::GreyView View() const;
  [[nodiscard]] std::int32_t rows_pushed() const { return y_; }

 private:
  std::uint8_t* storage_ = nullptr;
  std::uint8_t* pair_ = nullptr;  ///< two full-width rows (downsample 2) or a spare row
  std::uint8_t* extra_ = nullptr;
  std::int32_t in_width_ = 0;
  std::int32_t in_height_ = 0;
  std::int32_t out_width_ = 0;
  std::int32_t out_height_ = 0;
  std::int32_t y_ = 0;  ///< full-resolution rows pushed so far
  int downsample_ = 1;
};

/// The back ends. `error` is never null; the format's name is in every reason.
Status DecodePnmInto(Span<const std::uint8_t> data, const GreyTarget& target,
                     vision::GreyView* out, ReadError* error);
Status DecodePngInto(Span<const std::uint8_t> data, const GreyTarget& target,
                     vision::GreyView* out, ReadError* error);
Status DecodeJpegInto(Span<const std::uint8_t> data, const GreyTarget& target,
                      vision::GreyView* out, ReadError* error);

}  // namespace rbslam::port_file::internal
