#pragma once
// Finds MAVLink v1/v2 frames in a byte stream fed in arbitrary chunks; next() yields frames and
// problems in stream order. A failed candidate (bad CRC, unknown incompat flag, v1 length other than
// the base length, cut-off tail) is rescanned from the byte after its magic, so no intact frame behind
// it is lost; each damaged region is reported once with its offset. Unknown ids (CRC not checkable):
// delivered unchecked only if a magic byte follows and no CRC-checked frame starts inside
// (docs/telemetry.md). Memory: one frame plus the last chunk. Not thread-safe; allocation-free once warm.
#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pipescan/io/mavlink/frame.h"

namespace pipescan::io::mavlink {

// CRC_EXTRA of a message id known to the caller but not to messages.h (another dialect).
struct CrcExtraEntry {
  std::uint32_t msgid = 0;
  std::uint8_t crc_extra = 0;
  std::uint8_t min_length = 0;  // base length, checked against v1 frames; 0 = do not check
};

struct StreamParserOptions {
  // Ids whose CRC can be checked besides messages.h's table (which wins on a clash).
  std::vector<CrcExtraEntry> additional_crc_extras;
  // Deliver unknown-id frames (unverified) when they pass the magic-follows test. false treats
  // every unknown id as a failed candidate: stricter in noise, but a clean stream from a richer
  // dialect then reports each such frame as damage.
  bool accept_unknown_ids = true;
};

struct StreamParserStats {
  std::uint64_t bytes_in = 0;
  std::uint64_t frames = 0;       // frames delivered: CRC-checked plus unknown-id
  std::uint64_t frame_bytes = 0;  // bytes of delivered frames
  std::uint64_t frames_v1 = 0;
  std::uint64_t frames_v2 = 0;
  std::uint64_t signed_frames = 0;       // v2 frames with a signature (passed over, not verified)
  std::uint64_t unknown_id_frames = 0;   // delivered without a CRC check
  std::uint64_t crc_failures = 0;        // candidates whose CRC did not match
  std::uint64_t length_failures = 0;     // v1 candidates whose length is not the base length
  std::uint64_t incompat_failures = 0;   // v2 candidates with incompat bits we do not understand
  std::uint64_t unknown_id_rejects = 0;  // unknown-id candidates not followed by a magic byte
  std::uint64_t truncated_tail = 0;      // candidate cut off by the end of the stream
  std::uint64_t bytes_skipped = 0;       // bytes that belonged to no delivered frame
  std::uint64_t seq_lost = 0;            // frames missing by seq, per (sysid, compid) of CRC-checked frames
  // After finish() and draining next(): bytes_in == frame_bytes + bytes_skipped.
};

// One damaged region: the bytes from offset up to the next delivered frame (or the end), named after
// the first failed candidate in it, or Garbage if none.
struct StreamProblem {
  enum class Kind { Crc, Length, IncompatFlags, UnknownId, Garbage, TruncatedTail };
  Kind kind = Kind::Garbage;
  std::uint64_t offset = 0;  // stream offset of the first skipped byte
  std::uint64_t length = 0;  // bytes skipped
  std::string what;
};
// "crc", "length", "incompat_flags", "unknown_id", "garbage", "truncated_tail"
const char* to_string(StreamProblem::Kind kind);

struct StreamEvent {
  std::optional<FrameView> frame;        // set for a frame; its spans are valid until the next call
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
  // Oldest stream offset a future event can still name.
  std::uint64_t oldest_pending_offset() const {
    return garbage_start_ ? *garbage_start_ : base_offset_ + pos_;
  }
  void reset();

 private:
  void compact();
  StreamParserOptions options_;
  StreamParserStats stats_;
  std::vector<std::uint8_t> buffer_;
  std::size_t pos_ = 0;
  std::uint64_t base_offset_ = 0;
  std::optional<std::uint64_t> garbage_start_;
  std::optional<StreamProblem> run_problem_;
  std::map<std::uint16_t, std::uint8_t> last_seq_;  // (sysid << 8 | compid) -> seq
  bool finished_ = false;
};

}  // namespace pipescan::io::mavlink
