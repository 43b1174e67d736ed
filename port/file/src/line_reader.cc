#include "rbslam/port_file/line_reader.h"

#include <sys/mman.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace rbslam::port_file {
namespace {

constexpr unsigned kFileBufferBytes = 1U << 17;  ///< zlib's input buffer for a file [B].

/// An anonymous in-memory file holding `size` bytes, positioned at 0; -1 on failure.
int MemoryFile(const std::uint8_t* data, std::size_t size) {
  int fd = -1;
#if defined(__linux__) && defined(MFD_CLOEXEC)
  fd = ::memfd_create("rbslam_text", MFD_CLOEXEC);
#endif
  if (fd < 0) {  // no memfd: an unlinked temporary file
    std::FILE* t = std::tmpfile();
    if (t == nullptr) return -1;
    fd = ::dup(::fileno(t));
    std::fclose(t);
    if (fd < 0) return -1;
  }
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::write(fd, data + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      ::close(fd);
      return -1;
    }
    done += static_cast<std::size_t>(n);
  }
  if (::lseek(fd, 0, SEEK_SET) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// zlib's message without the "path: " it puts in front (the path is in ReadError::file; for a
/// memory source zlib only knows "<fd:N>").
const char* ZlibReason(gzFile f, int* errnum) {
  const char* msg = gzerror(f, errnum);
  for (const char* p = msg; *p != '\0'; ++p) {
    if (p[0] == ':' && p[1] == ' ') msg = p + 2;
  }
  return msg;
}

}  // namespace

LineReader::~LineReader() { Close(); }

Status LineReader::Open(const TextSource& source) {
  Close();
  error_.Clear();
  error_.file = source.name();
  line_number_ = 0;
  length_ = 0;
  unterminated_ = false;
  buffer_[0] = '\0';
  gzFile f = nullptr;
  unsigned buffer_bytes = kFileBufferBytes;
  if (source.in_memory()) {
    const int fd = MemoryFile(source.data(), source.size());
    if (fd < 0) return error_.Set(Status::Unavailable(), 0, "cannot create an in-memory file");
    f = gzdopen(fd, "rb");  // owns fd from here (gzclose closes it)
    if (f == nullptr) {
      ::close(fd);
      return error_.Set(Status::Unavailable(), 0, "cannot create an in-memory file");
    }
    // A buffer no larger than the text (64 B at least): a short text does not cost zlib's
    // 128 KB input + 256 KB output buffers on every Open.
    buffer_bytes = static_cast<unsigned>(
        std::clamp<std::size_t>(source.size() + 1, 64, kFileBufferBytes));
  } else {
    f = gzopen(source.name(), "rb");
    if (f == nullptr) return error_.Set(Status::Unavailable(), 0, "cannot open file");
  }
  gzbuffer(f, buffer_bytes);
  file_ = f;
  return Status::Ok();
}

void LineReader::Close() {
  if (file_ != nullptr) {
    gzclose(static_cast<gzFile>(file_));
    file_ = nullptr;
  }
}

Status LineReader::Next() {
  if (file_ == nullptr) {
    return error_.Set(Status::FailedPrecondition(), line_number_, "reader not open");
  }
  gzFile f = static_cast<gzFile>(file_);
  // The number of bytes gzgets stored is the advance of the uncompressed position, not strlen():
  // an embedded NUL would hide the rest of the line (and the long-line check) from strlen.
  const z_off_t before = gztell(f);
  char* got = gzgets(f, buffer_, static_cast<int>(kMaxLineBytes + 1));
  if (got == nullptr) {
    int errnum = 0;
    const char* msg = ZlibReason(f, &errnum);
    if (errnum != Z_OK && errnum != Z_BUF_ERROR) {
      return error_.Set(Status::DataLoss(), line_number_ + 1, "gzip stream error: %s", msg);
    }
    if (errnum == Z_BUF_ERROR) {  // gzip file ended in the middle of the stream.
      return error_.Set(Status::DataLoss(), line_number_ + 1, "truncated gzip stream");
    }
    length_ = 0;
    buffer_[0] = '\0';
    return Status::NotFound();
  }
  ++line_number_;
  const z_off_t after = gztell(f);
  std::size_t n = 0;
  if (before >= 0 && after >= before && after - before <= static_cast<z_off_t>(kMaxLineBytes)) {
    n = static_cast<std::size_t>(after - before);
  } else {  // position unknown (over 2 GB with a 32-bit z_off_t): the terminator bounds the line
    n = std::strlen(buffer_);
  }
  const void* nul = std::memchr(buffer_, '\0', n);
  if (nul != nullptr) {
    const auto column = static_cast<std::size_t>(static_cast<const char*>(nul) - buffer_) + 1;
    length_ = 0;
    buffer_[0] = '\0';
    return error_.Set(Status::DataLoss(), line_number_, "NUL byte at column %zu (binary file?)",
                      column);
  }
  unterminated_ = true;
  if (n > 0 && buffer_[n - 1] == '\n') {
    unterminated_ = false;
    buffer_[--n] = '\0';
  } else if (n >= kMaxLineBytes) {
    length_ = 0;
    buffer_[0] = '\0';
    return error_.Set(Status::DataLoss(), line_number_, "line longer than %zu characters (limit %zu bytes with the newline)",
                      kMaxLineBytes - 1, kMaxLineBytes);
  } else {
    // No newline: either the last line of the file or a truncated gzip member.
    int errnum = 0;
    const char* msg = ZlibReason(f, &errnum);
    if (errnum != Z_OK) {
      return error_.Set(Status::DataLoss(), line_number_, "gzip stream error: %s", msg);
    }
  }
  if (n > 0 && buffer_[n - 1] == '\r') buffer_[--n] = '\0';
  length_ = n;
  return Status::Ok();
}

}  // namespace rbslam::port_file
