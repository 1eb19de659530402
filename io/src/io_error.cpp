#include "pipescan/io/io_error.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <system_error>

namespace pipescan::io {

IoError file_error(const std::filesystem::path& file, std::string field, std::string what, int errno_value) {
  if (errno_value != 0) what += ": " + std::generic_category().message(errno_value);
  return IoError{file, kWholeFile, std::nullopt, std::move(field), std::move(what)};
}

std::string file_type_text(std::filesystem::file_type type) {
  switch (type) {
    case std::filesystem::file_type::character:
      return "a character device";
    case std::filesystem::file_type::block:
      return "a block device";
    case std::filesystem::file_type::fifo:
      return "a FIFO";
    case std::filesystem::file_type::socket:
      return "a socket";
    default:
      return "not a regular file";
  }
}

std::string unreadable_reason(const std::filesystem::path& file) {
  const int fd = ::open(file.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return std::generic_category().message(errno);
  ::close(fd);
  return {};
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
