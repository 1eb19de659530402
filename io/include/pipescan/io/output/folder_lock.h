#pragma once
// An output folder held by one run: flock(2) on a lock file in it, released when the FolderLock goes
// (or the process dies). A second run into a held folder gets an error naming the folder and the
// holder's pid, never a mix of two runs' files. Taking it also removes temporaries of killed runs.
// The lock file is never a link (refused, not followed) and is writable by whoever may write the folder.
#include <filesystem>

#include "pipescan/io/io_error.h"

namespace pipescan::io {

class FolderLock {
 public:
  // Creates the folder if needed.
  static Result<FolderLock> acquire(const std::filesystem::path& folder);
  FolderLock(FolderLock&& other) noexcept;
  FolderLock& operator=(FolderLock&& other) noexcept;
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  ~FolderLock();

 private:
  explicit FolderLock(int fd) : fd_(fd) {}
  int fd_ = -1;
};

inline constexpr const char* kLockFile = ".pipescan-lock";

}  // namespace pipescan::io
