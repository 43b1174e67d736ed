#include "fake_v4l2_device.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <linux/videodev2.h>

#include <jpeglib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace rbslam::port_v4l2::testing {
namespace {

constexpr off_t kOffsetStep = 0x100000;  // page-aligned mmap cookie per buffer
constexpr std::uint8_t kPadByte = 0xEE;
constexpr std::uint8_t kU = 0x5A;
constexpr std::uint8_t kV = 0xC8;

template <std::size_t N>
void CopyString(std::uint8_t (&dst)[N], const std::string& src) {
  std::memset(dst, 0, N);
  std::memcpy(dst, src.data(), std::min(src.size(), N - 1));
}

const char* FormatDescription(std::uint32_t fourcc) {
  switch (fourcc) {
    case V4L2_PIX_FMT_GREY: return "8-bit Greyscale";
    case V4L2_PIX_FMT_YUYV: return "YUYV 4:2:2";
    case V4L2_PIX_FMT_MJPEG: return "Motion-JPEG";
    default: return "Other";
  }
}

// Encodes a packed grey image as a 3-component YCbCr 4:2:2 JPEG (Cb = Cr = 128).
std::vector<std::uint8_t> EncodeJpeg(const std::vector<std::uint8_t>& grey, std::uint32_t width,
                                     std::uint32_t height, int quality) {
  jpeg_compress_struct cinfo;
  jpeg_error_mgr jerr;
  cinfo.err = jpeg_std_error(&jerr);
  jpeg_create_compress(&cinfo);
  unsigned char* out = nullptr;
  unsigned long out_size = 0;
  jpeg_mem_dest(&cinfo, &out, &out_size);
  cinfo.image_width = width;
  cinfo.image_height = height;
  cinfo.input_components = 3;
  cinfo.in_color_space = JCS_YCbCr;
  jpeg_set_defaults(&cinfo);
  jpeg_set_colorspace(&cinfo, JCS_YCbCr);
  cinfo.comp_info[0].h_samp_factor = 2;
  cinfo.comp_info[0].v_samp_factor = 1;
  cinfo.comp_info[1].h_samp_factor = 1;
  cinfo.comp_info[1].v_samp_factor = 1;
  cinfo.comp_info[2].h_samp_factor = 1;
  cinfo.comp_info[2].v_samp_factor = 1;
  jpeg_set_quality(&cinfo, quality, TRUE);
  jpeg_start_compress(&cinfo, TRUE);
  std::vector<std::uint8_t> row(static_cast<std::size_t>(width) * 3);
  while (cinfo.next_scanline < cinfo.image_height) {
    const std::uint8_t* in = grey.data() + static_cast<std::size_t>(cinfo.next_scanline) * width;
    for (std::uint32_t x = 0; x < width; ++x) {
      row[3 * x] = in[x];
      row[3 * x + 1] = 128;
      row[3 * x + 2] = 128;
    }
    JSAMPROW rows[1] = {row.data()};
    jpeg_write_scanlines(&cinfo, rows, 1);
  }
  jpeg_finish_compress(&cinfo);
  std::vector<std::uint8_t> jpeg(out, out + out_size);
  jpeg_destroy_compress(&cinfo);
  std::free(out);
  return jpeg;
}

bool Fire(std::int64_t* at, std::int64_t frame) {
  if (*at >= 0 && *at == frame) {
    *at = -1;
    return true;
  }
  return false;
}

}  // namespace

FakeV4l2Device::FakeV4l2Device() : pattern_(&FakeV4l2Device::DefaultPattern) {}

FakeV4l2Device::~FakeV4l2Device() = default;

std::uint8_t FakeV4l2Device::DefaultPattern(std::int32_t x, std::int32_t y, std::int64_t frame) {
  return static_cast<std::uint8_t>((x + 2 * y + 3 * frame) % 251);
}

void FakeV4l2Device::SetPattern(Pattern pattern) {
  pattern_ = std::move(pattern);
  images_.clear();
}

void FakeV4l2Device::SetImages(std::vector<std::vector<std::uint8_t>> images,
                               std::int32_t width, std::int32_t height) {
  images_ = std::move(images);
  image_width_ = width;
  image_height_ = height;
}

std::uint8_t FakeV4l2Device::ExpectedPixel(std::int64_t frame, std::int32_t x,
                                           std::int32_t y) const {
  if (images_.empty()) return pattern_(x, y, frame);
  const auto& image = images_[static_cast<std::size_t>(frame % static_cast<std::int64_t>(images_.size()))];
  const std::int64_t sx = static_cast<std::int64_t>(x) * image_width_ / static_cast<std::int64_t>(width_);
  const std::int64_t sy = static_cast<std::int64_t>(y) * image_height_ / static_cast<std::int64_t>(height_);
  return image[static_cast<std::size_t>(sy * image_width_ + sx)];
}

const FakeV4l2Device::FdState* FakeV4l2Device::Find(int fd) const {
  for (const FdState& s : fds_) {
    if (s.fd == fd) return &s;
  }
  return nullptr;
}

std::uint32_t FakeV4l2Device::Caps() const {
  return config_.capabilities != 0
             ? config_.capabilities
             : (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING | V4L2_CAP_DEVICE_CAPS);
}
std::uint32_t FakeV4l2Device::DeviceCaps() const {
  return config_.device_caps != 0 ? config_.device_caps
                                  : (V4L2_CAP_VIDEO_CAPTURE | V4L2_CAP_STREAMING);
}

const std::vector<std::uint32_t>& FakeV4l2Device::Formats() const {
  static const std::vector<std::uint32_t> kDefault = {V4L2_PIX_FMT_GREY, V4L2_PIX_FMT_YUYV,
                                                      V4L2_PIX_FMT_MJPEG};
  return config_.formats.empty() ? kDefault : config_.formats;
}

const std::vector<V4l2FrameSize>& FakeV4l2Device::Sizes() const {
  static const std::vector<V4l2FrameSize> kDefault = {{160, 120}, {320, 240}, {640, 480}};
  return config_.sizes.empty() ? kDefault : config_.sizes;
}

int FakeV4l2Device::Open(const char* path, int flags) {
  if (faults_.open_errno != 0) return -faults_.open_errno;
  if (path == nullptr || config_.path != path || gone_) return -ENOENT;
  const int fd = next_fd_++;
  fds_.push_back({fd, (flags & O_NONBLOCK) != 0});
  return fd;
}

int FakeV4l2Device::Close(int fd) {
  for (auto it = fds_.begin(); it != fds_.end(); ++it) {
    if (it->fd != fd) continue;
    fds_.erase(it);
    if (owner_fd_ == fd) {  // the kernel stops streaming and frees unmapped buffers
      streaming_ = false;
      queue_.clear();
      owner_fd_ = -1;
      if (mappings_.empty()) buffers_.clear();
    }
    return 0;
  }
  return -EBADF;
}

int FakeV4l2Device::SetFormat(void* arg) {
  auto* fmt = static_cast<v4l2_format*>(arg);
  if (fmt->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
  if (faults_.s_fmt_errno != 0) return -faults_.s_fmt_errno;
  if (!buffers_.empty()) return -EBUSY;  // vb2: format is locked while buffers exist
  v4l2_pix_format& pix = fmt->fmt.pix;
  s_fmt_requests_.push_back(pix.pixelformat);
  const auto& formats = Formats();
  std::uint32_t chosen = pix.pixelformat;
  if (std::find(formats.begin(), formats.end(), chosen) == formats.end()) chosen = formats[0];
  if (faults_.refuse_all_formats) {
    chosen = V4L2_PIX_FMT_RGB24;
  } else if (faults_.refuse_format != 0 && chosen == faults_.refuse_format) {
    const auto it = std::find(formats.begin(), formats.end(), chosen);
    chosen = (it + 1 != formats.end()) ? *(it + 1) : V4L2_PIX_FMT_RGB24;
  }
  // Nearest supported size (by |dw| + |dh|), unless a fault forces one.
  V4l2FrameSize size = Sizes()[0];
  std::int64_t best = -1;
  for (const V4l2FrameSize& s : Sizes()) {
    const std::int64_t d = std::llabs(static_cast<std::int64_t>(s.width) - pix.width) +
                           std::llabs(static_cast<std::int64_t>(s.height) - pix.height);
    if (best < 0 || d < best) {
      best = d;
      size = s;
    }
  }
  if (config_.stepwise_sizes) {
    const V4l2FrameSize lo = Sizes().front();
    const V4l2FrameSize hi = Sizes().back();
    const std::uint32_t w = std::min(std::max(pix.width, lo.width), hi.width);
    const std::uint32_t h = std::min(std::max(pix.height, lo.height), hi.height);
    size = {lo.width + (w - lo.width) / 16 * 16, lo.height + (h - lo.height) / 8 * 8};
  }
  if (faults_.force_size.width != 0) size = faults_.force_size;
  pix.pixelformat = chosen;
  pix.width = size.width;
  pix.height = size.height;
  pix.field = V4L2_FIELD_NONE;
  if (chosen == V4L2_PIX_FMT_MJPEG) {
    pix.bytesperline = 0;
    pix.sizeimage = size.width * size.height * 2 + 4096;
  } else {
    const std::uint32_t bpp = chosen == V4L2_PIX_FMT_YUYV ? 2 : (chosen == V4L2_PIX_FMT_GREY ? 1 : 3);
    pix.bytesperline = size.width * bpp + config_.stride_padding;
    if (faults_.bad_bytesperline) pix.bytesperline = size.width * bpp / 2;
    pix.sizeimage = pix.bytesperline * size.height;
  }
  width_ = pix.width;
  height_ = pix.height;
  bytes_per_line_ = pix.bytesperline;
  size_image_ = pix.sizeimage;
  pixel_format_ = chosen;
  return 0;
}

int FakeV4l2Device::RequestBuffers(int fd, void* arg) {
  auto* req = static_cast<v4l2_requestbuffers*>(arg);
  if (req->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || req->memory != V4L2_MEMORY_MMAP) return -EINVAL;
  if (owner_fd_ >= 0 && owner_fd_ != fd) return -EBUSY;
  if (streaming_) return -EBUSY;
  if (!mappings_.empty()) return -EBUSY;  // vb2: buffers still mapped
  if (req->count == 0) {
    buffers_.clear();
    queue_.clear();
    owner_fd_ = -1;
    return 0;
  }
  if (faults_.reqbufs_errno != 0) return -faults_.reqbufs_errno;
  if (pixel_format_ == 0) return -EINVAL;
  std::uint32_t count = std::min(req->count, config_.max_buffers);
  if (faults_.reqbufs_grant >= 0) count = static_cast<std::uint32_t>(faults_.reqbufs_grant);
  buffers_.clear();
  queue_.clear();
  for (std::uint32_t i = 0; i < count; ++i) {
    Buffer b;
    b.memory.assign(size_image_, 0);
    buffers_.push_back(std::move(b));
  }
  owner_fd_ = count > 0 ? fd : -1;
  req->count = count;
  return 0;
}

std::size_t FakeV4l2Device::RenderFrame(std::int64_t frame, std::vector<std::uint8_t>* memory) {
  std::uint8_t* out = memory->data();
  if (pixel_format_ == V4L2_PIX_FMT_MJPEG) {
    std::vector<std::uint8_t> grey(static_cast<std::size_t>(width_) * height_);
    for (std::uint32_t y = 0; y < height_; ++y) {
      for (std::uint32_t x = 0; x < width_; ++x) {
        grey[static_cast<std::size_t>(y) * width_ + x] =
            ExpectedPixel(frame, static_cast<std::int32_t>(x), static_cast<std::int32_t>(y));
      }
    }
    const bool narrow = Fire(&faults_.small_jpeg_at, frame) && width_ > 16;
    if (narrow) {  // rows of width_ - 16 px, packed
      for (std::uint32_t y = 0; y < height_; ++y) {
        std::memmove(grey.data() + static_cast<std::size_t>(y) * (width_ - 16),
                     grey.data() + static_cast<std::size_t>(y) * width_, width_ - 16);
      }
    }
    std::vector<std::uint8_t> jpeg =
        EncodeJpeg(grey, narrow ? width_ - 16 : width_, height_, config_.jpeg_quality);
    if (Fire(&faults_.corrupt_jpeg_at, frame)) {
      for (std::size_t i = 2; i < jpeg.size(); i += 7) jpeg[i] = static_cast<std::uint8_t>(i * 13);
    }
    const std::size_t n = std::min(jpeg.size(), memory->size());
    std::memcpy(out, jpeg.data(), n);
    return n;
  }
  // Raw formats are written in place (no allocation: the tests guard the camera's Next).
  std::memset(out, kPadByte, memory->size());
  for (std::uint32_t y = 0; y < height_; ++y) {
    std::uint8_t* row = out + static_cast<std::size_t>(y) * bytes_per_line_;
    for (std::uint32_t x = 0; x < width_; ++x) {
      const std::uint8_t v =
          ExpectedPixel(frame, static_cast<std::int32_t>(x), static_cast<std::int32_t>(y));
      if (pixel_format_ == V4L2_PIX_FMT_YUYV) {
        row[2 * x] = v;
        row[2 * x + 1] = (x % 2 == 0) ? kU : kV;
      } else {
        row[x] = v;
      }
    }
  }
  return size_image_;
}

int FakeV4l2Device::Dequeue(const FdState& fd, void* arg) {
  auto* buf = static_cast<v4l2_buffer*>(arg);
  if (buf->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buf->memory != V4L2_MEMORY_MMAP) return -EINVAL;
  if (!streaming_) return -EINVAL;
  if (Fire(&faults_.dqbuf_eintr_at, next_frame_)) return -EINTR;
  if (Fire(&faults_.dqbuf_eagain_at, next_frame_)) return -EAGAIN;
  if (queue_.empty()) return fd.nonblocking ? -EAGAIN : -EINVAL;
  if (Fire(&faults_.dqbuf_eio_at, next_frame_)) {
    ++next_frame_;  // this frame is lost
    queue_error_ = true;  // like vb2_queue_error(): EIO until STREAMOFF
  }
  if (queue_error_) return -EIO;
  const std::uint32_t index = queue_.front();
  queue_.pop_front();
  Buffer& b = buffers_[index];
  b.queued = false;
  const std::int64_t frame = next_frame_++;
  std::size_t used = RenderFrame(frame, &b.memory);
  if (Fire(&faults_.short_frame_at, frame)) used /= 2;
  const double t = config_.first_timestamp_s + static_cast<double>(frame) * config_.frame_period_s;
  now_s_ = t + 0.002;  // dequeued 2 ms after capture
  std::memset(buf, 0, sizeof(*buf));
  buf->index = index;
  buf->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf->memory = V4L2_MEMORY_MMAP;
  buf->bytesused = static_cast<std::uint32_t>(used);
  buf->length = static_cast<std::uint32_t>(b.memory.size());
  buf->m.offset = static_cast<std::uint32_t>(index * kOffsetStep);
  buf->field = V4L2_FIELD_NONE;
  buf->sequence = static_cast<std::uint32_t>(frame - sequence_base_);
  buf->flags = config_.monotonic_timestamps ? V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC
                                            : V4L2_BUF_FLAG_TIMESTAMP_UNKNOWN;
  if (faults_.error_frames.count(frame) != 0) buf->flags |= V4L2_BUF_FLAG_ERROR;
  if (config_.monotonic_timestamps) {
    const std::int64_t us = static_cast<std::int64_t>(t * 1e6 + 0.5);
    buf->timestamp.tv_sec = static_cast<time_t>(us / 1000000);
    buf->timestamp.tv_usec = static_cast<suseconds_t>(us % 1000000);
  }
  return 0;
}

int FakeV4l2Device::Ioctl(int fd, unsigned long request, void* arg) {
  ++ioctl_calls_;
  const FdState* state = Find(fd);
  if (state == nullptr) return -EBADF;
  if (gone_) return -ENODEV;
  if (request == VIDIOC_DQBUF && streaming_ && Fire(&faults_.unplug_at, next_frame_)) {
    gone_ = true;
    return -ENODEV;
  }
  switch (request) {
    case VIDIOC_QUERYCAP: {
      if (faults_.querycap_errno != 0) return -faults_.querycap_errno;
      auto* cap = static_cast<v4l2_capability*>(arg);
      std::memset(cap, 0, sizeof(*cap));
      CopyString(cap->driver, config_.driver);
      CopyString(cap->card, config_.card);
      CopyString(cap->bus_info, "platform:fake");
      cap->version = (6u << 16) | (1u << 8);
      cap->capabilities = Caps();
      cap->device_caps = DeviceCaps();
      return 0;
    }
    case VIDIOC_ENUM_FMT: {
      auto* desc = static_cast<v4l2_fmtdesc*>(arg);
      if (desc->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || desc->index >= Formats().size()) return -EINVAL;
      const std::uint32_t fourcc = Formats()[desc->index];
      const std::uint32_t index = desc->index;
      std::memset(desc, 0, sizeof(*desc));
      desc->index = index;
      desc->type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
      desc->pixelformat = fourcc;
      desc->flags = fourcc == V4L2_PIX_FMT_MJPEG ? V4L2_FMT_FLAG_COMPRESSED : 0;
      CopyString(desc->description, FormatDescription(fourcc));
      return 0;
    }
    case VIDIOC_ENUM_FRAMESIZES: {
      if (!config_.enum_framesizes) return -ENOTTY;
      auto* size = static_cast<v4l2_frmsizeenum*>(arg);
      const auto& formats = Formats();
      if (config_.stepwise_sizes) {
        if (size->index != 0 ||
            std::find(formats.begin(), formats.end(), size->pixel_format) == formats.end()) {
          return -EINVAL;
        }
        size->type = V4L2_FRMSIZE_TYPE_STEPWISE;
        size->stepwise = {Sizes().front().width, Sizes().back().width, 16,
                          Sizes().front().height, Sizes().back().height, 8};
        return 0;
      }
      if (std::find(formats.begin(), formats.end(), size->pixel_format) == formats.end() ||
          size->index >= Sizes().size()) {
        return -EINVAL;
      }
      size->type = V4L2_FRMSIZE_TYPE_DISCRETE;
      size->discrete.width = Sizes()[size->index].width;
      size->discrete.height = Sizes()[size->index].height;
      return 0;
    }
    case VIDIOC_S_FMT:
      return SetFormat(arg);
    case VIDIOC_G_FMT: {
      auto* fmt = static_cast<v4l2_format*>(arg);
      if (fmt->type != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      fmt->fmt.pix.width = width_;
      fmt->fmt.pix.height = height_;
      fmt->fmt.pix.pixelformat = pixel_format_;
      fmt->fmt.pix.bytesperline = bytes_per_line_;
      fmt->fmt.pix.sizeimage = size_image_;
      return 0;
    }
    case VIDIOC_REQBUFS:
      return RequestBuffers(fd, arg);
    case VIDIOC_QUERYBUF: {
      auto* buf = static_cast<v4l2_buffer*>(arg);
      if (faults_.querybuf_errno != 0) return -faults_.querybuf_errno;
      if (buf->type != V4L2_BUF_TYPE_VIDEO_CAPTURE || buf->index >= buffers_.size()) return -EINVAL;
      const std::uint32_t index = buf->index;
      buf->length = static_cast<std::uint32_t>(buffers_[index].memory.size());
      buf->m.offset = static_cast<std::uint32_t>(index * kOffsetStep);
      buf->memory = V4L2_MEMORY_MMAP;
      buf->flags = buffers_[index].queued ? V4L2_BUF_FLAG_QUEUED : 0;
      return 0;
    }
    case VIDIOC_QBUF: {
      auto* buf = static_cast<v4l2_buffer*>(arg);
      if (owner_fd_ != fd || buf->type != V4L2_BUF_TYPE_VIDEO_CAPTURE ||
          buf->memory != V4L2_MEMORY_MMAP || buf->index >= buffers_.size() ||
          buffers_[buf->index].queued) {
        return -EINVAL;
      }
      buffers_[buf->index].queued = true;
      queue_.push_back(buf->index);
      return 0;
    }
    case VIDIOC_DQBUF:
      if (owner_fd_ != fd) return -EINVAL;
      return Dequeue(*state, arg);
    case VIDIOC_STREAMON: {
      if (owner_fd_ != fd || *static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      if (faults_.streamon_errno != 0) return -faults_.streamon_errno;
      if (!streaming_) sequence_base_ = next_frame_;  // sequence restarts, time goes on
      streaming_ = true;
      return 0;
    }
    case VIDIOC_STREAMOFF: {
      if (owner_fd_ != fd || *static_cast<int*>(arg) != V4L2_BUF_TYPE_VIDEO_CAPTURE) return -EINVAL;
      streaming_ = false;
      queue_error_ = false;
      queue_.clear();  // all buffers return to the dequeued state
      for (Buffer& b : buffers_) b.queued = false;
      return 0;
    }
    default:
      return -ENOTTY;
  }
}

int FakeV4l2Device::Mmap(std::size_t length, int prot, int flags, int fd, off_t offset,
                         void** out) {
  (void)prot;
  const int call = mmap_calls_++;
  if (Find(fd) == nullptr) return -EBADF;
  if (gone_) return -ENODEV;
  if (faults_.mmap_fail_at >= 0 && call == faults_.mmap_fail_at) return -ENOMEM;
  if ((flags & MAP_SHARED) == 0 || offset % kOffsetStep != 0) return -EINVAL;
  const std::size_t index = static_cast<std::size_t>(offset / kOffsetStep);
  if (index >= buffers_.size() || length == 0 || length > buffers_[index].memory.size()) return -EINVAL;
  void* address = buffers_[index].memory.data();
  for (const Mapping& m : mappings_) {
    if (m.address == address) return -EINVAL;  // the fake allows one mapping per buffer
  }
  mappings_.push_back({address, length});
  *out = address;
  return 0;
}

int FakeV4l2Device::Munmap(void* address, std::size_t length) {
  for (auto it = mappings_.begin(); it != mappings_.end(); ++it) {
    if (it->address == address && it->length == length) {
      mappings_.erase(it);
      if (mappings_.empty() && owner_fd_ < 0) buffers_.clear();  // last reference gone
      return 0;
    }
  }
  return -EINVAL;
}

int FakeV4l2Device::Poll(struct pollfd* fds, nfds_t count, int timeout_ms) {
  (void)timeout_ms;
  if (count != 1) return -EINVAL;
  fds[0].revents = 0;
  if (Find(fds[0].fd) == nullptr) {
    fds[0].revents = POLLNVAL;
    return 1;
  }
  if (gone_) {
    fds[0].revents = POLLERR | POLLHUP;
    return 1;
  }
  if (!streaming_ || queue_error_) {
    fds[0].revents = POLLERR;
    return 1;
  }
  if (Fire(&faults_.poll_eintr_at, next_frame_)) return -EINTR;
  if (Fire(&faults_.poll_timeout_at, next_frame_)) return 0;
  if (queue_.empty()) return 0;  // nothing can complete: the wait times out
  fds[0].revents = static_cast<short>((fds[0].events & (POLLIN | POLLRDNORM)) != 0
                                          ? (POLLIN | POLLRDNORM) : 0);
  return fds[0].revents != 0 ? 1 : 0;
}

}  // namespace rbslam::port_v4l2::testing
