// "name:line: reason" (or "name: reason" without a line) from a port_file ReadError, the form
// of every mono_eval reader's error (internal to mono_eval).
#pragma once

#include <string>

#include "rbslam/base/status.h"
#include "rbslam/port_file/read_error.h"

namespace rbslam::mono_eval::internal {

inline std::string ReadErrorText(const port_file::ReadError& e, Status s) {
  std::string out = e.file != nullptr ? e.file : "";
  if (e.line > 0) out += ":" + std::to_string(e.line);
  out += ": ";
  out += e.reason[0] != '\0' ? e.reason : s.str();
  return out;
}

}  // namespace rbslam::mono_eval::internal
