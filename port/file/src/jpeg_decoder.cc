// JPEG back end (libjpeg-turbo). libjpeg reports errors through error_exit(), which by default
// calls exit(): here it longjmp()s back to the setjmp() of the phase that was running, and the
// caller destroys the decompressor on every path (so nothing leaks). Warnings (emit_message
// with level -1: corrupt data, premature end of file) longjmp the same way, so a truncated
// image is DataLoss rather than a half-grey picture. The functions that call setjmp() hold only
// trivially destructible locals and change none of them after setjmp() (-Wclobbered).
#include <csetjmp>
#include <cstdio>
#include <cstring>

// jpeglib.h needs size_t and FILE declared first.
#include <jpeglib.h>

#include "grey_rows.h"

namespace rbslam::port_file::internal {
namespace {

struct JpegErrorManager {
  jpeg_error_mgr pub;  ///< must be first: libjpeg sees only this part
  std::jmp_buf jump;   ///< where error_exit / warnings return to
  char message[JMSG_LENGTH_MAX];  ///< libjpeg's text of the error or warning
};

JpegErrorManager* Manager(j_common_ptr cinfo) {
  return reinterpret_cast<JpegErrorManager*>(cinfo->err);
}

void OnError(j_common_ptr cinfo) {
  JpegErrorManager* m = Manager(cinfo);
  (*cinfo->err->format_message)(cinfo, m->message);
  std::longjmp(m->jump, 1);
}

void OnMessage(j_common_ptr cinfo, int msg_level) {
  if (msg_level >= 0) return;  // trace messages: ignored
  JpegErrorManager* m = Manager(cinfo);
  (*cinfo->err->format_message)(cinfo, m->message);
  std::longjmp(m->jump, 1);  // a warning means corrupt or truncated data
}

void OnOutput(j_common_ptr /*cinfo*/) {}  // never print to stderr

int Create(jpeg_decompress_struct* cinfo, JpegErrorManager* manager) {
  if (setjmp(manager->jump) != 0) return 1;
  jpeg_create_decompress(cinfo);
  return 0;
}

int ReadHeader(jpeg_decompress_struct* cinfo, JpegErrorManager* manager,
               const unsigned char* data, unsigned long size) {
  if (setjmp(manager->jump) != 0) return 1;
  jpeg_mem_src(cinfo, data, size);
  jpeg_read_header(cinfo, TRUE);
  cinfo->out_color_space = JCS_GRAYSCALE;
  cinfo->dct_method = JDCT_ISLOW;  // the exact integer DCT: same pixels on every target
  cinfo->do_fancy_upsampling = FALSE;  // chroma is dropped anyway
  return 0;
}

/// 0: decoded; 1: libjpeg error / warning (message set); 2: not a 1-component output or the
/// decoder returned no row.
int DecodeRows(jpeg_decompress_struct* cinfo, JpegErrorManager* manager, GreyRowSink* sink) {
  if (setjmp(manager->jump) != 0) return 1;
  jpeg_start_decompress(cinfo);
  if (cinfo->output_components != 1) return 2;
  while (cinfo->output_scanline < cinfo->output_height) {
    JSAMPROW row = sink->Row();
    if (jpeg_read_scanlines(cinfo, &row, 1) != 1) return 2;
    sink->Push();
  }
  jpeg_finish_decompress(cinfo);
  return 0;
}

}  // namespace

Status DecodeJpegInto(Span<const std::uint8_t> data, const GreyTarget& target,
                      vision::GreyView* out, ReadError* error) {
  if (data.empty()) return error->Set(Status::DataLoss(), 0, "JPEG: empty data");
  jpeg_decompress_struct cinfo;
  std::memset(&cinfo, 0, sizeof(cinfo));
  JpegErrorManager manager;
  std::memset(&manager, 0, sizeof(manager));
  cinfo.err = jpeg_std_error(&manager.pub);
  manager.pub.error_exit = &OnError;
  manager.pub.emit_message = &OnMessage;
  manager.pub.output_message = &OnOutput;
  if (Create(&cinfo, &manager) != 0) {
    jpeg_destroy_decompress(&cinfo);
    return error->Set(Status::Internal(), 0, "JPEG: %s", manager.message);
  }
  if (ReadHeader(&cinfo, &manager, data.data(), static_cast<unsigned long>(data.size())) != 0) {
    jpeg_destroy_decompress(&cinfo);
    return error->Set(Status::DataLoss(), 0, "JPEG header: %s", manager.message);
  }
  const std::int32_t width = static_cast<std::int32_t>(cinfo.image_width);
  const std::int32_t height = static_cast<std::int32_t>(cinfo.image_height);
  if (target.size_only != nullptr) {
    const Status s = OutputSize(width, height, target.downsample, target.size_only, error);
    jpeg_destroy_decompress(&cinfo);
    return s;
  }
  GreyRowSink sink;
  const Status begun = sink.Begin(width, height, target, error);
  if (!begun.ok()) {
    jpeg_destroy_decompress(&cinfo);
    return begun;
  }
  const int result = DecodeRows(&cinfo, &manager, &sink);
  const std::int32_t rows = sink.rows_pushed();
  jpeg_destroy_decompress(&cinfo);
  if (result == 1) {
    return error->Set(Status::DataLoss(), 0, "JPEG (row %d of %d): %s", static_cast<int>(rows),
                      static_cast<int>(height), manager.message);
  }
  if (result == 2) {
    return error->Set(Status::DataLoss(), 0, "JPEG: decoder stopped at row %d of %d",
                      static_cast<int>(rows), static_cast<int>(height));
  }
  *out = sink.View();
  return Status::Ok();
}

}  // namespace rbslam::port_file::internal
