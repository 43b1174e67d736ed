// ImageSequenceSource: a FrameSource over a list of image files with timestamps, read one at a
// time with an ImageDecoder into the caller's storage (8-bit grey, tightly packed, optional 2x2
// box downsampling). The concrete sources (ImageFolderSource, TumSource, EurocSource,
// TsukubaSource) only build the list in their Open().
//
// Next(): NotFound after the last frame; a frame that cannot be read (Unavailable: missing file;
// DataLoss: corrupt; OutOfRange: larger than the storage; DataLoss: a size that differs from
// the camera's resolution when the source has a camera) fails with error() naming the image
// file and, in the reason, the list file's line; that frame is then skipped (the next call reads
// the following one), and `out` is untouched. Frame::index is the frame's position in the list
// (so it counts from 0 since Open(), skipped frames and Seek() included).
// Camera(): the camera set by the source (EuRoC, Tsukuba) or by SetCamera(), at the delivered
// (downsampled) resolution; NotFound otherwise.
// Downsampled intrinsics (ScaleForDownsample): fx / 2, fy / 2, cx' = (cx - 0.5) / 2,
// cy' = (cy - 0.5) / 2 (pixel centres at integer coordinates: output pixel u' averages input
// pixels 2u' and 2u' + 1, centred at 2u' + 0.5), size floor(W / 2) x floor(H / 2); distortion
// coefficients unchanged (they act on normalised coordinates).
// Memory: the list (std::string per frame) and the decoder's buffers, allocated in Open() and on
// the first frames; nothing per frame after that (libjpeg / libpng allocate their own state).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rbslam/port_file/frame_source.h"
#include "rbslam/port_file/image_reader.h"

namespace rbslam::port_file {

/// `camera` (at full resolution) as delivered with `downsample` (1 or 2); see above.
Result<PinholeCamera<float>> ScaleForDownsample(const PinholeCamera<float>& camera,
                                                int downsample);

class ImageSequenceSource : public FrameSource {
 public:
  [[nodiscard]] Status Next(Span<std::uint8_t> storage, Frame* out) override;
  [[nodiscard]] Result<PinholeCamera<float>> Camera() const override;
  [[nodiscard]] std::int64_t frame_count() const override {
    return static_cast<std::int64_t>(paths_.size());
  }
  [[nodiscard]] const ReadError& error() const override { return error_; }

  /// Intrinsics at the DELIVERED resolution (after downsampling); Next() then checks every
  /// frame's size against it.
  void SetCamera(const PinholeCamera<float>& camera);
  void ClearCamera() { has_camera_ = false; }
  /// Back to the first frame.
  void Rewind() { next_ = 0; }
  /// The next Next() reads frame `index` (0 .. frame_count()); OutOfRange otherwise.
  Status Seek(std::int64_t index);
  [[nodiscard]] int downsample() const { return downsample_; }
  /// File and timestamp [s] of frame i (0 <= i < frame_count()).
  [[nodiscard]] const std::string& frame_path(std::int64_t i) const {
    return paths_[static_cast<std::size_t>(i)];
  }
  [[nodiscard]] double frame_timestamp(std::int64_t i) const {
    return timestamps_[static_cast<std::size_t>(i)];
  }
  /// Size of frame i as Next() would deliver it (reads the file's header).
  Status FrameSize(std::int64_t i, ImageSize* size);

 protected:
  /// Starts a new list (clears frames, camera and error; checks downsample).
  Status Reset(const char* list_path, int downsample);
  /// Appends a frame: its file, timestamp [s] and the list's line that named it (0: none).
  void Add(std::string path, double timestamp_s, std::uint32_t list_line);
  /// The camera at full resolution; scaled here for the downsampling.
  Status SetFullResolutionCamera(const PinholeCamera<float>& camera);
  ReadError& mutable_error() { return error_; }
  /// The list file's path (owned: error().file may point at it).
  [[nodiscard]] const std::string& list_path() const { return list_path_; }

 private:
  std::vector<std::string> paths_;
  std::vector<double> timestamps_;
  std::vector<std::uint32_t> lines_;
  std::string list_path_;
  std::size_t next_ = 0;
  int downsample_ = 1;
  bool has_camera_ = false;
  PinholeCamera<float> camera_;
  ImageDecoder decoder_;
  ReadError error_;
};

/// True if `name` ends in an image extension (.png .jpg .jpeg .pgm .ppm .pnm), any case.
bool HasImageExtension(const char* name);

}  // namespace rbslam::port_file
