#pragma once
// Finds Ping protocol frames in a byte stream delivered in arbitrary chunks.
// feed() appends bytes; next() yields frames and problems in stream order until it needs more.
// On a bad checksum or an impossible length it rescans from the byte after the failed 'B', so an
// intact frame right behind a damaged one is never lost (the reference parsers skip the whole
// claimed frame). finish() marks the end: an incomplete tail becomes a problem and is rescanned too.
// Memory: bounded by one frame plus the last chunk. Not thread-safe; allocation-free once warm.
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/frame.h"

namespace pipescan::io::ping {

struct StreamParserOptions {
  // Largest payload accepted; a longer claimed length is treated as corruption. Ping Viewer's
  // own limit is 10230; lowering it speeds up resynchronisation in garbage.
  std::size_t max_payload_size = kMaxPayloadSize;
};

struct StreamParserStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t frames = 0;             // intact frames delivered
  std::uint64_t checksum_failures = 0;  // candidate frames whose checksum did not match
  std::uint64_t length_failures = 0;    // candidates with an impossible payload length
  std::uint64_t truncated_tail = 0;     // candidate cut off by the end of the stream
  std::uint64_t bytes_skipped = 0;      // bytes that belonged to no intact frame
};

// One damaged region: the bytes from offset up to the next intact frame (or the end), named after
// the first failed frame candidate in it (Checksum, Length, TruncatedTail) or Garbage if none.
struct StreamProblem {
  enum class Kind { Checksum, Length, Garbage, TruncatedTail };
  Kind kind = Kind::Garbage;
  std::uint64_t offset = 0;  // stream offset of the first skipped byte
  std::uint64_t length = 0;  // bytes skipped
  std::string what;
};

struct StreamEvent {
  std::optional<FrameView> frame;      // set for a frame; its payload is valid until the next call
  std::optional<StreamProblem> problem;  // set for a problem
};

class StreamParser {
 public:
  explicit StreamParser(const StreamParserOptions& options = {});
  void feed(std::span<const std::uint8_t> bytes);
  // No more bytes will come.
  void finish();
  // The next frame or problem, or nullopt when more input is needed (or the stream is done).
  std::optional<StreamEvent> next();
  const StreamParserStats& stats() const { return stats_; }
  // Stream offset of the next byte feed() will append.
  std::uint64_t stream_end() const { return base_offset_ + buffer_.size(); }
  // Oldest stream offset a future event can still name (start of a pending skipped run or of
  // the unparsed bytes): a caller that maps offsets may forget everything before it.
  std::uint64_t oldest_pending_offset() const {
    return garbage_start_ ? *garbage_start_ : base_offset_ + pos_;
  }
  void reset();

 private:
  void compact();
  StreamParserOptions options_;
  StreamParserStats stats_;
  std::vector<std::uint8_t> buffer_;
  std::size_t pos_ = 0;                 // first unconsumed byte in buffer_
  std::uint64_t base_offset_ = 0;       // stream offset of buffer_[0]
  std::optional<std::uint64_t> garbage_start_;  // start of a run of skipped bytes being counted
  std::optional<StreamProblem> run_problem_;    // first failed frame candidate in that run
  bool finished_ = false;
};

}  // namespace pipescan::io::ping
