#include "pipescan/io/pingviewer/log_reader.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>

#include "pipescan/io/ping_protocol/stream_parser.h"
#include "qdatastream.h"

namespace pipescan::io::pingviewer {
namespace {

using detail::read_u32_be;

// A record time is "hh:mm:ss.zzz": 12 UTF-16 code units, 24 bytes. Accept a little more or less so
// that a differently formatted writer is still read, but nothing that is clearly not a time.
constexpr std::uint32_t kMinTimeBytes = 2;
constexpr std::uint32_t kMaxTimeBytes = 64;
constexpr std::size_t kMaxHeaderString = 4096;  // bytes; real header strings are < 100
// How far past a damaged header the first record is looked for: real headers are < 400 bytes.
constexpr std::uint64_t kHeaderSearchBytes = 4 * kMaxHeaderString;

bool is_time_char(char32_t c) { return c == U':' || c == U'.' || detail::unicode_digit_value(c).has_value(); }

// The UTF-16BE time string of a record (at most kMaxTimeBytes), or nullopt if these bytes cannot be
// one. Decoded into a fixed buffer: every record has one, so no heap. A surrogate is never a time
// character (every digit block accepted lies in the BMP), so it ends the decoding as "not a time".
struct TimeText {
  std::array<char32_t, kMaxTimeBytes / 2> units{};
  std::size_t size = 0;
  std::u32string_view view() const { return {units.data(), size}; }
};

std::optional<TimeText> time_text(std::span<const std::uint8_t> bytes) {
  TimeText text;
  if (bytes.size() < 2 || bytes.size() > kMaxTimeBytes) return std::nullopt;
  for (std::size_t i = 0; i + 1 < bytes.size(); i += 2) {
    const auto unit = static_cast<char32_t>((bytes[i] << 8) | bytes[i + 1]);
    if ((unit >= 0xD800 && unit < 0xE000) || !is_time_char(unit)) return std::nullopt;
    text.units[text.size++] = unit;
  }
  return text;
}

bool plausible_time_length(std::uint32_t length) {
  return length % 2 == 0 && length >= kMinTimeBytes && length <= kMaxTimeBytes;
}

}  // namespace

struct LogReader::Impl {
  std::filesystem::path file;
  LogReaderOptions options;
  std::ifstream in;
  std::span<const std::uint8_t> memory;
  bool from_memory = false;
  std::uint64_t source_pos = 0;  // next byte to take from the source

  std::vector<std::uint8_t> win;  // a window of the file
  std::size_t win_pos = 0;        // first unconsumed byte of win
  std::uint64_t win_offset = 0;   // file offset of win[0]

  LogHeader header;
  LogReaderStats stats;
  ping::StreamParser parser;
  bool parser_finished = false;
  bool header_done = false;        // past the header: errors name a record
  std::optional<IoError> pending;  // a damaged header, reported by the first next()

  enum class State { RecordStart, Data, Done };
  State state = State::RecordStart;
  std::uint64_t data_remaining = 0;
  std::size_t record_index = 0;
  double record_t_s = 0.0;
  std::optional<double> raw_t_s, raw_before_s;  // the last two records' times as written
  double reset_offset_s = 0.0;                  // added to written times after clock resets

  // A record time earlier than the last one is damage. If it is not earlier than the one before the
  // last, that last time was out of line (a damaged time string): nothing else changes. Otherwise
  // the clock was reset (logs joined): the times after it continue from the last one, so that the
  // log's time never goes back.
  std::optional<IoError> unwrap_time(std::uint64_t at, double written_s) {
    std::optional<IoError> problem;
    char text[192];
    if (raw_t_s && written_s < *raw_t_s && raw_before_s && written_s >= *raw_before_s) {
      std::snprintf(text, sizeof text,
                    "time goes back from %.3f s to %.3f s: the %.3f s before it was out of line", *raw_t_s,
                    written_s, *raw_t_s);
      problem = error(at, "pingviewer.record.time", text);
    } else if (raw_t_s && written_s < *raw_t_s) {
      stats.time_resets++;
      reset_offset_s += *raw_t_s - written_s;
      std::snprintf(
          text, sizeof text,
          "time goes back from %.3f s to %.3f s (a clock reset, or logs joined); continued from %.3f s",
          *raw_t_s, written_s, written_s + reset_offset_s);
      problem = error(at, "pingviewer.record.time", text);
    }
    raw_before_s = raw_t_s;
    raw_t_s = written_s;
    record_t_s = written_s + reset_offset_s;
    return problem;
  }

  struct RecordSpan {
    std::uint64_t stream_start = 0, stream_end = 0, file_data_offset = 0;
    std::uint64_t file_record_offset = 0;  // the record's first byte (its time string's length)
    std::size_t index = 0;
    double t_s = 0.0;
  };
  std::deque<RecordSpan> spans;  // records whose bytes the parser may still name

  std::uint64_t offset() const { return win_offset + win_pos; }

  // Back to the first byte of the source, the window empty (the header may have slid it).
  void rewind() {
    win.clear();
    win_pos = 0;
    win_offset = 0;
    source_pos = 0;
    if (!from_memory) {
      in.clear();
      in.seekg(0);
    }
  }

  // Makes at least n unconsumed bytes available if the file has them; returns how many are.
  std::size_t ensure(std::size_t n) {
    std::size_t avail = win.size() - win_pos;
    if (avail >= n) return avail;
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
      if (got > 0) std::memcpy(win.data() + old, memory.data() + source_pos, got);  // data() may be null
    } else {
      in.read(reinterpret_cast<char*>(win.data() + old), static_cast<std::streamsize>(want));
      got = static_cast<std::size_t>(in.gcount());
    }
    source_pos += got;
    win.resize(old + got);
    return win.size() - win_pos;
  }

  IoError error(std::uint64_t at, std::string field, std::string what) const {
    return IoError{file, at, header_done ? std::optional<std::size_t>(record_index) : std::nullopt,
                   std::move(field), std::move(what)};
  }

  const RecordSpan* span_of(std::uint64_t stream_offset) const {
    for (auto it = spans.rbegin(); it != spans.rend(); ++it) {
      if (it->stream_start <= stream_offset) return &*it;
    }
    return spans.empty() ? nullptr : &spans.front();
  }
  std::uint64_t file_offset_of(std::uint64_t stream_offset) const {
    const RecordSpan* s = span_of(stream_offset);
    return s ? s->file_data_offset + (stream_offset - s->stream_start) : offset();
  }

  // The v1 header, or none (a headerless log opens with a record). A damaged header is not the end of
  // the log: the records after it are found by scanning, as after damage inside the file.
  Result<void> read_header() {
    stats.file_size = from_memory ? memory.size() : stats.file_size;
    const std::size_t avail = ensure(4);
    if (avail == 0) return tl::unexpected(error(0, "pingviewer.header", "empty file"));
    const std::string magic16 = detail::utf8_to_utf16be(kMagic);
    const std::size_t magic_bytes = 4 + magic16.size();
    ensure(magic_bytes);
    const std::uint8_t* p = win.data() + win_pos;
    const std::size_t have = win.size() - win_pos;
    if (have >= 4 && read_u32_be(p) == magic16.size()) {
      if (have < magic_bytes || std::memcmp(p + 4, magic16.data(), magic16.size()) != 0)
        return recover_header(error(4, "pingviewer.header.magic", "not \"PingViewer sensor log file\""));
      win_pos += magic_bytes;
      auto fields = read_v1_fields();
      if (fields) {
        stats.header_bytes = offset();
        return {};
      }
      return recover_header(fields.error());
    }
    if (recognises({p, have})) {
      header = LogHeader{};
      header.present = false;
      header.sensor_type = SensorType::Unknown;
      return {};
    }
    char first[64];
    std::snprintf(first, sizeof first, "%02x %02x %02x %02x", p[0], have > 1 ? p[1] : 0, have > 2 ? p[2] : 0,
                  have > 3 ? p[3] : 0);
    return recover_header(error(0, "pingviewer.header",
                                std::string("not a Ping Viewer log: starts ") + first +
                                    ", neither the header string nor a record time"));
  }

  // After a damaged header: the first plausible record within kHeaderSearchBytes, read as a headerless
  // log; none there and the file is not a Ping Viewer log (the error stands).
  Result<void> recover_header(const IoError& damage) {
    header = LogHeader{};
    header.present = false;
    header.sensor_type = SensorType::Unknown;
    rewind();
    ensure(kHeaderSearchBytes);
    std::optional<IoError> found;
    if (!resync(0, found, "damaged header", kHeaderSearchBytes)) {
      win_pos = 0;
      return tl::unexpected(damage);
    }
    pending = damage;
    pending->what += "; " + found->what.substr(found->what.find("skipped"));
    return {};
  }
  Result<std::uint32_t> read_u32(const char* field) {
    if (ensure(4) < 4) return tl::unexpected(error(offset(), field, "file ends inside the header"));
    const std::uint32_t v = read_u32_be(win.data() + win_pos);
    win_pos += 4;
    return v;
  }

  Result<std::string> read_string(const char* field) {
    auto length = read_u32(field);
    if (!length) return tl::unexpected(length.error());
    if (*length == detail::kNullLength) return std::string();
    if (*length > kMaxHeaderString || *length % 2 != 0) {
      return tl::unexpected(
          error(offset() - 4, field, "string length " + std::to_string(*length) + " is not plausible"));
    }
    if (ensure(*length) < *length)
      return tl::unexpected(error(offset(), field, "file ends inside the header"));
    std::string text = detail::utf16be_to_utf8({win.data() + win_pos, *length});
    win_pos += *length;
    return text;
  }

  Result<void> read_v1_fields() {
    header = LogHeader{};
    const std::uint64_t version_at = offset();
    auto version = read_u32("pingviewer.header.version");
    if (!version) return tl::unexpected(version.error());
    if (*version != kVersion) {
      return tl::unexpected(error(version_at, "pingviewer.header.version",
                                  "= " + std::to_string(*version) + ", this reader knows version 1"));
    }
    header.version = *version;
    std::string* strings[] = {&header.build_hash, &header.build_date, &header.tag, &header.os_name,
                              &header.os_version};
    const char* names[] = {"pingviewer.header.build_hash", "pingviewer.header.build_date",
                           "pingviewer.header.tag", "pingviewer.header.os_name",
                           "pingviewer.header.os_version"};
    for (int i = 0; i < 5; ++i) {
      auto s = read_string(names[i]);
      if (!s) return tl::unexpected(s.error());
      *strings[i] = std::move(*s);
    }
    auto family = read_u32("pingviewer.header.sensor_family");
    if (!family) return tl::unexpected(family.error());
    auto type = read_u32("pingviewer.header.sensor_type");
    if (!type) return tl::unexpected(type.error());
    header.sensor_family = static_cast<std::int32_t>(*family);
    header.sensor_type = *type <= 3 ? static_cast<SensorType>(*type) : SensorType::Unknown;
    header.size_bytes = offset();
    return {};
  }

  // Looks for the next plausible record start after a damaged one, within `limit` bytes; returns false
  // at the end (or the limit). The bytes passed over are counted as unread.
  bool resync(std::uint64_t damaged_at, std::optional<IoError>& problem, const std::string& why,
              std::uint64_t limit = UINT64_MAX) {
    const std::uint64_t from = damaged_at;
    win_pos = static_cast<std::size_t>(damaged_at - win_offset) + 1;
    for (; offset() - from < limit;) {
      const std::size_t avail = ensure(4 + kMaxTimeBytes + 4);
      if (avail < 8) break;
      const std::uint8_t* p = win.data() + win_pos;
      const std::uint32_t length = read_u32_be(p);
      if (plausible_time_length(length) && avail >= 4 + length + 4 && time_text({p + 4, length}) &&
          detail::parse_elapsed(time_text({p + 4, length})->view())) {
        const std::uint32_t data = read_u32_be(p + 4 + length);
        if (data <= options.max_record_size && data <= remaining_after(offset() + 8 + length)) {
          problem = error(from, "pingviewer.record",
                          why + "; skipped " + std::to_string(offset() - from) +
                              " bytes to the next record at " + std::to_string(offset()));
          stats.unread_bytes += offset() - from;
          return true;
        }
      }
      ++win_pos;
    }
    problem = error(
        from, "pingviewer.record",
        why + "; no further record found in the " + std::to_string(remaining_after(from)) + " bytes left");
    if (limit != UINT64_MAX) return false;  // the caller decides what the bytes are
    stats.unread_bytes += remaining_after(from);
    win_pos = win.size();
    return false;
  }

  std::uint64_t remaining_after(std::uint64_t at) const {
    return at >= stats.file_size ? 0 : stats.file_size - at;
  }

  // One step through the file: a record's header, or a piece of its data into the parser.
  std::optional<IoError> advance() {
    if (state == State::Data) {
      const std::size_t avail = ensure(1);
      if (avail == 0) {
        state = State::Done;
        return error(offset(), "pingviewer.record.data",
                     "file ends " + std::to_string(data_remaining) + " bytes before the end of the record");
      }
      const std::size_t n = static_cast<std::size_t>(std::min<std::uint64_t>(avail, data_remaining));
      parser.feed({win.data() + win_pos, n});
      win_pos += n;
      data_remaining -= n;
      stats.stream_bytes += n;
      if (data_remaining == 0) state = State::RecordStart;
      return std::nullopt;
    }
    const std::uint64_t start = offset();
    const std::size_t avail = ensure(4);
    if (avail == 0) {
      state = State::Done;
      return std::nullopt;
    }
    if (avail < 4) {
      state = State::Done;
      win_pos = win.size();
      stats.unread_bytes += avail;
      return error(start, "pingviewer.record.time",
                   "file ends " + std::to_string(avail) + " bytes into a record");
    }
    const std::uint32_t length = read_u32_be(win.data() + win_pos);
    std::optional<IoError> problem;
    // Ping Viewer never writes an empty time (it ends replay at one), and after a misaligned record
    // length an empty time is what a run of 00 or FF sample bytes looks like: taking it as a record
    // would swallow whatever its "data length" claims. It is damage: resynchronise.
    if (length == 0 || length == detail::kNullLength) {
      if (!resync(start, problem, "empty time string is not a record")) state = State::Done;
      return problem;
    }
    if (!plausible_time_length(length)) {
      if (!resync(start, problem, "time length " + std::to_string(length) + " is not a record time")) {
        state = State::Done;
      }
      return problem;
    }
    const std::uint32_t time_bytes = length;
    const std::size_t have = ensure(4 + time_bytes + 4);
    if (have < 4 + time_bytes + 4) {
      state = State::Done;
      win_pos = win.size();
      stats.unread_bytes += have;
      return error(start, "pingviewer.record",
                   "truncated record: file ends " + std::to_string(have) + " bytes into the record's header");
    }
    const std::uint8_t* p = win.data() + win_pos;
    {
      const auto text = time_text({p + 4, time_bytes});
      const auto t = text ? detail::parse_elapsed(text->view()) : std::nullopt;
      if (!text) {
        if (!resync(start, problem, "record time holds characters that are not a time")) state = State::Done;
        return problem;
      }
      if (t) {
        problem = unwrap_time(start + 4, *t);
      } else {
        problem = error(start + 4, "pingviewer.record.time", "not hh:mm:ss.zzz; keeping the previous time");
      }
    }
    std::uint32_t data_length = read_u32_be(p + 4 + time_bytes);
    if (data_length == detail::kNullLength) data_length = 0;
    const std::uint64_t data_at = start + 8 + time_bytes;
    if (data_length > options.max_record_size) {
      if (!resync(start, problem,
                  "data length " + std::to_string(data_length) + " exceeds " +
                      std::to_string(options.max_record_size))) {
        state = State::Done;
      }
      return problem;
    }
    win_pos += 8 + time_bytes;
    stats.framing_bytes += 8 + time_bytes;
    const std::uint64_t left = remaining_after(data_at);
    spans.push_back(
        {parser.stream_end(), parser.stream_end() + data_length, data_at, start, record_index, record_t_s});
    if (!stats.first_t_s) stats.first_t_s = record_t_s;
    stats.last_t_s = std::max(stats.last_t_s.value_or(record_t_s), record_t_s);
    stats.records++;
    const std::size_t this_record = record_index;
    record_index++;
    data_remaining = data_length;
    state = data_remaining > 0 ? State::Data : State::RecordStart;
    if (data_length > left) {
      data_remaining = left;
      state = left > 0 ? State::Data : State::Done;
      const std::string earlier = problem ? "; also " + problem->what : std::string();  // a time reset
      problem = error(start, "pingviewer.record.data",
                      "truncated record: " + std::to_string(data_length) + " bytes claimed, " +
                          std::to_string(left) + " left in the file" + earlier);
      problem->record = this_record;
      if (left == 0) state = State::Done;
    }
    return problem;
  }

  Result<LogMessage> convert_frame(const ping::FrameView& frame) {
    stats.frames_by_id[frame.message_id]++;
    const RecordSpan* last = span_of(frame.offset + frame.size() - 1);
    LogMessage message;
    message.frame = frame;
    message.file_offset = file_offset_of(frame.offset);
    const RecordSpan* first = span_of(frame.offset);
    message.record_offset = first ? first->file_record_offset : message.file_offset;
    message.record = last ? last->index : 0;
    message.t_s = last ? last->t_s : 0.0;
    auto decoded = ping::decode(frame);
    if (!decoded) {
      stats.decode_failures++;
      stats.problems++;
      IoError e = decoded.error();
      e.file = file;
      // e.offset is a stream offset; map it on its own, since a frame may span records.
      e.offset = file_offset_of(e.offset);
      e.record = message.record;
      return tl::unexpected(e);
    }
    message.message = *decoded;
    return message;
  }

  IoError convert_problem(const ping::StreamProblem& problem) {
    stats.problems++;
    if (problem.kind == ping::StreamProblem::Kind::Checksum) stats.checksum_failures++;
    stats.bytes_skipped += problem.length;
    const RecordSpan* s = span_of(problem.offset);
    static constexpr const char* kFields[] = {"ping.frame.checksum", "ping.frame.payload_length",
                                              "ping.stream", "ping.frame"};
    return IoError{file, file_offset_of(problem.offset),
                   s ? std::optional<std::size_t>(s->index) : std::nullopt,
                   kFields[static_cast<int>(problem.kind)], problem.what};
  }

  std::optional<Result<LogMessage>> next() {
    if (pending) {
      stats.problems++;
      IoError damage = std::move(*pending);
      pending.reset();
      return tl::unexpected(std::move(damage));
    }
    for (;;) {
      const std::uint64_t oldest = parser.oldest_pending_offset();
      while (spans.size() > 1 && spans[1].stream_start <= oldest) spans.pop_front();
      if (auto event = parser.next()) {
        if (event->frame) return convert_frame(*event->frame);
        return tl::unexpected(convert_problem(*event->problem));
      }
      if (state == State::Done) {
        if (!parser_finished) {
          parser.finish();
          parser_finished = true;
          continue;
        }
        return std::nullopt;
      }
      if (auto problem = advance()) {
        stats.problems++;
        return tl::unexpected(*problem);
      }
    }
  }
};

LogReader::LogReader(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LogReader::~LogReader() = default;

bool LogReader::recognises(std::span<const std::uint8_t> head) {
  if (head.size() < 4) return false;
  const std::string magic16 = detail::utf8_to_utf16be(kMagic);
  const std::uint32_t length = read_u32_be(head.data());
  if (length == magic16.size() && head.size() >= 4 + magic16.size()) {
    return std::memcmp(head.data() + 4, magic16.data(), magic16.size()) == 0;
  }
  // Headerless: the file opens with a record time.
  if (!plausible_time_length(length) || head.size() < 4 + length) return false;
  const auto text = time_text(head.subspan(4, length));
  return text && detail::parse_elapsed(text->view()).has_value();
}

Result<std::unique_ptr<LogReader>> LogReader::open(const std::filesystem::path& file,
                                                   const LogReaderOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->file = file;
  impl->options = options;
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) return tl::unexpected(file_error(file, "file", ec.message()));
  impl->in.open(file, std::ios::binary);
  if (!impl->in) return tl::unexpected(file_error(file, "file", "cannot open for reading"));
  impl->stats.file_size = size;
  if (auto ok = impl->read_header(); !ok) return tl::unexpected(ok.error());
  impl->header_done = true;
  return std::unique_ptr<LogReader>(new LogReader(std::move(impl)));
}

Result<std::unique_ptr<LogReader>> LogReader::open_memory(std::span<const std::uint8_t> bytes,
                                                          const std::filesystem::path& name,
                                                          const LogReaderOptions& options) {
  auto impl = std::make_unique<Impl>();
  impl->file = name;
  impl->options = options;
  impl->memory = bytes;
  impl->from_memory = true;
  impl->stats.file_size = bytes.size();
  if (auto ok = impl->read_header(); !ok) return tl::unexpected(ok.error());
  impl->header_done = true;
  return std::unique_ptr<LogReader>(new LogReader(std::move(impl)));
}

const LogHeader& LogReader::header() const { return impl_->header; }
std::optional<Result<LogMessage>> LogReader::next() { return impl_->next(); }
const LogReaderStats& LogReader::stats() const { return impl_->stats; }

}  // namespace pipescan::io::pingviewer
