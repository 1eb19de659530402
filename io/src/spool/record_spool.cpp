#include "pipescan/io/spool/record_spool.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <utility>

#include "pipescan/io/io_error.h"

namespace pipescan::io {
namespace {

// An unnamed read-write file in the temporary directory (TMPDIR, else /tmp), or -1.
int open_scratch_file() {
  std::error_code ec;
  const std::filesystem::path dir = std::filesystem::temp_directory_path(ec);
  if (ec) return -1;
  std::string name = (dir / "pipescan-spool-XXXXXX").string();
  const int fd = ::mkstemp(name.data());
  if (fd < 0) return -1;
  ::unlink(name.c_str());  // gone from the directory; the space is freed when fd closes
  return fd;
}

bool write_all(int fd, const std::byte* data, std::size_t n, off_t at) {
  while (n > 0) {
    const ssize_t w = ::pwrite(fd, data, n, at);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    data += w;
    n -= static_cast<std::size_t>(w);
    at += w;
  }
  return true;
}

}  // namespace

RecordSpool::RecordSpool(std::size_t record_bytes, std::size_t chunk_bytes)
    : record_bytes_(record_bytes),
      chunk_records_(std::max<std::size_t>(1, chunk_bytes / std::max<std::size_t>(1, record_bytes))) {
  if (record_bytes == 0) throw std::invalid_argument("RecordSpool: record_bytes must be > 0");
}

RecordSpool::~RecordSpool() {
  if (fd_ >= 0) ::close(fd_);
}

RecordSpool::RecordSpool(RecordSpool&& other) noexcept
    : record_bytes_(other.record_bytes_),
      chunk_records_(other.chunk_records_),
      tail_(std::move(other.tail_)),
      on_file_(std::exchange(other.on_file_, 0)),
      fd_(std::exchange(other.fd_, -1)),
      spill_failed_(other.spill_failed_) {
  other.tail_.clear();
}

RecordSpool& RecordSpool::operator=(RecordSpool&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    record_bytes_ = other.record_bytes_;
    chunk_records_ = other.chunk_records_;
    tail_ = std::move(other.tail_);
    other.tail_.clear();
    on_file_ = std::exchange(other.on_file_, 0);
    fd_ = std::exchange(other.fd_, -1);
    spill_failed_ = other.spill_failed_;
  }
  return *this;
}

void RecordSpool::append(std::span<const std::byte> record) {
  if (record.size() != record_bytes_)
    throw std::invalid_argument("RecordSpool::append: a record of " + std::to_string(record.size()) +
                                " bytes, the spool's are " + std::to_string(record_bytes_));
  tail_.insert(tail_.end(), record.begin(), record.end());
  if (!spill_failed_ && tail_.size() >= chunk_records_ * record_bytes_) spill();
}

void RecordSpool::spill() {
  if (fd_ < 0) fd_ = open_scratch_file();
  const auto at = static_cast<off_t>(on_file_ * record_bytes_);
  if (fd_ < 0 || !write_all(fd_, tail_.data(), tail_.size(), at)) {
    spill_failed_ = true;  // keep everything after the file's records in memory from now on
    return;
  }
  on_file_ += tail_.size() / record_bytes_;
  tail_.clear();
}

void RecordSpool::read_file(std::size_t first, std::size_t count, std::byte* out) const {
  std::size_t n = count * record_bytes_;
  auto at = static_cast<off_t>(first * record_bytes_);
  while (n > 0) {
    const ssize_t r = ::pread(fd_, out, n, at);
    if (r < 0 && errno == EINTR) continue;
    // The file was written by this process and is not visible to others: a short read means the
    // disk failed under it, which no caller can recover from.
    if (r <= 0) {
      const std::string why = r < 0 ? std::strerror(errno) : "it ended early";
      throw EnvironmentError("the scratch file in " + std::filesystem::temp_directory_path().string() +
                             " could not be read back: " + why);
    }
    out += r;
    n -= static_cast<std::size_t>(r);
    at += r;
  }
}

void RecordSpool::read(std::size_t first, std::span<std::byte> out) const {
  const std::size_t count = out.size() / record_bytes_;
  if (count == 0 || out.size() % record_bytes_ != 0 || first >= size() || count > size() - first)
    throw std::out_of_range("RecordSpool::read: " + std::to_string(out.size()) + " bytes from record " +
                            std::to_string(first) + " of " + std::to_string(size()) + " records of " +
                            std::to_string(record_bytes_) + " bytes");
  const std::size_t from_file = first < on_file_ ? std::min(count, on_file_ - first) : 0;
  if (from_file > 0) read_file(first, from_file, out.data());
  if (from_file < count) {
    const std::size_t at = (first + from_file - on_file_) * record_bytes_;
    std::copy_n(tail_.data() + at, (count - from_file) * record_bytes_,
                out.data() + from_file * record_bytes_);
  }
}

}  // namespace pipescan::io
