#include "pipescan/io/io_error.h"

#include <cstdio>
#include <system_error>

namespace pipescan::io {

IoError file_error(const std::filesystem::path& file, std::string field, std::string what, int errno_value) {
  if (errno_value != 0) what += ": " + std::generic_category().message(errno_value);
  return IoError{file, kWholeFile, std::nullopt, std::move(field), std::move(what)};
}

std::string to_string(const IoError& error) {
  // A whole-file error names the path as given; a located one the file's name, then where.
  const bool whole = error.offset == kWholeFile;
  if (whole && error.file.empty() && error.field.empty()) return error.what;  // a message that says where
  std::string text = error.file.empty() ? std::string("<stream>")
                     : whole            ? error.file.string()
                                        : error.file.filename().string();
  if (error.line) {
    text += ":" + std::to_string(*error.line);
  } else if (!whole) {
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
