#include "pipescan/io/output/folder_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <string>
#include <utility>

#include "pipescan/io/output/output_file.h"

namespace pipescan::io {
namespace {

constexpr const char* kField = "lock";
constexpr std::size_t kPidBytes = 32;
constexpr mode_t kLockMode = 0666;  // less the umask; share_like_folder() widens it

std::string holder_of(int fd) {
  char text[kPidBytes] = {};
  const ssize_t n = ::pread(fd, text, sizeof text - 1, 0);
  std::string pid(text, n > 0 ? static_cast<std::size_t>(n) : 0);
  while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
  return pid.empty() ? "another pipescan" : "pipescan pid " + pid;
}

// The lock file, opened without following a link (one planted there would be written through), never
// a hard link to another file, and without blocking; another user's lock file is opened read-only,
// which flock(2) accepts.
Result<int> open_lock_file(const std::filesystem::path& file) {
  constexpr int kFlags = O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK;
  int fd = ::open(file.c_str(), O_RDWR | O_CREAT | kFlags, kLockMode);
  if (fd < 0 && errno == EACCES) fd = ::open(file.c_str(), O_RDONLY | kFlags);
  if (fd < 0 && errno == ELOOP)
    return tl::unexpected(
        file_error(file, kField, "is a symbolic link; remove it (a lock is never followed)"));
  if (fd < 0) return tl::unexpected(file_error(file, kField, "cannot open the lock file", errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    return tl::unexpected(file_error(file, kField, "is not a regular file; remove it"));
  }
  if (st.st_nlink != 1) {  // a hard link to another file: the pid would overwrite it
    ::close(fd);
    return tl::unexpected(file_error(file, kField, "has other names (a hard link); remove it"));
  }
  return fd;
}

// Users who may write the folder may take its lock: the lock file gets the folder's group and
// other write bits (a shared folder's lock is not one user's).
void share_like_folder(int fd, const std::filesystem::path& folder) {
  struct stat dir {
  }, lock{};
  if (::stat(folder.c_str(), &dir) != 0 || ::fstat(fd, &lock) != 0 || lock.st_uid != ::geteuid()) return;
  const mode_t wanted = (lock.st_mode & 07777) | (dir.st_mode & (S_IWGRP | S_IWOTH)) |
                        ((dir.st_mode & S_IWGRP) ? S_IRGRP : 0) | ((dir.st_mode & S_IWOTH) ? S_IROTH : 0);
  if (wanted != (lock.st_mode & 07777)) (void)::fchmod(fd, wanted);
}

}  // namespace

Result<FolderLock> FolderLock::acquire(const std::filesystem::path& folder) {
  std::error_code ec;
  std::filesystem::create_directories(folder, ec);
  if (ec) return tl::unexpected(file_error(folder, kField, "cannot create the folder", ec.value()));
  const auto file = folder / kLockFile;
  auto opened = open_lock_file(file);
  if (!opened) return tl::unexpected(opened.error());
  const int fd = *opened;
  share_like_folder(fd, folder);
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
