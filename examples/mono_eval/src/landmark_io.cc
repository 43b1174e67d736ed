#include "mono_eval/landmark_io.h"

#include <cfloat>
#include <cmath>
#include <cstdio>
#include <memory>

#include "read_error_text.h"
#include "rbslam/port_file/line_reader.h"
#include "rbslam/port_file/parse_number.h"

namespace rbslam::mono_eval {
namespace {

bool IsSpace(char c) { return c == ' ' || c == '\t' || c == '\r'; }

/// One landmark row (not blank, not a comment): 3 or 12 numbers. DataLoss in *e otherwise.
Status ParseRow(const char* p, std::uint32_t line, Landmark* out, port_file::ReadError* e) {
  double v[12] = {};
  int count = 0;
  for (;;) {
    while (IsSpace(*p)) ++p;
    if (*p == '\0') break;
    const char* begin = p;
    while (*p != '\0' && !IsSpace(*p)) ++p;
    const auto len = static_cast<std::size_t>(p - begin);
    if (count == 12) {
      return e->Set(Status::DataLoss(), line,
                    "expected 3 or 12 finite numbers (x y z [covariance]), got more");
    }
    const port_file::NumberError r =
        port_file::ParseDouble(begin, len, -DBL_MAX, DBL_MAX, &v[count]);
    if (r != port_file::NumberError::kOk) {
      return e->Set(Status::DataLoss(), line, "value %d ('%.*s') %s", count + 1,
                    static_cast<int>(len < 24 ? len : 24), begin, port_file::NumberErrorName(r));
    }
    ++count;
  }
  if (count != 3 && count != 12) {
    return e->Set(Status::DataLoss(), line,
                  "expected 3 or 12 finite numbers (x y z [covariance]), got %d", count);
  }
  Landmark l;
  l.position = Vec3d(v[0], v[1], v[2]);
  if (count == 12) {
    for (int k = 0; k < 9; ++k) l.covariance(k / 3, k % 3) = v[3 + k];
    for (int i = 0; i < 3; ++i) {
      for (int j = 0; j < i; ++j) {
        if (std::fabs(l.covariance(i, j) - l.covariance(j, i)) >
            1e-9 * (1.0 + std::fabs(l.covariance(i, j)))) {
          return e->Set(Status::DataLoss(), line, "covariance is not symmetric");
        }
      }
    }
    l.has_covariance = true;
  }
  *out = l;
  return Status::Ok();
}

}  // namespace

Status ReadLandmarks(const port_file::TextSource& source, std::vector<Landmark>* landmarks,
                     std::string* error) {
  auto lines = std::make_unique<port_file::LineReader>();  // 16 KB line buffer
  Status s = lines->Open(source);
  std::vector<Landmark> out;
  while (s.ok()) {
    s = lines->Next();
    if (!s.ok()) break;
    const char* p = lines->line();
    while (IsSpace(*p)) ++p;
    if (*p == '\0' || *p == '#') continue;
    Landmark l;
    s = ParseRow(p, lines->line_number(), &l, &lines->error());
    if (s.ok()) out.push_back(l);
  }
  if (s != Status::NotFound()) {
    *error = internal::ReadErrorText(lines->error(), s);
    return s;
  }
  *landmarks = std::move(out);
  return Status::Ok();
}

Status WriteLandmarks(const char* path, const std::vector<Landmark>& landmarks,
                      const char* comment) {
  std::FILE* f = std::fopen(path, "w");
  if (f == nullptr) return Status::Unavailable();
  if (comment != nullptr) std::fprintf(f, "# %s\n", comment);
  std::fprintf(f, "# x y z [c11 c12 c13 c21 c22 c23 c31 c32 c33]\n");
  for (const Landmark& l : landmarks) {
    std::fprintf(f, "%.9f %.9f %.9f", l.position.x(), l.position.y(), l.position.z());
    if (l.has_covariance) {
      for (int k = 0; k < 9; ++k) std::fprintf(f, " %.9g", l.covariance(k / 3, k % 3));
    }
    std::fprintf(f, "\n");
  }
  const bool ok = std::ferror(f) == 0;
  return (std::fclose(f) == 0 && ok) ? Status::Ok() : Status::Unavailable();
}

}  // namespace rbslam::mono_eval
