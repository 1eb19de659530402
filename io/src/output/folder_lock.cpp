#include "pipescan/io/output/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <utility>

#include "pipescan/io/output/output_file.h"

namespace pipescan::io {
namespace {

constexpr const char* kField = "lock";
constexpr std::size_t kPidBytes = 32;

std::string holder_of(int fd) {
  char text[kPidBytes] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string pid(text, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() ? "another pipescan" : "pipescan pid " + pid;
}

}  // namespace

Result<FolderLock> FolderLock::acquire(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return tl::unexpected(file_error(folder, kField, "cannot create the folder", ec.value()));
  const auto file = folder / kLockFile;
  const int fd = ::open(file.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0666);
  if (fd < 0) return tl::unexpected(file_error(file, kField, "cannot open the lock file", errno));
  if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
    const int e = errno;
    const std::string holder = holder_of(fd);
    ::close(fd);
    if (e == EWOULDBLOCK)
      return tl::unexpected(
          file_error(folder, kField, "in use by " + holder + "; wait for it or use another --out"));
    return tl::unexpected(file_error(file, kField, "cannot lock", e));
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, pid.data(), pid.size(), 0) < 0) {
    // The pid is only for the message of a second run; the lock holds without it.
  }
  remove_stale_temporaries(folder);
  return FolderLock(fd);
}

FolderLock::FolderLock(FolderLock&& other) noexcept : fd_(std::exchange(other.fd_, -1)) {}
FolderLock& FolderLock::operator=(FolderLock&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
  }
  return *this;
}
FolderLock::~FolderLock() {
  if (fd_ >= 0) ::close(fd_);
}

}  // namespace pipescan::io
