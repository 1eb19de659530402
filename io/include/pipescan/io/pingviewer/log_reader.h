#pragma once
// Streams a Ping Viewer sensor log (.bin, v1 or headerless): records of raw sensor bytes are
// re-framed as one continuous Ping protocol stream, and each intact message comes out with the
// elapsed time of the record that holds its last byte. Memory stays bounded by one read chunk
// plus one frame, whatever the file's size. Damage (a truncated record, a garbage length, a cut or
// corrupted frame) comes out as an IoError naming the file offset; reading goes on after it and
// every intact message is still delivered. A damaged header is such damage: the records after it are
// found by scanning, and so is a record time that goes back (later times continue from the last one).
// Not thread-safe; one reader per file.
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/pingviewer/log_header.h"

namespace pipescan::io::pingviewer {

struct LogReaderOptions {
  // Bytes read from the file at a time: the memory bound.
  std::size_t chunk_size = 1 << 16;
  // A record longer than this is taken as a corrupt length word. A record is what one read of the
  // serial port or UDP socket returned: real ones are <= 1224 bytes, and a UDP datagram is < 64 KiB.
  std::uint32_t max_record_size = 1 << 16;
};

struct LogMessage {
  double t_s = 0.0;               // elapsed seconds since the recording started
  std::size_t record = 0;         // record holding the frame's last byte
  std::uint64_t file_offset = 0;  // file offset of the frame's first byte
  // File offset of the record holding that byte: a reader of the file from there (open_memory of
  // the bytes, as a headerless log) meets this frame again (a viewer's on-demand decode).
  std::uint64_t record_offset = 0;
  ping::FrameView frame;  // borrows the reader's buffer until the next call
  ping::Message message;  // decoded; arrays borrow the same buffer
};

// At the end, header + framing + stream + unread bytes = file_size: every byte is accounted for.
struct LogReaderStats {
  std::uint64_t file_size = 0;
  std::uint64_t records = 0;
  std::uint64_t header_bytes = 0;   // an intact v1 header
  std::uint64_t framing_bytes = 0;  // the records' time strings and length words
  std::uint64_t stream_bytes = 0;   // the records' data: the sensor's bytes
  std::uint64_t unread_bytes = 0;   // in no record: a damaged header, damage between records, a cut tail
  std::map<std::uint16_t, std::uint64_t> frames_by_id;  // intact frames per message id
  std::uint64_t decode_failures = 0;                    // intact frames whose payload did not decode
  std::uint64_t checksum_failures = 0;
  std::uint64_t bytes_skipped = 0;  // stream bytes that were not in an intact frame
  std::uint64_t problems = 0;
  std::uint64_t time_resets = 0;              // record times earlier than the one before (problems too)
  std::optional<double> first_t_s, last_t_s;  // record times seen (after a reset, continued)
};

class LogReader {
 public:
  static Result<std::unique_ptr<LogReader>> open(const std::filesystem::path& file,
                                                 const LogReaderOptions& options = {});
  // Reads from memory (fuzzing, tests, embedded data); bytes must outlive the reader.
  static Result<std::unique_ptr<LogReader>> open_memory(std::span<const std::uint8_t> bytes,
                                                        const std::filesystem::path& name = "<memory>",
                                                        const LogReaderOptions& options = {});
  ~LogReader();

  // True when the first bytes are a v1 header or a headerless first record.
  static bool recognises(std::span<const std::uint8_t> head);

  const LogHeader& header() const;
  // A message, or an IoError after which next() may be called again; nullopt at the end.
  std::optional<Result<LogMessage>> next();
  const LogReaderStats& stats() const;

  struct Impl;

 private:
  explicit LogReader(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipescan::io::pingviewer
