#include "pipescan/io/io_error.h"

#include <cstdio>

namespace pipescan::io {

std::string to_string(const IoError& error) {
  std::string text = error.file.empty() ? std::string("<stream>") : error.file.filename().string();
  if (error.line) {
    text += ":" + std::to_string(*error.line);
  } else {
    char offset[32];
    std::snprintf(offset, sizeof offset, " @ 0x%llx", static_cast<unsigned long long>(error.offset));
    text += offset;
  }
  if (error.record) text += " (record " + std::to_string(*error.record) + ")";
  text += ": ";
  if (!error.field.empty()) text += error.field + ": ";
  text += error.what;
  return text;
}

}  // namespace pipescan::io
