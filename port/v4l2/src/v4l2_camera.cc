#include "rbslam/port_v4l2/v4l2_camera.h"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstdarg>
#include <cstdio>
#include <cstring>

#include "mjpeg_decode.h"
#include "rbslam/port_v4l2/pixel_convert.h"
#include "rbslam/port_v4l2/v4l2_status.h"
#include "xioctl.h"

namespace rbslam::port_v4l2 {
namespace {

constexpr PixelFormat kPreferenceOrder[] = {PixelFormat::kGrey, PixelFormat::kYuyv,
                                            PixelFormat::kMjpeg};
// Bounds the poll/DQBUF loop of one Next(): EINTR, EAGAIN after a wake-up and skipped frames.
constexpr int kMaxWaitRounds = 64;

bool Offered(const V4l2DeviceInfo& info, std::uint32_t fourcc) {
  for (std::uint32_t i = 0; i < info.format_count; ++i) {
    if (info.formats[i].fourcc == fourcc) return true;
  }
  return false;
}

}  // namespace

const char* PixelFormatName(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGrey: return "GREY";
    case PixelFormat::kYuyv: return "YUYV";
    case PixelFormat::kMjpeg: return "MJPEG";
    case PixelFormat::kAuto: break;
  }
  return "auto";
}

std::uint32_t PixelFormatFourCc(PixelFormat format) {
  switch (format) {
    case PixelFormat::kGrey: return V4L2_PIX_FMT_GREY;
    case PixelFormat::kYuyv: return V4L2_PIX_FMT_YUYV;
    case PixelFormat::kMjpeg: return V4L2_PIX_FMT_MJPEG;
    case PixelFormat::kAuto: break;
  }
  return 0;
}

PixelFormat PixelFormatFromFourCc(std::uint32_t fourcc) {
  for (PixelFormat f : kPreferenceOrder) {
    if (PixelFormatFourCc(f) == fourcc) return f;
  }
  return PixelFormat::kAuto;
}

V4l2Camera::V4l2Camera(V4l2Syscalls& sys) : sys_(&sys) { error_.file = path_; }

V4l2Camera::~V4l2Camera() { Close(); }

Status V4l2Camera::Fail(Status status, const char* fmt, ...) {
  error_.status = status;
  error_.line = 0;
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(error_.reason, sizeof(error_.reason), fmt, args);
  va_end(args);
  return status;
}

Status V4l2Camera::FailErrno(int error, const char* what) {
  return Fail(StatusFromErrno(error), "%s failed: %s (%s)", what, std::strerror(error),
              ErrnoName(error));
}

Status V4l2Camera::Open(const char* device_path, const V4l2Options& options) {
  if (is_open()) return Fail(Status::FailedPrecondition(), "already open (Close first)");
  error_.Clear();
  path_[0] = '\0';
  if (device_path == nullptr || device_path[0] == '\0' ||
      std::strlen(device_path) >= sizeof(path_)) {
    return Fail(Status::InvalidArgument(), "device path empty or longer than %zu bytes",
                sizeof(path_) - 1);
  }
  std::memcpy(path_, device_path, std::strlen(device_path) + 1);
  if (options.width <= 0 || options.height <= 0 || options.width > kMaxDimension ||
      options.height > kMaxDimension) {
    return Fail(Status::InvalidArgument(), "requested size %dx%d outside 1..%d", options.width,
                options.height, kMaxDimension);
  }
  if (options.buffer_count < kMinBuffers || options.buffer_count > kMaxBuffers) {
    return Fail(Status::InvalidArgument(), "buffer_count %u outside %u..%u",
                options.buffer_count, kMinBuffers, kMaxBuffers);
  }
  if (options.timeout_ms < 0) return Fail(Status::InvalidArgument(), "negative timeout_ms");

  // Reset the per-stream state (a camera object may be reopened).
  lost_ = false;
  restart_ = false;
  restarts_ = 0;
  delivered_ = 0;
  error_frames_ = 0;
  dropped_frames_ = 0;
  last_sequence_ = -1;
  driver_timestamps_ = false;
  timeout_ms_ = options.timeout_ms;

  const int fd = sys_->Open(path_, O_RDWR | O_NONBLOCK);
  if (fd < 0) {
    const int e = -fd;
    return Fail(StatusFromErrno(e), "cannot open: %s (%s)%s", std::strerror(e), ErrnoName(e),
                e == EBUSY ? ", in use by another program" : "");
  }
  fd_ = fd;

  Status status = QueryCapabilities(*sys_, fd_, &info_.caps, &error_);
  if (status.ok() && !info_.caps.can_capture()) {
    const bool mplane = (info_.caps.effective_caps & V4L2_CAP_VIDEO_CAPTURE_MPLANE) != 0;
    status = Fail(Status::FailedPrecondition(), "not a video capture device (caps 0x%08x%s)",
                  info_.caps.effective_caps,
                  mplane ? ": multi-planar capture only, not supported" : "");
  }
  if (status.ok() && !info_.caps.can_stream()) {
    status = Fail(Status::FailedPrecondition(),
                  "no streaming I/O (V4L2_CAP_STREAMING missing, caps 0x%08x)",
                  info_.caps.effective_caps);
  }
  if (status.ok()) status = EnumerateFormats(*sys_, fd_, /*with_sizes=*/false, &info_, &error_);
  if (status.ok()) status = NegotiateFormat(options);
  if (status.ok()) status = SetUpBuffers(options.buffer_count);
  if (status.ok()) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    const int r = internal::XIoctl(*sys_, fd_, VIDIOC_STREAMON, &type);
    if (r < 0) {
      status = FailErrno(-r, "VIDIOC_STREAMON");
    } else {
      streaming_ = true;
    }
  }
  if (!status.ok()) {
    error_.status = status;  // the building blocks set it too; keep it across ReleaseAll
    ReleaseAll();
  }
  return status;
}

Status V4l2Camera::NegotiateFormat(const V4l2Options& options) {
  PixelFormat candidates[1 + sizeof(kPreferenceOrder) / sizeof(kPreferenceOrder[0])];
  std::size_t count = 0;
  if (options.format != PixelFormat::kAuto) candidates[count++] = options.format;
  for (PixelFormat f : kPreferenceOrder) {
    if (f != options.format) candidates[count++] = f;
  }
  bool any_offered = false;
  for (std::size_t i = 0; i < count; ++i) {
    const PixelFormat f = candidates[i];
    if (!Offered(info_, PixelFormatFourCc(f))) continue;
    any_offered = true;
    bool accepted = false;
    RBSLAM_TRY(TrySetFormat(f, options, &accepted));
    if (accepted) return Status::Ok();
  }
  char list[64] = {};
  std::size_t used = 0;
  for (std::uint32_t i = 0; i < info_.format_count && used + 6 < sizeof(list); ++i) {
    char name[5];
    FourCcToString(info_.formats[i].fourcc, name);
    used += static_cast<std::size_t>(
        std::snprintf(list + used, sizeof(list) - used, "%s%s", i == 0 ? "" : " ", name));
  }
  return Fail(Status::NotFound(), "no usable format (%s; offered: %s)",
              any_offered ? "the driver refused GREY/YUYV/MJPEG" : "needs GREY, YUYV or MJPEG",
              info_.format_count == 0 ? "none" : list);
}

Status V4l2Camera::TrySetFormat(PixelFormat format, const V4l2Options& options,
                                bool* accepted) {
  *accepted = false;
  struct v4l2_format fmt {};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(options.width);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(options.height);
  fmt.fmt.pix.pixelformat = PixelFormatFourCc(format);
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  const int r = internal::XIoctl(*sys_, fd_, VIDIOC_S_FMT, &fmt);
  if (r == -EINVAL) return Status::Ok();  // refused: try the next format
  if (r < 0) return FailErrno(-r, "VIDIOC_S_FMT");
  if (fmt.fmt.pix.pixelformat != PixelFormatFourCc(format)) return Status::Ok();  // substituted

  const std::uint32_t w = fmt.fmt.pix.width;
  const std::uint32_t h = fmt.fmt.pix.height;
  if (w == 0 || h == 0 || w > static_cast<std::uint32_t>(kMaxDimension) ||
      h > static_cast<std::uint32_t>(kMaxDimension)) {
    return Fail(Status::DataLoss(), "VIDIOC_S_FMT: driver returned a %ux%u %s frame", w, h,
                PixelFormatName(format));
  }
  const std::int32_t width = static_cast<std::int32_t>(w);
  const std::int32_t height = static_cast<std::int32_t>(h);
  std::int64_t stride = fmt.fmt.pix.bytesperline;
  if (format != PixelFormat::kMjpeg) {
    const std::int64_t row =
        format == PixelFormat::kGrey ? GreyRowBytes(width) : YuyvRowBytes(width);
    if (stride == 0) stride = row;  // some drivers leave it 0 for packed rows
    const std::int64_t needed = (height - 1) * stride + row;
    if (stride < row || stride > 4 * static_cast<std::int64_t>(kMaxDimension) ||
        static_cast<std::int64_t>(fmt.fmt.pix.sizeimage) < needed) {
      return Fail(Status::DataLoss(),
                  "VIDIOC_S_FMT: inconsistent %s %dx%d: bytesperline %u, sizeimage %u",
                  PixelFormatName(format), width, height, fmt.fmt.pix.bytesperline,
                  fmt.fmt.pix.sizeimage);
    }
  } else {
    stride = 0;
    if (fmt.fmt.pix.sizeimage == 0) {
      return Fail(Status::DataLoss(), "VIDIOC_S_FMT: MJPEG with sizeimage 0");
    }
  }
  width_ = width;
  height_ = height;
  stride_ = static_cast<std::int32_t>(stride);
  size_image_ = fmt.fmt.pix.sizeimage;
  format_ = format;
  *accepted = true;
  return Status::Ok();
}

Status V4l2Camera::SetUpBuffers(std::uint32_t requested) {
  struct v4l2_requestbuffers req {};
  req.count = requested;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  int r = internal::XIoctl(*sys_, fd_, VIDIOC_REQBUFS, &req);
  if (r < 0) {
    if (r == -EINVAL) {
      return Fail(Status::FailedPrecondition(),
                  "VIDIOC_REQBUFS: driver cannot stream to mmap buffers (EINVAL)");
    }
    return FailErrno(-r, "VIDIOC_REQBUFS");
  }
  buffers_requested_ = req.count > 0;
  if (req.count < kMinBuffers) {
    return Fail(Status::ResourceExhausted(), "VIDIOC_REQBUFS: driver granted %u of %u buffers",
                req.count, requested);
  }
  // A driver may grant more than asked; the slots beyond kMaxBuffers are never queued.
  const std::uint32_t count = req.count < kMaxBuffers ? req.count : kMaxBuffers;
  const std::size_t min_length = format_ == PixelFormat::kMjpeg ? 1u : size_image_;
  for (std::uint32_t i = 0; i < count; ++i) {
    struct v4l2_buffer buf {};
    buf.index = i;
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    r = internal::XIoctl(*sys_, fd_, VIDIOC_QUERYBUF, &buf);
    if (r < 0) return FailErrno(-r, "VIDIOC_QUERYBUF");
    if (buf.length < min_length) {
      return Fail(Status::DataLoss(), "VIDIOC_QUERYBUF: buffer %u has %u bytes, frames need %zu",
                  i, buf.length, min_length);
    }
    void* address = nullptr;
    r = sys_->Mmap(buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_,
                   static_cast<off_t>(buf.m.offset), &address);
    if (r < 0) return FailErrno(-r, "mmap of a capture buffer");
    buffers_[i].address = address;
    buffers_[i].length = buf.length;
    buffer_count_ = i + 1;
  }
  for (std::uint32_t i = 0; i < count; ++i) RBSLAM_TRY(Requeue(i));
  return Status::Ok();
}

Status V4l2Camera::Requeue(std::uint32_t index) {
  struct v4l2_buffer buf {};
  buf.index = index;
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  const int r = internal::XIoctl(*sys_, fd_, VIDIOC_QBUF, &buf);
  if (r == -ENODEV) {
    lost_ = true;
    return Fail(Status::Unavailable(), "VIDIOC_QBUF: device disconnected (ENODEV)");
  }
  if (r < 0) return FailErrno(-r, "VIDIOC_QBUF");
  return Status::Ok();
}

Status V4l2Camera::RestartStream() {
  int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  int r = internal::XIoctl(*sys_, fd_, VIDIOC_STREAMOFF, &type);  // all buffers dequeued
  if (r == 0) {
    streaming_ = false;
    for (std::uint32_t i = 0; i < buffer_count_; ++i) RBSLAM_TRY(Requeue(i));
    r = internal::XIoctl(*sys_, fd_, VIDIOC_STREAMON, &type);
    if (r == 0) streaming_ = true;
  }
  if (r == -ENODEV) {
    lost_ = true;
    return Fail(Status::Unavailable(), "stream restart: device disconnected (ENODEV)");
  }
  if (r < 0) return FailErrno(-r, "stream restart after EIO (STREAMOFF/STREAMON)");
  restart_ = false;
  last_sequence_ = -1;  // drivers restart the sequence at STREAMON
  ++restarts_;
  return Status::Ok();
}

void V4l2Camera::ReleaseAll() {
  if (fd_ < 0) return;
  if (streaming_) {
    int type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    (void)internal::XIoctl(*sys_, fd_, VIDIOC_STREAMOFF, &type);  // a lost device says ENODEV
    streaming_ = false;
  }
  for (std::uint32_t i = 0; i < kMaxBuffers; ++i) {
    if (buffers_[i].address != nullptr) (void)sys_->Munmap(buffers_[i].address, buffers_[i].length);
    buffers_[i] = Buffer{};
  }
  buffer_count_ = 0;
  if (buffers_requested_) {
    struct v4l2_requestbuffers req {};
    req.count = 0;
    req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    req.memory = V4L2_MEMORY_MMAP;
    (void)internal::XIoctl(*sys_, fd_, VIDIOC_REQBUFS, &req);
    buffers_requested_ = false;
  }
  (void)sys_->Close(fd_);
  fd_ = -1;
  width_ = height_ = stride_ = 0;
  size_image_ = 0;
  format_ = PixelFormat::kAuto;
}

void V4l2Camera::Close() { ReleaseAll(); }

std::size_t V4l2Camera::frame_bytes() const {
  return static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
}

void V4l2Camera::SetCamera(const PinholeCamera<float>& camera) {
  camera_ = camera;
  has_camera_ = true;
}

Result<PinholeCamera<float>> V4l2Camera::Camera() const {
  if (!has_camera_) return Status::NotFound();
  return camera_;
}

Status V4l2Camera::Convert(const Buffer& buffer, std::uint32_t bytes_used,
                           Span<std::uint8_t> storage) {
  std::size_t used = bytes_used;
  if (used == 0 && format_ != PixelFormat::kMjpeg) used = size_image_;  // drivers that omit it
  if (used > buffer.length) used = buffer.length;
  const Span<const std::uint8_t> src(static_cast<const std::uint8_t*>(buffer.address), used);
  Status status;
  switch (format_) {
    case PixelFormat::kGrey:
      status = GreyToGrey(src, width_, height_, stride_, storage);
      break;
    case PixelFormat::kYuyv:
      status = YuyvToGrey(src, width_, height_, stride_, storage);
      break;
    case PixelFormat::kMjpeg:
      return internal::DecodeMjpeg(decoder_, src, width_, height_, storage, &error_);
    case PixelFormat::kAuto:
      status = Status::Internal();
      break;
  }
  if (status == Status::DataLoss()) {
    return Fail(status, "frame %lld: short frame (%zu bytes for %dx%d %s)",
                static_cast<long long>(delivered_), used, width_, height_,
                PixelFormatName(format_));
  }
  if (!status.ok()) return Fail(status, "frame conversion failed (%s)", status.str());
  return status;
}

Status V4l2Camera::Next(Span<std::uint8_t> storage, port_file::Frame* out) {
  RBSLAM_ASSERT(out != nullptr);
  if (!is_open()) return Fail(Status::FailedPrecondition(), "not open");
  if (lost_) return Fail(Status::Unavailable(), "device disconnected (ENODEV); Close and reopen");
  if (storage.size() < frame_bytes()) {
    return Fail(Status::OutOfRange(), "storage of %zu bytes < %dx%d frame", storage.size(),
                width_, height_);
  }
  if (restart_) RBSLAM_TRY(RestartStream());
  std::uint32_t skipped = 0;
  for (int round = 0; round < kMaxWaitRounds; ++round) {
    struct pollfd pfd {};
    pfd.fd = fd_;
    pfd.events = POLLIN;
    const int p = sys_->Poll(&pfd, 1, timeout_ms_);
    if (p == -EINTR) continue;
    if (p < 0) return FailErrno(-p, "poll");
    if (p == 0) {
      return Fail(Status::Unavailable(), "no frame within %d ms (poll timeout)", timeout_ms_);
    }
    struct v4l2_buffer buf {};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    const int r = internal::XIoctl(*sys_, fd_, VIDIOC_DQBUF, &buf);
    if (r == -EAGAIN) {
      if ((pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) != 0) {
        return Fail(Status::Unavailable(), "poll reported an error (revents 0x%x), no buffer",
                    static_cast<unsigned>(pfd.revents));
      }
      continue;  // woken without a buffer: wait again
    }
    if (r == -ENODEV) {
      lost_ = true;
      return Fail(Status::Unavailable(), "VIDIOC_DQBUF: device disconnected (ENODEV)");
    }
    if (r == -EIO) {
      // vb2 reports a queue error as EIO on every DQBUF until STREAMOFF: restart next time.
      restart_ = true;
      ++dropped_frames_;
      return Fail(Status::DataLoss(), "VIDIOC_DQBUF: I/O error (EIO), frame lost; stream restarts");
    }
    if (r < 0) return FailErrno(-r, "VIDIOC_DQBUF");
    if (buf.index >= buffer_count_) {
      return Fail(Status::DataLoss(), "VIDIOC_DQBUF: driver returned buffer %u of %u", buf.index,
                  buffer_count_);
    }
    if (last_sequence_ >= 0 && static_cast<std::int64_t>(buf.sequence) > last_sequence_ + 1) {
      dropped_frames_ += static_cast<std::uint64_t>(buf.sequence) -
                         static_cast<std::uint64_t>(last_sequence_) - 1u;
    }
    last_sequence_ = buf.sequence;
    if ((buf.flags & V4L2_BUF_FLAG_ERROR) != 0) {
      ++error_frames_;
      RBSLAM_TRY(Requeue(buf.index));
      if (++skipped >= kMaxSkippedFrames) {
        return Fail(Status::DataLoss(), "%u frames in a row flagged V4L2_BUF_FLAG_ERROR",
                    skipped);
      }
      continue;
    }
    const Status converted = Convert(buffers_[buf.index], buf.bytesused, storage);
    const bool monotonic =
        (buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC &&
        (buf.timestamp.tv_sec != 0 || buf.timestamp.tv_usec != 0);
    const double stamp = monotonic ? static_cast<double>(buf.timestamp.tv_sec) +
                                         static_cast<double>(buf.timestamp.tv_usec) * 1e-6
                                   : sys_->MonotonicNow();
    RBSLAM_TRY(Requeue(buf.index));
    if (!converted.ok()) return converted;
    driver_timestamps_ = monotonic;
    out->image = vision::ConstGreyView(storage.data(), width_, height_);
    out->timestamp_s = stamp;
    out->index = delivered_++;
    error_.Clear();
    return Status::Ok();
  }
  return Fail(Status::Unavailable(), "no frame after %d wake-ups", kMaxWaitRounds);
}

}  // namespace rbslam::port_v4l2
