#include "pipescan/io/mavlink/tlog_reader.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <optional>
#include <utility>

#include "frame_check.h"

namespace pipescan::io::mavlink {
namespace {

// Bytes that decide one record: the timestamp, the largest frame, and the next record's timestamp
// and magic (the follow test for an unknown id).
constexpr std::size_t kLookahead = kTlogRecordMax + kTlogTimestampSize + 1;
constexpr std::size_t kMinChunk = 512;

const char* field_of(StreamProblem::Kind kind) {
  switch (kind) {
    case StreamProblem::Kind::Crc:
      return "mavlink.frame.checksum";
    case StreamProblem::Kind::Length:
      return "mavlink.frame.len";
    case StreamProblem::Kind::IncompatFlags:
      return "mavlink.frame.incompat_flags";
    case StreamProblem::Kind::UnknownId:
      return "mavlink.frame.msgid";
    case StreamProblem::Kind::Garbage:
      return "tlog.record";
    case StreamProblem::Kind::TruncatedTail:
      return "tlog.record";
  }
  return "tlog.record";
}

std::string hex_offset(std::uint64_t offset) {
  char text[32];
  std::snprintf(text, sizeof text, "0x%llx", static_cast<unsigned long long>(offset));
  return text;
}

}  // namespace

std::vector<std::string> validate(const TlogReaderOptions& options) {
  std::vector<std::string> problems;
  if (options.chunk_size < kMinChunk) {
    problems.push_back("TlogReaderOptions::chunk_size = " + std::to_string(options.chunk_size) +
                       ": must be >= 512");
  }
  if (!(options.resync_time_window_s > 0.0)) {
    problems.push_back("TlogReaderOptions::resync_time_window_s = " +
                       std::to_string(options.resync_time_window_s) + ": must be > 0");
  }
  return problems;
}

struct TlogReader::Impl {
  std::filesystem::path file;
  TlogReaderOptions options;
  std::ifstream in;
  std::span<const std::uint8_t> memory;
  bool from_memory = false;
  std::uint64_t source_pos = 0;

  std::vector<std::uint8_t> win;
  std::size_t win_pos = 0;
  std::uint64_t win_offset = 0;

  TlogReaderStats stats;
  std::map<std::uint16_t, std::uint8_t> last_seq;
  std::optional<std::uint64_t> last_good_timestamp_us;
  std::optional<Result<TlogRecord>> held;  // a record whose time-goes-back problem went first
  bool done = false;

  std::uint64_t offset() const { return win_offset + win_pos; }
  bool source_exhausted() const { return source_pos >= stats.file_size; }

  std::size_t ensure(std::size_t n) {
    std::size_t avail = win.size() - win_pos;
    if (avail >= n || source_exhausted()) return avail;
    if (win_pos > 0) {
      std::memmove(win.data(), win.data() + win_pos, avail);
      win.resize(avail);
      win_offset += win_pos;
      win_pos = 0;
    }
    const std::size_t want = std::max(options.chunk_size, n - avail);
    const std::size_t old = win.size();
    win.resize(old + want);
    std::size_t got = 0;
    if (from_memory) {
      got = static_cast<std::size_t>(std::min<std::uint64_t>(want, memory.size() - source_pos));
      std::memcpy(win.data() + old, memory.data() + source_pos, got);
    } else {
      in.read(reinterpret_cast<char*>(win.data() + old), static_cast<std::streamsize>(want));
      got = static_cast<std::size_t>(in.gcount());
      if (got < want) stats.file_size = source_pos + got;  // the file shrank or ended early
    }
    source_pos += got;
    win.resize(old + got);
    return win.size() - win_pos;
  }

  // Whether a record starts at the current position: the frame check, with the byte at +8 first.
  detail::FrameCheck check_here(std::size_t avail) const {
    const std::uint8_t* p = win.data() + win_pos;
    if (avail < kTlogTimestampSize + 1) {
      detail::FrameCheck c;
      c.outcome = detail::FrameCheck::Outcome::Failed;
      c.kind = StreamProblem::Kind::TruncatedTail;
      c.what = "file ends " + std::to_string(avail) + " bytes into a record";
      return c;
    }
    if (!is_magic(p[kTlogTimestampSize])) {
      detail::FrameCheck c;
      c.outcome = detail::FrameCheck::Outcome::Failed;
      c.kind = StreamProblem::Kind::Garbage;
      char text[96];
      std::snprintf(text, sizeof text, "byte 0x%02x after the timestamp is not a frame start (0xFD or 0xFE)",
                    p[kTlogTimestampSize]);
      c.what = text;
      return c;
    }
    const detail::CrcLookup lookup(options.additional_crc_extras);
    detail::FrameCheck c =
        detail::check_frame({p + kTlogTimestampSize, avail - kTlogTimestampSize}, source_exhausted(), lookup,
                            kTlogTimestampSize, options.accept_unknown_ids);
    if (c.outcome == detail::FrameCheck::Outcome::Failed && c.kind == StreamProblem::Kind::TruncatedTail) {
      c.what = "file ends " + std::to_string(avail) + " bytes into a record (" + c.what + ")";
    }
    return c;
  }

  bool plausible_time(std::uint64_t timestamp_us) const {
    if (!last_good_timestamp_us) return true;
    const double d_s =
        std::abs(static_cast<double>(timestamp_us) - static_cast<double>(*last_good_timestamp_us)) * 1e-6;
    return d_s <= options.resync_time_window_s;
  }

  void count_failure(StreamProblem::Kind kind) {
    switch (kind) {
      case StreamProblem::Kind::Crc:
        stats.crc_failures++;
        break;
      case StreamProblem::Kind::Length:
        stats.length_failures++;
        break;
      case StreamProblem::Kind::IncompatFlags:
        stats.incompat_failures++;
        break;
      case StreamProblem::Kind::UnknownId:
        stats.unknown_id_rejects++;
        break;
      case StreamProblem::Kind::Garbage:
        stats.bad_frame_start++;
        break;
      case StreamProblem::Kind::TruncatedTail:
        stats.truncated++;
        break;
    }
  }

  // After a failed record at file offset `failed_at`: finds the next record start after it and
  // returns one IoError for the bytes in between.
  IoError resync(std::uint64_t failed_at, const detail::FrameCheck& failure) {
    win_pos = static_cast<std::size_t>(failed_at - win_offset) + 1;
    for (;;) {
      const std::size_t avail = ensure(kLookahead);
      if (avail < kTlogTimestampSize + 1) {
        win_pos += avail;
        done = true;
        break;
      }
      // Jump to the next position whose byte at +8 is a magic byte.
      const std::uint8_t* from = win.data() + win_pos + kTlogTimestampSize;
      const std::uint8_t* end = win.data() + win.size();
      const std::uint8_t* magic = std::find_if(from, end, [](std::uint8_t b) { return is_magic(b); });
      if (magic == end) {
        win_pos += static_cast<std::size_t>(end - from);  // keep the last 8 bytes: they may be a timestamp
        if (source_exhausted()) {
          win_pos = win.size();
          done = true;
          break;
        }
        continue;
      }
      win_pos = static_cast<std::size_t>(magic - win.data()) - kTlogTimestampSize;
      const std::size_t here = ensure(kLookahead);
      if (plausible_time(read_tlog_timestamp(win.data() + win_pos)) &&
          check_here(here).outcome == detail::FrameCheck::Outcome::Frame) {
        break;
      }
      ++win_pos;
    }
    const std::uint64_t skipped = offset() - failed_at;
    stats.bytes_skipped += skipped;
    stats.problems++;
    std::string what =
        failure.what + "; " + std::to_string(skipped) + " bytes skipped " +
        (done ? std::string("to the end of the file") : "to the next record at " + hex_offset(offset()));
    return IoError{file, failed_at, stats.records, field_of(failure.kind), std::move(what)};
  }

  std::optional<Result<TlogRecord>> next() {
    if (held) return std::exchange(held, std::nullopt);
    if (done) return std::nullopt;
    const std::size_t avail = ensure(kLookahead);
    if (avail == 0) {
      done = true;
      return std::nullopt;
    }
    const std::uint64_t start = offset();
    const detail::FrameCheck check = check_here(avail);
    if (check.outcome != detail::FrameCheck::Outcome::Frame) {
      detail::FrameCheck failure = check;
      if (failure.outcome ==
          detail::FrameCheck::Outcome::NeedMore) {  // cannot happen: kLookahead covers a record
        failure.kind = StreamProblem::Kind::TruncatedTail;
        failure.what = "record undecidable";
      }
      count_failure(failure.kind);
      return tl::unexpected(resync(start, failure));
    }
    TlogRecord record;
    record.timestamp_us = read_tlog_timestamp(win.data() + win_pos);
    record.t_s = static_cast<double>(record.timestamp_us) * 1e-6;
    record.record = stats.records;
    record.file_offset = start;
    record.frame = check.frame;
    record.frame.offset = start + kTlogTimestampSize;
    record.message = decode(record.frame);
    win_pos += kTlogTimestampSize + record.frame.size();

    stats.records++;
    stats.record_bytes += kTlogTimestampSize + record.frame.size();
    stats.frames_by_id[record.frame.msgid]++;
    (record.frame.version == Version::V1 ? stats.frames_v1 : stats.frames_v2)++;
    if (record.frame.is_signed()) stats.signed_frames++;
    if (record.frame.crc_checked) {
      stats.seq_lost += detail::count_seq_loss(last_seq, record.frame);
    } else {
      stats.unknown_id_frames++;
    }
    std::optional<IoError> back;
    if (stats.last_timestamp_us && record.timestamp_us < *stats.last_timestamp_us) {
      stats.time_backwards++;
      stats.problems++;
      back = time_goes_back(record, *stats.last_timestamp_us);
    }
    if (!stats.first_timestamp_us) stats.first_timestamp_us = record.timestamp_us;
    stats.last_timestamp_us = record.timestamp_us;
    last_good_timestamp_us = record.timestamp_us;
    if (!back) return record;
    held = std::move(record);  // delivered after its problem: the data are intact, the clock is not
    return tl::unexpected(*back);
  }

  IoError time_goes_back(const TlogRecord& record, std::uint64_t before_us) const {
    char text[96];
    std::snprintf(text, sizeof text, "goes back %.3f s (a clock step, or logs joined)",
                  static_cast<double>(before_us - record.timestamp_us) * 1e-6);
    return IoError{file, record.file_offset, record.record, "tlog.record.timestamp", text};
  }
};

TlogReader::TlogReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TlogReader::~TlogReader() = default;

bool TlogReader::recognises(std::span<const std::uint8_t> head) {
  if (head.size() < kTlogTimestampSize + 1 || !is_magic(head[kTlogTimestampSize])) return false;
  const detail::CrcLookup lookup({});
  const auto c =
      detail::check_frame(head.subspan(kTlogTimestampSize), false, lookup, kTlogTimestampSize, true);
  return c.outcome != detail::FrameCheck::Outcome::Failed;
}

namespace {
Result<void> check_options(const std::filesystem::path& file, const TlogReaderOptions& options) {
  const auto problems = validate(options);
  if (problems.empty()) return {};
  std::string what;
  for (const auto& p : problems) what += (what.empty() ? "" : "; ") + p;
  return tl::unexpected(file_error(file, "options", what));
}
}  // namespace

Result<std::unique_ptr<TlogReader>> TlogReader::open(const std::filesystem::path& file,
                                                     const TlogReaderOptions& options) {
  if (auto ok = check_options(file, options); !ok) return tl::unexpected(ok.error());
  auto impl = std::make_unique<Impl>();
  impl->file = file;
  impl->options = options;
  detail::sort_by_msgid(impl->options.additional_crc_extras);
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return tl::unexpected(file_error(file, "file", ec.message()));
  impl->in.open(file, std::ios::binary);
  if (!impl->in) return tl::unexpected(file_error(file, "file", "cannot open for reading"));
  impl->stats.file_size = size;
  impl->win.reserve(impl->options.chunk_size + kLookahead);
  return std::unique_ptr<TlogReader>(new TlogReader(std::move(impl)));
}

Result<std::unique_ptr<TlogReader>> TlogReader::open_memory(std::span<const std::uint8_t> bytes,
                                                            const std::filesystem::path& name,
                                                            const TlogReaderOptions& options) {
  if (auto ok = check_options(name, options); !ok) return tl::unexpected(ok.error());
  auto impl = std::make_unique<Impl>();
  impl->file = name;
  impl->options = options;
  detail::sort_by_msgid(impl->options.additional_crc_extras);
  impl->memory = bytes;
  impl->from_memory = true;
  impl->stats.file_size = bytes.size();
  impl->win.reserve(impl->options.chunk_size + kLookahead);
  return std::unique_ptr<TlogReader>(new TlogReader(std::move(impl)));
}

std::optional<Result<TlogRecord>> TlogReader::next() { return impl_->next(); }
const TlogReaderStats& TlogReader::stats() const { return impl_->stats; }

}  // namespace pipescan::io::mavlink
