#include "input_spool.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "cli_checks.h"
#include "pipescan/io/output/output_file.h"
#include "spool_cleanup.h"

namespace pipescan::app {
namespace {

constexpr std::size_t kCopyChunkBytes = 1 << 16;
constexpr const char* kStandardInputName = "stdin.bin";
constexpr double kBytesPerMb = 1e6;
constexpr double kMsPerS = 1000.0;
constexpr double kMaxSpoolMb = 1e7, kMaxSpoolS = 7 * 24 * 3600.0;  // a week: the bounds' own bounds

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// A spool folder whose process has gone: its name is ours, it is this user's, and its flock (held
// by a live spool for its whole life) can be taken. Safe across PID namespaces sharing $TMPDIR.
bool stale(const std::filesystem::path& folder) {
  const std::string name = folder.filename().string();
  const std::string prefix = kSpoolFolderPrefix;
  if (name.rfind(prefix, 0) != 0) return false;
  struct stat st {};
  if (::lstat(folder.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != ::geteuid()) return false;
  const int fd = ::open(folder.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC | O_NOFOLLOW);
  if (fd < 0) return false;
  const bool free = ::flock(fd, LOCK_EX | LOCK_NB) == 0;
  ::close(fd);
  return free;
}

void remove_stale_spools(const std::filesystem::path& temp) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(temp, ec)) {
    if (!stale(entry.path())) continue;
    std::error_code ignored;
    std::filesystem::remove_all(entry.path(), ignored);
  }
}

}  // namespace

void add_spool_options(CLI::App& cli, SpoolLimits& limits) {
  cli.add_option("--spool-max-mb", limits.max_mb,
                 "Largest copy of a log read from a pipe or a device (MB); more is an error")
      ->capture_default_str()
      ->check(finite_in(1.0, kMaxSpoolMb));
  cli.add_option("--spool-max-s", limits.max_s, "Longest copy of a log from a pipe or a device (s)")
      ->capture_default_str()
      ->check(finite_in(1.0, kMaxSpoolS));
  cli.add_option("--spool-idle-s", limits.idle_s,
                 "A pipe or a device silent this long (s) is an error (a FIFO with no writer)")
      ->capture_default_str()
      ->check(finite_in(0.1, kMaxSpoolS));
}

InputSpool::~InputSpool() {
  std::error_code ec;
  if (!folder_.empty()) std::filesystem::remove_all(folder_, ec);
  if (lock_fd_ >= 0) ::close(lock_fd_);
  forget_at_signal();
}

io::Result<void> InputSpool::make_folder() {
  std::error_code ec;
  const auto temp = std::filesystem::temp_directory_path(ec);
  if (ec)
    return tl::unexpected(io::file_error("$TMPDIR", "input", "no folder for temporary files", ec.value()));
  remove_stale_spools(temp);
  std::string pattern = (temp / (kSpoolFolderPrefix + std::to_string(::getpid()) + "-XXXXXX")).string();
  if (!::mkdtemp(pattern.data()))
    return tl::unexpected(io::file_error(pattern, "input", "cannot create a folder for the copy", errno));
  folder_ = pattern;
  remove_at_signal(folder_);
  lock_fd_ = ::open(folder_.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);  // alive while held
  if (lock_fd_ < 0 || ::flock(lock_fd_, LOCK_EX | LOCK_NB) != 0)
    return tl::unexpected(io::file_error(folder_, "input", "cannot lock the folder for the copy", errno));
  return {};
}

io::Result<std::filesystem::path> InputSpool::take(const std::string& input) {
  const bool from_stdin = input == kStandardInput;
  std::error_code ec;
  std::string what = "standard input";  // what the input is, for its messages
  if (!from_stdin) {
    const auto status = std::filesystem::status(input, ec);
    what = io::file_type_text(status.type());
    if (ec) return tl::unexpected(io::file_error(input, "input", "cannot read", ec.value()));
    if (std::filesystem::is_regular_file(status) || std::filesystem::is_directory(status)) return input;
    if (std::filesystem::is_block_file(status))
      return tl::unexpected(
          io::file_error(input, "input", "a block device, not a log: give a file copied from it"));
  }
  if (folder_.empty()) {
    if (auto ok = make_folder(); !ok) return tl::unexpected(ok.error());
  }
  // Never blocks in open: a FIFO with no writer and a serial port without carrier open at once.
  const int fd =
      from_stdin ? STDIN_FILENO : ::open(input.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK | O_NOCTTY);
  if (fd < 0) return tl::unexpected(io::file_error(input, "input", "cannot open", errno));
  // One folder a copy: two inputs of one name (a/x.bin and b/x.bin, "- -") keep their names.
  const auto own = folder_ / std::to_string(copies_++);
  if (::mkdir(own.c_str(), 0700) != 0) {
    if (!from_stdin) ::close(fd);
    return tl::unexpected(io::file_error(input, "input", "cannot create a folder for the copy", errno));
  }
  remove_at_signal(own);
  const auto copy_path = own / (from_stdin ? std::filesystem::path(kStandardInputName)
                                           : std::filesystem::path(input).filename());
  auto copied = copy(fd, input, what, copy_path);
  if (!from_stdin) ::close(fd);
  if (!copied) {
    ::unlink(copy_path.c_str());
    return tl::unexpected(copied.error());
  }
  return copy_path;
}

io::Result<void> InputSpool::copy(int fd, const std::string& input, const std::string& what,
                                  const std::filesystem::path& copy_path) {
  remove_at_signal(copy_path);
  auto out = io::OutputFile::create_growing(copy_path);  // under its own name: the signal handler knows it
  if (!out) return tl::unexpected(out.error());
  auto fail = [&](const std::string& why, int e = 0) {
    return tl::unexpected(io::file_error(input, "input", why, e));
  };
  const auto max_bytes = static_cast<std::uint64_t>(limits_.max_mb * kBytesPerMb);
  std::uint64_t total = 0;
  std::array<char, kCopyChunkBytes> buffer;
  const auto start = Clock::now();
  auto last_byte = start;
  for (;;) {
    if (seconds_since(start) > limits_.max_s)
      return fail(what + " still sends after " + number(limits_.max_s) + " s (--spool-max-s)");
    const double left_s =
        std::min(limits_.idle_s - seconds_since(last_byte), limits_.max_s - seconds_since(start));
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(std::ceil(std::max(left_s, 0.0) * kMsPerS)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) return fail("cannot wait for data", errno);
    if (ready == 0) {
      if (seconds_since(last_byte) >= limits_.idle_s)
        return fail("no data from " + what + " for " + number(limits_.idle_s) +
                    " s (--spool-idle-s): a FIFO with no writer, or a silent device?");
      continue;
    }
    const ssize_t n = ::read(fd, buffer.data(), buffer.size());
    if (n == 0) break;
    if (n < 0 && errno == EAGAIN && seconds_since(last_byte) >= limits_.idle_s)  // readable, yet nothing
      return fail("no data from " + what + " for " + number(limits_.idle_s) + " s (--spool-idle-s)");
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
    if (n < 0) return fail("read failed", errno);
    total += static_cast<std::uint64_t>(n);
    if (total > max_bytes)
      return fail(what + " gave more than " + number(limits_.max_mb) +
                  " MB (--spool-max-mb): an endless device, not a log?");
    if (!out->stream().write(buffer.data(), n))
      return fail("cannot copy to " + copy_path.string() + ": " + out->write_failure());
    last_byte = Clock::now();
  }
  return out->commit();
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
