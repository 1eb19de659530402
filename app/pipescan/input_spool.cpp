#include "input_spool.h"

#include <fcntl.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdlib>
#include <iostream>

#include "pipescan/io/output/output_file.h"

namespace pipescan::app {
namespace {

constexpr std::size_t kCopyChunkBytes = 1 << 16;
constexpr const char* kStandardInputName = "stdin.bin";

}  // namespace

InputSpool::~InputSpool() {
  std::error_code ec;
  if (!folder_.empty()) std::filesystem::remove_all(folder_, ec);
}

io::Result<std::filesystem::path> InputSpool::take(const std::string& input) {
  const bool from_stdin = input == kStandardInput;
  std::error_code ec;
  if (!from_stdin) {
    const auto status = std::filesystem::status(input, ec);
    if (ec) return tl::unexpected(io::file_error(input, "input", "cannot read", ec.value()));
    if (std::filesystem::is_regular_file(status) || std::filesystem::is_directory(status)) return input;
  }
  if (folder_.empty()) {
    std::string pattern = (std::filesystem::temp_directory_path() / "pipescan-input-XXXXXX").string();
    if (!::mkdtemp(pattern.data()))
      return tl::unexpected(io::file_error(pattern, "input", "cannot create a folder for the copy", errno));
    folder_ = pattern;
  }
  const int fd = from_stdin ? STDIN_FILENO : ::open(input.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return tl::unexpected(io::file_error(input, "input", "cannot open", errno));
  const auto copy = folder_ / (from_stdin ? std::filesystem::path(kStandardInputName)
                                          : std::filesystem::path(input).filename());
  auto out = io::OutputFile::create(copy);
  if (!out) return tl::unexpected(out.error());
  std::array<char, kCopyChunkBytes> buffer;
  for (;;) {
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n == 0) break;
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      const int e = errno;
      if (!from_stdin) ::close(fd);
      return tl::unexpected(io::file_error(input, "input", "read failed", e));
    }
    out->stream().write(buffer.data(), n);
  }
  if (!from_stdin) ::close(fd);
  if (auto ok = out->commit(); !ok) return tl::unexpected(ok.error());
  return copy;
}

bool InputSpool::take_in_place(std::string& input, const std::string& who) {
  auto path = take(input);
  if (!path) {
    std::cerr << who << io::to_string(path.error()) << "\n";
    return false;
  }
  input = path->string();
  return true;
}

bool InputSpool::take_all(std::vector<std::string>& inputs, const std::string& who) {
  for (auto& input : inputs)
    if (!take_in_place(input, who)) return false;
  return true;
}

}  // namespace pipescan::app
