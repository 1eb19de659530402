#pragma once
// Fixed-size records appended in order and read back in order or by index, holding at most one
// chunk in memory: full chunks go to an unnamed scratch file in the temporary directory (TMPDIR),
// unlinked at once, so a long log's per-ping records cost disk, not memory, and nothing is left
// behind. If the scratch file cannot be made or written (no space), the records stay in memory
// and spilling stops: never an error, never a lost record (on_disk() tells which). Reads are
// pread()s, so a const spool may be read from several threads. Move-only.
#include <algorithm>
#include <cstddef>
#include <cstring>
#include <span>
#include <type_traits>
#include <vector>

namespace pipescan::io {

class RecordSpool {
 public:
  static constexpr std::size_t kDefaultChunkBytes = std::size_t{1} << 16;
  explicit RecordSpool(std::size_t record_bytes, std::size_t chunk_bytes = kDefaultChunkBytes);
  ~RecordSpool();
  RecordSpool(RecordSpool&& other) noexcept;
  RecordSpool& operator=(RecordSpool&& other) noexcept;
  RecordSpool(const RecordSpool&) = delete;
  RecordSpool& operator=(const RecordSpool&) = delete;

  std::size_t record_bytes() const { return record_bytes_; }
  std::size_t size() const { return on_file_ + tail_.size() / record_bytes_; }
  bool empty() const { return size() == 0; }
  bool on_disk() const { return on_file_ > 0; }

  void append(std::span<const std::byte> record);  // record.size() == record_bytes()
  // Records first, first + 1, ... into out (a whole number of records, at least one, all < size()):
  // one pread for those on the file.
  void read(std::size_t first, std::span<std::byte> out) const;
  // f(std::span<const std::byte>) for every record in order, a chunk read at a time.
  template <class F>
  void for_each(F&& f) const {
    std::vector<std::byte> chunk(std::min(on_file_, chunk_records_) * record_bytes_);
    for (std::size_t first = 0; first < on_file_; first += chunk_records_) {
      const std::size_t n = std::min(chunk_records_, on_file_ - first);
      read_file(first, n, chunk.data());
      for (std::size_t k = 0; k < n; ++k)
        f(std::span<const std::byte>(chunk.data() + k * record_bytes_, record_bytes_));
    }
    for (std::size_t at = 0; at < tail_.size(); at += record_bytes_)
      f(std::span<const std::byte>(tail_.data() + at, record_bytes_));
  }

 private:
  void spill();
  void read_file(std::size_t first, std::size_t count, std::byte* out) const;

  std::size_t record_bytes_;
  std::size_t chunk_records_;
  std::vector<std::byte> tail_;  // records after the file's, in order
  std::size_t on_file_ = 0;      // records in the scratch file
  int fd_ = -1;
  bool spill_failed_ = false;
};

// A RecordSpool of one trivially copyable type.
template <class T>
class Spool {
  static_assert(std::is_trivially_copyable_v<T>, "records are copied as bytes");

 public:
  explicit Spool(std::size_t chunk_bytes = RecordSpool::kDefaultChunkBytes)
      : spool_(sizeof(T), chunk_bytes) {}
  std::size_t size() const { return spool_.size(); }
  bool empty() const { return spool_.empty(); }
  bool on_disk() const { return spool_.on_disk(); }
  void push_back(const T& value) { spool_.append(std::as_bytes(std::span<const T, 1>(&value, 1))); }
  T operator[](std::size_t index) const {
    T value;
    spool_.read(index, std::as_writable_bytes(std::span<T, 1>(&value, 1)));
    return value;
  }
  // Records first, first + 1, ... into out (out.size() of them, at least one).
  void read(std::size_t first, std::span<T> out) const { spool_.read(first, std::as_writable_bytes(out)); }
  // f(const T&) for every record in order.
  template <class F>
  void for_each(F&& f) const {
    spool_.for_each([&](std::span<const std::byte> bytes) {
      T value;
      std::memcpy(&value, bytes.data(), sizeof(T));
      f(static_cast<const T&>(value));
    });
  }

 private:
  RecordSpool spool_;
};

// Reads a Spool<T> in order, a block of records at a time (one pread each). The spool must outlive it.
template <class T>
class SpoolReader {
 public:
  static constexpr std::size_t kBlockRecords = 1024;
  explicit SpoolReader(const Spool<T>& spool) : spool_(&spool) {}
  // The next record, or nullptr at the end; valid until the next call.
  const T* next() {
    if (next_ >= spool_->size()) return nullptr;
    if (next_ >= block_first_ + block_.size()) {
      block_first_ = next_;
      block_.resize(std::min(kBlockRecords, spool_->size() - next_));
      spool_->read(block_first_, std::span<T>(block_));
    }
    return &block_[next_++ - block_first_];
  }

 private:
  const Spool<T>* spool_;
  std::vector<T> block_;
  std::size_t block_first_ = 0, next_ = 0;
};

}  // namespace pipescan::io
