#pragma once
// Streams a MAVLink telemetry log (.tlog: records of an 8-byte big-endian Unix timestamp in us, then
// one whole v1/v2 frame; MAVProxy, QGroundControl, pymavlink) in bounded memory (a read window).
// Damage (bad CRC, impossible length, no frame start at +8, cut-off tail) gives one IoError per damaged
// region at the failed record's file offset; the reader rescans from the byte after it for a record
// that passes the stream parser's checks and has a plausible timestamp, and goes on. Not thread-safe.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/mavlink/frame.h"
#include "pipescan/io/mavlink/messages.h"
#include "pipescan/io/mavlink/stream_parser.h"
#include "pipescan/io/mavlink/tlog_record.h"

namespace pipescan::io::mavlink {

struct TlogReaderOptions {
  // Bytes read from the file at a time: the memory bound. At least 512.
  std::size_t chunk_size = 1 << 16;
  // While resynchronising after damage, a candidate record is accepted only if its timestamp lies
  // within this many seconds of the last good record's (a random 8 bytes almost never do). Lower it
  // for stricter resync in noisy files; raise it for logs that really jump (> 0).
  double resync_time_window_s = 86400.0;
  // As in StreamParserOptions.
  std::vector<CrcExtraEntry> additional_crc_extras;
  bool accept_unknown_ids = true;
};
// Empty when valid; otherwise one "TlogReaderOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const TlogReaderOptions& options);

struct TlogRecord {
  std::uint64_t timestamp_us = 0;  // as recorded
  double t_s = 0.0;                // timestamp_us / 1e6: seconds since the Unix epoch
  std::size_t record = 0;          // index among the records delivered
  std::uint64_t file_offset = 0;   // of the timestamp; frame.offset is the magic's, 8 bytes on
  FrameView frame;                 // borrows the reader's window until the next call
  Message message;                 // decoded; spans borrow the same window
};

struct TlogReaderStats {
  std::uint64_t file_size = 0;
  std::uint64_t records = 0;       // delivered
  std::uint64_t record_bytes = 0;  // bytes of delivered records (timestamps included)
  std::map<std::uint32_t, std::uint64_t> frames_by_id;
  std::uint64_t frames_v1 = 0, frames_v2 = 0, signed_frames = 0;
  std::uint64_t unknown_id_frames = 0;  // delivered without a CRC check
  std::uint64_t crc_failures = 0, length_failures = 0, incompat_failures = 0, unknown_id_rejects = 0;
  std::uint64_t bad_frame_start = 0;  // records whose byte at +8 is neither 0xFD nor 0xFE
  std::uint64_t truncated = 0;        // a record cut off by the end of the file
  std::uint64_t bytes_skipped = 0;    // bytes in no delivered record
  std::uint64_t problems = 0;         // IoErrors returned
  std::uint64_t seq_lost = 0;         // frames missing by seq per (sysid, compid)
  std::uint64_t time_backwards = 0;   // records stamped earlier than the record before
  std::optional<std::uint64_t> first_timestamp_us, last_timestamp_us;  // of delivered records, file order
  // At the end: file_size == record_bytes + bytes_skipped.
};

class TlogReader {
 public:
  // Fails when the file cannot be opened or the options are invalid; damage inside is reported by next().
  static Result<std::unique_ptr<TlogReader>> open(const std::filesystem::path& file,
                                                  const TlogReaderOptions& options = {});
  // Reads from memory (fuzzing, tests); bytes must outlive the reader.
  static Result<std::unique_ptr<TlogReader>> open_memory(std::span<const std::uint8_t> bytes,
                                                         const std::filesystem::path& name = "<memory>",
                                                         const TlogReaderOptions& options = {});
  ~TlogReader();

  // True when the head looks like a tlog: a frame start at byte 8 whose frame, if whole in head,
  // passes its CRC (or is of an unknown id).
  static bool recognises(std::span<const std::uint8_t> head);

  // A record, or an IoError after which next() may be called again; nullopt at the end.
  std::optional<Result<TlogRecord>> next();
  const TlogReaderStats& stats() const;

  struct Impl;

 private:
  explicit TlogReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipescan::io::mavlink
