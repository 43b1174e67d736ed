// ImageFolderSource: every image file of one folder (names ending in .png .jpg .jpeg .pgm .ppm
// .pnm, any case; hidden files and subfolders skipped), in byte-wise sorted name order (so
// zero-padded numbers sort by number). Timestamps: the frame index [s], or, with a timestamps
// file, its first field per data line (one line per image, in the same sorted order; '#' lines
// and blank lines skipped; further fields ignored; timestamps must not decrease; the count must
// equal the images'). Camera(): NotFound unless SetCamera() was called.
// Open(): Unavailable (folder missing), NotFound (no image in it), DataLoss (timestamps file
// rows), InvalidArgument (downsample).
// Size: see ImageSequenceSource (heap: one std::string per frame).
#pragma once

#include "rbslam/port_file/image_sequence.h"

namespace rbslam::port_file {

class ImageFolderSource : public ImageSequenceSource {
 public:
  Status Open(const char* folder, int downsample = 1, const char* timestamps_path = nullptr);

 private:
  std::string timestamps_path_;  ///< owned copy (error().file may point at it)
};

}  // namespace rbslam::port_file
