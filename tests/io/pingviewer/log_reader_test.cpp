// The Ping Viewer .bin reader: writer round trip, frames spanning records, headerless files, locale
// digits, and the reader conformance cases of STYLE.md "Format readers" (empty, wrong magic, wrong
// version, not a log, truncation at every offset, flipped bytes, absurd lengths, bounded memory).
// Layouts follow shared/research/ping-formats.md §5-6.
#include "pipescan/io/pingviewer/log_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <new>
#include <random>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/frame.h"
#include "pipescan/io/pingviewer/log_header.h"
#include "pipescan/io/pingviewer/log_writer.h"

// Allocation accounting for the memory-bound test (not under ASan, which owns operator new).
#if !defined(__SANITIZE_ADDRESS__)
#define PIPESCAN_TRACK_ALLOCATIONS 1
namespace {
std::atomic<bool> g_tracking{false};
std::atomic<long long> g_live{0};
std::atomic<long long> g_peak{0};
constexpr std::size_t kPrefix = 16;  // keeps max_align_t alignment
void* tracked_alloc(std::size_t n) {
  void* base = std::malloc(n + kPrefix);
  if (!base) throw std::bad_alloc();
  *static_cast<std::size_t*>(base) = n;
  if (g_tracking.load(std::memory_order_relaxed)) {
    const long long live = g_live += static_cast<long long>(n);
    long long peak = g_peak.load();
    while (live > peak && !g_peak.compare_exchange_weak(peak, live)) {
    }
  }
  return static_cast<char*>(base) + kPrefix;
}
void tracked_free(void* p) noexcept {
  if (!p) return;
  char* base = static_cast<char*>(p) - kPrefix;
  if (g_tracking.load(std::memory_order_relaxed))
    g_live -= static_cast<long long>(*reinterpret_cast<std::size_t*>(base));
  std::free(base);
}
}  // namespace
void* operator new(std::size_t n) { return tracked_alloc(n); }
void* operator new[](std::size_t n) { return tracked_alloc(n); }
void* operator new(std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return tracked_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void* operator new[](std::size_t n, const std::nothrow_t&) noexcept {
  try {
    return tracked_alloc(n);
  } catch (...) {
    return nullptr;
  }
}
void operator delete(void* p) noexcept { tracked_free(p); }
void operator delete[](void* p) noexcept { tracked_free(p); }
void operator delete(void* p, std::size_t) noexcept { tracked_free(p); }
void operator delete[](void* p, std::size_t) noexcept { tracked_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { tracked_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { tracked_free(p); }
#endif

namespace pipescan::io::pingviewer {
namespace {

using Bytes = std::vector<std::uint8_t>;

LogHeader test_header() {
  LogHeader h;
  h.build_hash = "6ec938b";
  h.build_date = "2020-02-25T19:01:23-05:00";
  h.tag = "v2.1.0";
  h.os_name = "Windows 7 SP 1 (6.1)";
  h.os_version = "7sp1";
  h.sensor_family = 1;
  h.sensor_type = SensorType::Ping360;
  return h;
}

// A log built byte by byte, with the layout the reader must report.
struct BuiltLog {
  Bytes bytes;
  std::uint64_t header_size = 0;
  struct Record {
    std::uint64_t start = 0, data_at = 0, data_size = 0, stream_start = 0;
    double t_s = 0.0;
  };
  std::vector<Record> records;
  Bytes stream;

  void add_record(const std::string& time_utf8, double t_s, const Bytes& data) {
    Record r;
    r.start = bytes.size();
    append_qstring(bytes, time_utf8);
    append_qbytearray(bytes, data);
    r.data_at = bytes.size() - data.size();
    r.data_size = data.size();
    r.stream_start = stream.size();
    r.t_s = t_s;
    records.push_back(r);
    stream.insert(stream.end(), data.begin(), data.end());
  }
  void add_record(double t_s, const Bytes& data) { add_record(format_elapsed(t_s), t_s, data); }
  // The record whose data holds stream byte s.
  std::size_t record_of(std::uint64_t s) const {
    for (std::size_t i = records.size(); i-- > 0;) {
      if (records[i].data_size > 0 && records[i].stream_start <= s) return i;
    }
    return 0;
  }
  std::uint64_t file_offset_of(std::uint64_t s) const {
    const Record& r = records[record_of(s)];
    return r.data_at + (s - r.stream_start);
  }
};

BuiltLog with_header(const LogHeader& h = test_header()) {
  BuiltLog log;
  append_header(log.bytes, h);
  log.header_size = log.bytes.size();
  return log;
}

struct Expected {
  std::uint16_t id = 0;
  Bytes payload;
  std::uint64_t stream_offset = 0, file_offset = 0, file_end = 0;  // file_end: one past the last byte
  std::size_t record = 0;
  double t_s = 0.0;
};

// Frames laid into a stream, with where the reader must say they are once the stream is recorded.
struct Frames {
  Bytes stream;
  std::vector<Expected> frames;
  void add(std::uint16_t id, const Bytes& payload) {
    frames.push_back({id, payload, stream.size(), 0, 0, 0, 0.0});
    ping::append_frame(stream, id, payload, 2);
  }
  void locate(const BuiltLog& log) {
    for (auto& f : frames) {
      const std::uint64_t last = f.stream_offset + f.payload.size() + ping::kFrameOverhead - 1;
      f.file_offset = log.file_offset_of(f.stream_offset);
      f.file_end = log.file_offset_of(last) + 1;
      f.record = log.record_of(last);
      f.t_s = log.records[f.record].t_s;
    }
  }
};

Frames random_frames(std::mt19937& rng, int n) {
  Frames f;
  for (int i = 0; i < n; ++i) {
    const std::uint16_t id = std::array<std::uint16_t, 4>{4, 2300, 3, 1211}[rng() % 4];
    Bytes payload;
    if (id == 4) {
      payload = {2, 67, 3, 1, 1, 0};
    } else if (id == 2300) {
      const std::uint16_t n_samples = static_cast<std::uint16_t>(rng() % 200);
      payload = {1,
                 0,
                 static_cast<std::uint8_t>(i),
                 0,
                 11,
                 0,
                 88,
                 0,
                 0xee,
                 0x02,
                 static_cast<std::uint8_t>(n_samples),
                 static_cast<std::uint8_t>(n_samples >> 8),
                 static_cast<std::uint8_t>(n_samples),
                 static_cast<std::uint8_t>(n_samples >> 8)};
      for (int k = 0; k < n_samples; ++k) payload.push_back(static_cast<std::uint8_t>(rng()));
    } else if (id == 3) {
      payload = {'B', 'R', 'x', static_cast<std::uint8_t>('a' + i % 26)};
    } else {
      payload = {static_cast<std::uint8_t>(i), 0, 0, 0, 50};
    }
    f.add(id, payload);
  }
  return f;
}

// Records cut from a stream at random points (several frames per record, frames split across
// records, empty records), at increasing times with ms.
BuiltLog record_randomly(std::mt19937& rng, const Bytes& stream, BuiltLog log) {
  std::size_t pos = 0;
  double t = 0.0;
  while (pos < stream.size()) {
    const std::size_t n = std::min<std::size_t>(stream.size() - pos, rng() % 5 == 0 ? 0 : 1 + rng() % 400);
    log.add_record(t, Bytes(stream.begin() + static_cast<std::ptrdiff_t>(pos),
                            stream.begin() + static_cast<std::ptrdiff_t>(pos + n)));
    pos += n;
    t += (rng() % 100000) / 1000.0;
  }
  return log;
}

struct Read {
  std::vector<LogMessage> messages;  // frames copied into payloads below
  std::vector<Bytes> payloads;
  std::vector<IoError> errors;
  bool finished = false;
};

Read drain(LogReader& reader, std::size_t max_steps = 1'000'000) {
  Read r;
  for (std::size_t i = 0; i < max_steps; ++i) {
    auto item = reader.next();
    if (!item) {
      r.finished = true;
      return r;
    }
    if (*item) {
      r.payloads.emplace_back((*item)->frame.payload.begin(), (*item)->frame.payload.end());
      r.messages.push_back(**item);
    } else {
      r.errors.push_back(item->error());
    }
  }
  return r;
}

Read read_memory(const Bytes& bytes, LogReaderOptions options = {}) {
  auto reader = LogReader::open_memory(bytes, "test.bin", options);
  EXPECT_TRUE(reader.has_value()) << (reader ? "" : to_string(reader.error()));
  if (!reader) return {};
  Read r = drain(**reader);
  EXPECT_TRUE(r.finished) << "the reader did not reach the end";
  return r;
}

void expect_frames(const Read& r, const std::vector<Expected>& expected) {
  ASSERT_EQ(r.messages.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    SCOPED_TRACE("frame " + std::to_string(i));
    EXPECT_EQ(r.messages[i].frame.message_id, expected[i].id);
    EXPECT_EQ(r.payloads[i], expected[i].payload);
    EXPECT_EQ(r.messages[i].file_offset, expected[i].file_offset);
    EXPECT_EQ(r.messages[i].record, expected[i].record);
    EXPECT_NEAR(r.messages[i].t_s, expected[i].t_s, 1e-9);
  }
}

// A per-process scratch folder, removed when the test program ends.
struct ScratchDir {
  std::filesystem::path path =
      std::filesystem::temp_directory_path() / ("pipescan_log_reader_test_" + std::to_string(::getpid()));
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

std::filesystem::path temp_path(const std::string& name) {
  static ScratchDir dir;
  std::filesystem::create_directories(dir.path);
  return dir.path / name;
}

TEST(FormatElapsed, WritesHoursMinutesSecondsAndTruncatedMilliseconds) {
  EXPECT_EQ(format_elapsed(0.0), "00:00:00.000");
  EXPECT_EQ(format_elapsed(0.5), "00:00:00.500");
  EXPECT_EQ(format_elapsed(1.2345), "00:00:01.234");
  EXPECT_EQ(format_elapsed(61.007), "00:01:01.007");
  EXPECT_EQ(format_elapsed(3661.999), "01:01:01.999");
  EXPECT_EQ(format_elapsed(86399.999), "23:59:59.999");
}

TEST(QDataStreamEncoding, QStringIsUtf16BigEndianWithAByteLength) {
  Bytes out;
  append_qstring(out, "Pi");
  EXPECT_EQ(out, (Bytes{0, 0, 0, 4, 0x00, 'P', 0x00, 'i'}));
  out.clear();
  append_qstring(out, "\xdb\xb0");  // U+06F0 EXTENDED ARABIC-INDIC DIGIT ZERO
  EXPECT_EQ(out, (Bytes{0, 0, 0, 2, 0x06, 0xF0}));
  out.clear();
  append_qbytearray(out, Bytes{9, 8});
  EXPECT_EQ(out, (Bytes{0, 0, 0, 2, 9, 8}));
  out.clear();
  append_header(out, test_header());
  EXPECT_EQ(Bytes(out.begin(), out.begin() + 12), (Bytes{0, 0, 0, 0x34, 0, 'P', 0, 'i', 0, 'n', 0, 'g'}));
}

TEST(LogReader, WriterRoundTripKeepsHeaderTimesAndMessages) {
  const auto path = temp_path("round_trip.bin");
  const LogHeader h = test_header();
  Frames frames;
  frames.add(4, {2, 67, 3, 1, 1, 0});
  frames.add(2300, {1, 0, 0xc9, 0, 0x0b, 0, 0x58, 0, 0xee, 0x02, 3, 0, 3, 0, 7, 8, 9});
  frames.add(1, {0xFC, 0x08});
  frames.add(3, {'o', 'k'});
  // One record per frame except the last two, which share one; times with ms, past an hour.
  const std::vector<double> times{0.0, 0.5, 3661.007};
  {
    auto writer = LogWriter::create(path, h);
    ASSERT_TRUE(writer) << to_string(writer.error());
    std::size_t at = 0;
    for (std::size_t i = 0; i < 3; ++i) {
      const std::size_t end = i < 2 ? frames.frames[i + 1].stream_offset : frames.stream.size();
      ASSERT_TRUE(
          writer->write_record(times[i], std::span<const std::uint8_t>(frames.stream).subspan(at, end - at)));
      at = end;
    }
    EXPECT_EQ(writer->records_written(), 3u);
    EXPECT_FALSE(writer->write_record(-1.0, {}));
    EXPECT_FALSE(writer->write_record(86400.0, {}));
    ASSERT_TRUE(writer->close());
  }
  auto reader = LogReader::open(path);
  ASSERT_TRUE(reader) << to_string(reader.error());
  const LogHeader& got = (*reader)->header();
  EXPECT_TRUE(got.present);
  EXPECT_EQ(got.version, 1u);
  EXPECT_EQ(got.build_hash, h.build_hash);
  EXPECT_EQ(got.build_date, h.build_date);
  EXPECT_EQ(got.tag, h.tag);
  EXPECT_EQ(got.os_name, h.os_name);
  EXPECT_EQ(got.os_version, h.os_version);
  EXPECT_EQ(got.sensor_family, 1);
  EXPECT_EQ(got.sensor_type, SensorType::Ping360);
  Bytes header_bytes;
  append_header(header_bytes, h);
  EXPECT_EQ(got.size_bytes, header_bytes.size());

  const Read r = drain(**reader);
  ASSERT_TRUE(r.finished);
  EXPECT_TRUE(r.errors.empty()) << to_string(r.errors[0]);
  ASSERT_EQ(r.messages.size(), 4u);
  const double expected_t[] = {0.0, 0.5, 3661.007, 3661.007};
  const std::size_t expected_record[] = {0, 1, 2, 2};
  // Record i starts with 4 + 24 + 4 bytes of time and length.
  std::uint64_t file_at = header_bytes.size();
  for (std::size_t i = 0; i < 4; ++i) {
    if (i < 3) file_at += 32;
    EXPECT_EQ(r.messages[i].frame.message_id, frames.frames[i].id);
    EXPECT_EQ(r.payloads[i], frames.frames[i].payload);
    EXPECT_NEAR(r.messages[i].t_s, expected_t[i], 1e-9);
    EXPECT_EQ(r.messages[i].record, expected_record[i]);
    EXPECT_EQ(r.messages[i].file_offset, file_at);
    file_at += frames.frames[i].payload.size() + ping::kFrameOverhead;
  }
  const auto& info = std::get<ping::DeviceInformation>(r.messages[0].message);
  EXPECT_EQ(info.device_revision, 67);
  const auto& d = std::get<ping::Ping360DeviceData>(r.messages[1].message);
  EXPECT_EQ(d.angle, 201);
  EXPECT_EQ(d.number_of_samples, 3);
  const LogReaderStats& s = (*reader)->stats();
  EXPECT_EQ(s.file_size, std::filesystem::file_size(path));
  EXPECT_EQ(s.records, 3u);
  EXPECT_EQ(s.stream_bytes, frames.stream.size());
  EXPECT_EQ(s.frames_by_id, (std::map<std::uint16_t, std::uint64_t>{{1, 1}, {3, 1}, {4, 1}, {2300, 1}}));
  EXPECT_EQ(s.problems, 0u);
  EXPECT_EQ(s.first_t_s, 0.0);
  EXPECT_NEAR(*s.last_t_s, 3661.007, 1e-9);
  std::filesystem::remove(path);
}

TEST(LogReader, HeaderlessWriterOutputIsRead) {
  const auto path = temp_path("headerless.bin");
  LogHeader h;
  h.present = false;
  {
    auto writer = LogWriter::create(path, h);
    ASSERT_TRUE(writer);
    Bytes frame;
    ping::append_frame(frame, 1, Bytes{5, 0});
    ASSERT_TRUE(writer->write_record(12.345, frame));
    ASSERT_TRUE(writer->close());
  }
  auto reader = LogReader::open(path);
  ASSERT_TRUE(reader) << to_string(reader.error());
  EXPECT_FALSE((*reader)->header().present);
  const Read r = drain(**reader);
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_EQ(r.messages[0].file_offset, 32u);
  EXPECT_NEAR(r.messages[0].t_s, 12.345, 1e-9);
  std::filesystem::remove(path);
}

// Frames split across records at random points: each comes out whole, with the file offset of its
// first byte and the time and index of the record holding its last byte, whatever the chunk size.
TEST(LogReader, FramesSpanningRecordsAtRandomPoints) {
  for (unsigned seed = 1; seed <= 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    Frames frames = random_frames(rng, 40);
    const BuiltLog log = record_randomly(rng, frames.stream, seed % 3 == 0 ? BuiltLog{} : with_header());
    frames.locate(log);
    for (std::size_t chunk : {std::size_t{1}, std::size_t{7}, std::size_t{100}, std::size_t{1} << 16}) {
      SCOPED_TRACE("chunk " + std::to_string(chunk));
      LogReaderOptions options;
      options.chunk_size = chunk;
      const Read r = read_memory(log.bytes, options);
      EXPECT_TRUE(r.errors.empty()) << to_string(r.errors[0]);
      expect_frames(r, frames.frames);
    }
  }
}

TEST(LogReader, HeaderlessFileStartsWithARecord) {
  std::mt19937 rng(5);
  Frames frames = random_frames(rng, 5);
  BuiltLog log;
  log.add_record(0.25, frames.stream);
  frames.locate(log);
  EXPECT_TRUE(LogReader::recognises(log.bytes));
  auto reader = LogReader::open_memory(log.bytes);
  ASSERT_TRUE(reader);
  EXPECT_FALSE((*reader)->header().present);
  EXPECT_EQ((*reader)->header().size_bytes, 0u);
  const Read r = drain(**reader);
  expect_frames(r, frames.frames);
}

TEST(LogReader, RecordTimesInPersianAndArabicIndicDigits) {
  Frames frames;
  frames.add(1, {1, 0});
  frames.add(1, {2, 0});
  frames.add(1, {3, 0});
  frames.add(1, {4, 0});
  BuiltLog log = with_header();
  const std::size_t size = frames.frames[1].stream_offset;
  auto part = [&](int i) {
    return Bytes(frames.stream.begin() + static_cast<std::ptrdiff_t>(i * size),
                 frames.stream.begin() + static_cast<std::ptrdiff_t>((i + 1) * size));
  };
  log.add_record("\u06f0\u06f0:\u06f0\u06f0:\u06f0\u06f1.\u06f2\u06f5\u06f0", 1.25,
                 part(0));  // Persian ۰۰:۰۰:۰۱.۲۵۰
  log.add_record("\u0660\u0660:\u0660\u0661:\u0660\u0662.\u0660\u0660\u0663", 62.003,
                 part(1));  // Arabic-Indic
  log.add_record("\u06f1\u06f2:\u06f3\u06f4:\u06f5\u06f6.\u06f7\u06f8\u06f9", 12 * 3600 + 34 * 60 + 56.789,
                 part(2));
  log.add_record("13:00:00.000", 13 * 3600.0, part(3));
  frames.locate(log);
  const Read r = read_memory(log.bytes);
  EXPECT_TRUE(r.errors.empty());
  expect_frames(r, frames.frames);

  // A headerless file whose first time has Persian digits is recognised.
  BuiltLog headerless;
  headerless.add_record("\u06f0\u06f0:\u06f0\u06f0:\u06f0\u06f0.\u06f5\u06f0\u06f0", 0.5, part(0));
  EXPECT_TRUE(LogReader::recognises(headerless.bytes));
}

// Four one-record frames of the same size, each record's data one of them.
struct FourFrames {
  Frames frames;
  FourFrames() {
    for (std::uint8_t k = 1; k <= 4; ++k) frames.add(1, {k, 0});
  }
  Bytes part(int i) const {
    const std::size_t size = frames.frames[1].stream_offset;
    return Bytes(frames.stream.begin() + static_cast<std::ptrdiff_t>(i * size),
                 frames.stream.begin() + static_cast<std::ptrdiff_t>((i + 1) * size));
  }
};

// Logs joined end to end: the clock resets to 0. That is damage, named at the record's time string,
// and the times after it continue from the last one, so the log's time never goes back.
TEST(LogReader, AClockResetIsDamageAndTheTimesContinue) {
  FourFrames f;
  Frames& frames = f.frames;
  BuiltLog log = with_header();
  auto part = [&](int i) { return f.part(i); };
  log.add_record("00:00:01.000", 1.0, part(0));
  log.add_record("00:00:02.000", 2.0, part(1));
  const std::size_t reset_at = log.bytes.size();
  log.add_record("00:00:00.500", 2.0, part(2));  // continued: 2.0 + (0.5 - 0.5)
  log.add_record("00:00:01.500", 3.0, part(3));
  frames.locate(log);
  auto reader = LogReader::open_memory(log.bytes, "joined.bin");
  ASSERT_TRUE(reader);
  const Read r = drain(**reader);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].field, "pingviewer.record.time");
  EXPECT_EQ(r.errors[0].offset, reset_at + 4);
  EXPECT_NE(r.errors[0].what.find("goes back from 2.000 s to 0.500 s"), std::string::npos) << r.errors[0].what;
  expect_frames(r, frames.frames);
  EXPECT_EQ((*reader)->stats().time_resets, 1u);
  EXPECT_NEAR(*(*reader)->stats().last_t_s, 3.0, 1e-9);
}

// One damaged time string (no checksum covers it) that jumps ahead is out of line, not a reset: the
// next record is named, and the times after it stay as written.
TEST(LogReader, ATimeOutOfLineDoesNotShiftTheRest) {
  FourFrames f;
  Frames& frames = f.frames;
  BuiltLog log = with_header();
  auto part = [&](int i) { return f.part(i); };
  log.add_record("00:00:06.500", 6.5, part(0));
  log.add_record("08:00:06.600", 8 * 3600 + 6.6, part(1));  // a flipped digit
  log.add_record("00:00:06.700", 6.7, part(2));
  log.add_record("00:00:06.800", 6.8, part(3));
  frames.locate(log);
  auto reader = LogReader::open_memory(log.bytes, "damaged.bin");
  ASSERT_TRUE(reader);
  const Read r = drain(**reader);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_NE(r.errors[0].what.find("was out of line"), std::string::npos) << r.errors[0].what;
  expect_frames(r, frames.frames);
  EXPECT_EQ((*reader)->stats().time_resets, 0u);
}

TEST(LogStartTime, ParsedFromPersianAndAsciiFileNames) {
  const auto persian = parse_start_time_from_name(
      "\u06f2\u06f0\u06f2\u06f1\u06f0\u06f8\u06f2\u06f9-"
      "\u06f0\u06f0\u06f0\u06f2\u06f2\u06f0\u06f3\u06f4\u06f6-1.bin");
  ASSERT_TRUE(persian);  // ۲۰۲۱۰۸۲۹-۰۰۰۲۲۰۳۴۶-1.bin
  EXPECT_EQ(persian->iso8601(), "2021-08-29T00:02:20.346");
  EXPECT_EQ(persian->year, 2021);
  EXPECT_EQ(persian->millisecond, 346);
  const auto ascii = parse_start_time_from_name("20200926-110158491.bin");
  ASSERT_TRUE(ascii);
  EXPECT_EQ(ascii->iso8601(), "2020-09-26T11:01:58.491");
  const auto arabic = parse_start_time_from_name(
      "\u0662\u0660\u0662\u0664\u0660\u0668\u0661\u0664-"
      "\u0660\u0669\u0664\u0662\u0665\u0663\u0661\u0666\u0662.bin");
  ASSERT_TRUE(arabic);
  EXPECT_EQ(arabic->iso8601(), "2024-08-14T09:42:53.162");
  for (const char* bad : {"", "log.bin", "10meterdata.bin", "2020092-110158491.bin", "20200926_110158491.bin",
                          "20201326-110158491.bin", "20200900-110158491.bin", "20200926-250158491.bin",
                          "20200926-11015849.bin"}) {
    EXPECT_FALSE(parse_start_time_from_name(bad)) << bad;
  }
}

// --- Conformance (STYLE.md "Format readers") ---

TEST(LogReaderConformance, EmptyFile) {
  auto memory = LogReader::open_memory({});
  ASSERT_FALSE(memory);
  EXPECT_EQ(memory.error().offset, 0u);
  EXPECT_NE(memory.error().what.find("empty"), std::string::npos);
  const auto path = temp_path("empty.bin");
  std::ofstream(path).close();
  auto file = LogReader::open(path);
  ASSERT_FALSE(file);
  EXPECT_EQ(file.error().offset, 0u);
  EXPECT_EQ(file.error().file, path);
  std::filesystem::remove(path);
  EXPECT_FALSE(LogReader::open(temp_path("does_not_exist.bin")));
}

TEST(LogReaderConformance, WrongMagic) {
  Bytes bytes;
  append_qstring(bytes, "PingViewer sensor log filf");  // same length (0x34), one letter off
  bytes.resize(300, 0);
  auto reader = LogReader::open_memory(bytes);
  ASSERT_FALSE(reader);
  EXPECT_EQ(reader.error().offset, 4u);
  EXPECT_EQ(reader.error().field, "pingviewer.header.magic");
  EXPECT_FALSE(LogReader::recognises(bytes));
}

// A damaged header field (here the version) is damage like any other: it is reported with its
// offset, and the records after the header are found and read.
TEST(LogReaderConformance, WrongVersionIsReportedAndTheRecordsStillRead) {
  LogHeader h = test_header();
  h.version = 2;
  BuiltLog log = with_header(h);
  const Bytes frame = ping::encode(ping::DeviceInformation{2, 67, 3, 1, 1, 0});
  log.add_record(1.5, frame);
  // Small read chunks slide the window while the header is parsed: the search starts from byte 0.
  for (const std::size_t chunk : {std::size_t{7}, std::size_t{64}, std::size_t{1} << 16}) {
    SCOPED_TRACE("chunk " + std::to_string(chunk));
    LogReaderOptions options;
    options.chunk_size = chunk;
    auto reader = LogReader::open_memory(log.bytes, "<memory>", options);
    ASSERT_TRUE(reader) << to_string(reader.error());
    EXPECT_FALSE((*reader)->header().present);
    auto first = (*reader)->next();
    ASSERT_TRUE(first && !*first);
    EXPECT_EQ(first->error().offset, 56u);  // after the 4 + 52 bytes of the magic QString
    EXPECT_EQ(first->error().field, "pingviewer.header.version");
    EXPECT_NE(first->error().what.find("= 2"), std::string::npos) << first->error().what;
    EXPECT_NE(first->error().what.find("skipped"), std::string::npos) << first->error().what;
    auto message = (*reader)->next();
    ASSERT_TRUE(message && *message);
    EXPECT_DOUBLE_EQ((**message).t_s, 1.5);
    EXPECT_TRUE(std::holds_alternative<ping::DeviceInformation>((**message).message));
    EXPECT_FALSE((*reader)->next());
    const auto& st = (*reader)->stats();
    EXPECT_EQ(st.header_bytes + st.framing_bytes + st.stream_bytes + st.unread_bytes, st.file_size);
    EXPECT_EQ(st.unread_bytes, log.bytes.size() - st.framing_bytes - frame.size());
  }
}

TEST(LogReaderConformance, NotALog) {
  const std::string text = "hello, this is a text file\n";
  const Bytes png{0x89, 'P', 'N', 'G', 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 0x0d, 'I', 'H', 'D', 'R'};
  Bytes raw_ping;  // a raw Ping stream is not a log either
  ping::append_frame(raw_ping, 1, Bytes{5, 0});
  std::mt19937 rng(3);
  Bytes random(1000);
  for (auto& b : random) b = static_cast<std::uint8_t>(rng());
  for (const Bytes& bytes :
       {Bytes(text.begin(), text.end()), png, raw_ping, random, Bytes{0}, Bytes{0, 0, 0}}) {
    EXPECT_FALSE(LogReader::recognises(bytes));
    auto reader = LogReader::open_memory(bytes);
    ASSERT_FALSE(reader);
    EXPECT_EQ(reader.error().offset, 0u);
    EXPECT_EQ(reader.error().field, "pingviewer.header");
    EXPECT_NE(reader.error().what.find("not a Ping Viewer log"), std::string::npos) << reader.error().what;
  }
}

// A small log (header, 9 records, frames spanning records) cut at every byte: no crash, hang or
// overread (each prefix is its own allocation for ASan), every frame wholly before the cut is
// delivered as in the whole file, and a cut inside a record gives an error at that record's start.
TEST(LogReaderConformance, TruncationAtEveryOffset) {
  std::mt19937 rng(11);
  Frames frames = random_frames(rng, 12);
  const BuiltLog log = record_randomly(rng, frames.stream, with_header());
  frames.locate(log);
  ASSERT_LT(log.bytes.size(), 6000u);
  for (std::size_t cut = 0; cut <= log.bytes.size(); ++cut) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    const Bytes prefix(log.bytes.begin(), log.bytes.begin() + static_cast<std::ptrdiff_t>(cut));
    auto reader = LogReader::open_memory(prefix);
    if (cut < log.header_size) {
      ASSERT_FALSE(reader);
      EXPECT_LE(reader.error().offset, cut);
      continue;
    }
    ASSERT_TRUE(reader) << to_string(reader.error());
    const Read r = drain(**reader);
    ASSERT_TRUE(r.finished);
    std::vector<Expected> expected;
    for (const auto& f : frames.frames) {
      if (f.file_end <= cut) expected.push_back(f);
    }
    expect_frames(r, expected);
    std::optional<std::uint64_t> cut_record;
    for (const auto& rec : log.records) {
      if (rec.start < cut && cut < rec.data_at + rec.data_size) cut_record = rec.start;
    }
    if (cut_record) {
      bool found = false;
      for (const auto& e : r.errors) found = found || e.offset == *cut_record;
      EXPECT_TRUE(found) << "no error at the cut record's start " << *cut_record;
      for (const auto& e : r.errors) EXPECT_LT(e.offset, cut) << to_string(e);
    }
  }
}

// Each byte of a small log flipped: no crash or hang; a flip inside a record's data costs exactly
// the frame holding that byte; any flip costs nothing before the damaged record; no false frames.
TEST(LogReaderConformance, FlippedBytesAtEveryOffset) {
  std::mt19937 rng(12);
  Frames frames = random_frames(rng, 10);
  const BuiltLog log = record_randomly(rng, frames.stream, with_header());
  frames.locate(log);
  for (std::size_t at = 0; at < log.bytes.size(); ++at) {
    SCOPED_TRACE("byte " + std::to_string(at));
    Bytes bytes = log.bytes;
    bytes[at] ^= 0xFF;
    auto reader = LogReader::open_memory(bytes);
    if (!reader) {
      EXPECT_LT(at, log.header_size) << to_string(reader.error());
      continue;
    }
    const Read r = drain(**reader);
    ASSERT_TRUE(r.finished);
    // Every delivered frame is one of the file's, at its own offset.
    std::size_t next = 0;
    for (std::size_t i = 0; i < r.messages.size(); ++i) {
      while (next < frames.frames.size() && frames.frames[next].file_offset != r.messages[i].file_offset)
        ++next;
      ASSERT_LT(next, frames.frames.size()) << "false frame at " << r.messages[i].file_offset;
      EXPECT_EQ(r.payloads[i], frames.frames[next].payload);
    }
    if (at < log.header_size) continue;  // a flipped header string is still a string
    EXPECT_FALSE(r.errors.empty());
    const BuiltLog::Record* damaged = nullptr;
    for (const auto& rec : log.records) {
      if (rec.start <= at && at < rec.data_at + rec.data_size) damaged = &rec;
    }
    ASSERT_NE(damaged, nullptr);
    if (at >= damaged->data_at) {
      std::vector<Expected> expected;
      for (const auto& f : frames.frames) {
        const bool holds = f.stream_offset <= damaged->stream_start + (at - damaged->data_at) &&
                           damaged->stream_start + (at - damaged->data_at) <
                               f.stream_offset + f.payload.size() + ping::kFrameOverhead;
        if (!holds) expected.push_back(f);
      }
      expect_frames(r, expected);
    } else {
      std::size_t before = 0;
      for (const auto& f : frames.frames) before += f.file_end <= damaged->start ? 1 : 0;
      ASSERT_GE(r.messages.size(), before);
      for (std::size_t i = 0; i < before; ++i)
        EXPECT_EQ(r.messages[i].file_offset, frames.frames[i].file_offset);
    }
  }
}

Bytes one_frame(std::uint8_t tag) {
  Bytes f;
  ping::append_frame(f, 1, Bytes{tag, 0});
  return f;
}

void put_u32(Bytes& bytes, std::size_t at, std::uint32_t v) {
  for (int i = 0; i < 4; ++i)
    bytes[at + static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v >> (24 - 8 * i));
}

TEST(LogReaderConformance, AbsurdRecordTimeLengthResynchronises) {
  for (std::uint32_t length : {0x7FFFFFFFu, 0xFFFFFFF0u, 66u, 23u, 1u}) {
    SCOPED_TRACE("time length " + std::to_string(length));
    BuiltLog log = with_header();
    log.add_record(0.1, one_frame(1));
    log.add_record(0.2, one_frame(2));
    log.add_record(0.3, one_frame(3));
    put_u32(log.bytes, log.records[1].start, length);
    const Read r = read_memory(log.bytes);
    ASSERT_EQ(r.messages.size(), 2u);
    EXPECT_EQ(r.payloads[0][0], 1);
    EXPECT_EQ(r.payloads[1][0], 3);
    EXPECT_EQ(r.messages[1].file_offset, log.records[2].data_at);
    EXPECT_NEAR(r.messages[1].t_s, 0.3, 1e-9);
    ASSERT_EQ(r.errors.size(), 1u);
    EXPECT_EQ(r.errors[0].offset, log.records[1].start);
    EXPECT_EQ(r.errors[0].field, "pingviewer.record");
  }
}

TEST(LogReaderConformance, AbsurdDataLengthResynchronises) {
  for (std::uint32_t length : {0x7FFFFFFFu, 0xFFFFFFF0u, (1u << 20) + 1}) {
    SCOPED_TRACE("data length " + std::to_string(length));
    BuiltLog log = with_header();
    log.add_record(0.1, one_frame(1));
    log.add_record(0.2, one_frame(2));
    log.add_record(0.3, one_frame(3));
    put_u32(log.bytes, log.records[1].data_at - 4, length);
    const Read r = read_memory(log.bytes);
    ASSERT_EQ(r.messages.size(), 2u);
    EXPECT_EQ(r.payloads[1][0], 3);
    ASSERT_GE(r.errors.size(), 1u);
    EXPECT_EQ(r.errors[0].offset, log.records[1].start);
    EXPECT_NE(r.errors[0].what.find("exceeds"), std::string::npos) << r.errors[0].what;
  }
}

TEST(LogReaderConformance, DataLengthPastTheEndIsATruncatedRecord) {
  BuiltLog log = with_header();
  log.add_record(0.1, one_frame(1));
  log.add_record(0.2, one_frame(2));
  put_u32(log.bytes, log.records[1].data_at - 4, 5000);  // 12 bytes are there
  const Read r = read_memory(log.bytes);
  ASSERT_EQ(r.messages.size(), 2u);  // the 12 bytes that are there still hold a whole frame
  ASSERT_GE(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].offset, log.records[1].start);
  EXPECT_EQ(r.errors[0].field, "pingviewer.record.data");
  EXPECT_EQ(r.errors[0].record, 1u);  // the truncated record's own index
}

TEST(LogReaderConformance, NullAndEmptyStrings) {
  // A null QString in the header is an empty string; a null QByteArray an empty record; an empty
  // time is damage (Ping Viewer never writes one and stops replaying there): reported at its offset,
  // and the reader looks for the next plausible record (here there is none).
  Bytes bytes;
  append_qstring(bytes, kMagic);
  for (std::uint32_t v : {1u, 0xFFFFFFFFu, 0xFFFFFFFFu, 0u, 0xFFFFFFFFu, 0xFFFFFFFFu, 1u, 2u}) {
    const std::size_t at = bytes.size();
    bytes.resize(at + 4);
    put_u32(bytes, at, v);
  }
  BuiltLog log;
  log.bytes = bytes;
  log.add_record(0.5, one_frame(1));
  log.add_record(0.6, {});
  const std::size_t null_at = log.bytes.size() - 4;
  put_u32(log.bytes, null_at, 0xFFFFFFFFu);
  const std::size_t empty_time_at = log.bytes.size();
  log.bytes.insert(log.bytes.end(), {0, 0, 0, 0});
  append_qbytearray(log.bytes, one_frame(2));
  auto reader = LogReader::open_memory(log.bytes);
  ASSERT_TRUE(reader) << to_string(reader.error());
  EXPECT_EQ((*reader)->header().build_hash, "");
  EXPECT_EQ((*reader)->header().sensor_type, SensorType::Ping360);
  const Read r = drain(**reader);
  ASSERT_EQ(r.messages.size(), 1u);
  EXPECT_NEAR(r.messages[0].t_s, 0.5, 1e-9);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].offset, empty_time_at);
  EXPECT_NE(r.errors[0].what.find("empty time"), std::string::npos);
  EXPECT_EQ((*reader)->stats().records, 2u);
}

TEST(LogReaderConformance, AbsurdHeaderStringLength) {
  Bytes bytes;
  append_qstring(bytes, kMagic);
  bytes.insert(bytes.end(), {0, 0, 0, 1, 0x7F, 0xFF, 0xFF, 0xF0});
  bytes.resize(400, 0);
  auto reader = LogReader::open_memory(bytes);
  ASSERT_FALSE(reader);
  EXPECT_EQ(reader.error().offset, 60u);
  EXPECT_EQ(reader.error().field, "pingviewer.header.build_hash");
}

TEST(LogReader, UndecodableFrameIsReportedAtTheFieldsFileOffset) {
  // An intact frame (good checksum) whose data_length disagrees with its payload, split across two
  // records so that the count word lies in the second: the error names the byte's file offset.
  Frames frames;
  frames.add(1, {7, 0});
  Bytes bad{1, 0, 0xc9, 0, 0x0b, 0, 0x58, 0, 0xee, 0x02, 2, 0, 9, 0, 1, 2};  // data_length 9, 2 bytes
  frames.add(2300, bad);
  frames.add(1, {8, 0});
  BuiltLog log = with_header();
  const std::size_t split = frames.frames[1].stream_offset + 8 + 5;  // 5 payload bytes in the first record
  log.add_record(1.0,
                 Bytes(frames.stream.begin(), frames.stream.begin() + static_cast<std::ptrdiff_t>(split)));
  log.add_record(2.0, Bytes(frames.stream.begin() + static_cast<std::ptrdiff_t>(split), frames.stream.end()));
  const Read r = read_memory(log.bytes);
  ASSERT_EQ(r.messages.size(), 2u);
  ASSERT_EQ(r.errors.size(), 1u);
  EXPECT_EQ(r.errors[0].field, "ping360.device_data.data");
  EXPECT_EQ(r.errors[0].offset, log.file_offset_of(frames.frames[1].stream_offset + 8 + 12));
  EXPECT_EQ(r.errors[0].record, 1u);
  auto reader = LogReader::open_memory(log.bytes);
  drain(**reader);
  EXPECT_EQ((*reader)->stats().decode_failures, 1u);
  EXPECT_EQ((*reader)->stats().frames_by_id.at(2300), 1u);  // counted as an intact frame
}

// A 12 MB file read with 4 KiB chunks: right counts, no problem, and (outside ASan) the reader's
// heap never holds more than a small multiple of a chunk plus a frame.
TEST(LogReader, LargeFileStaysMemoryBounded) {
  const auto path = temp_path("large.bin");
  constexpr int kRecords = 10000;
  {
    auto writer = LogWriter::create(path, test_header());
    ASSERT_TRUE(writer);
    Bytes payload{1, 0, 0, 0, 11, 0, 88, 0, 0xee, 0x02, 0xb0, 0x04, 0xb0, 0x04};
    payload.resize(14 + 1200, 0x33);
    Bytes frame;
    for (int i = 0; i < kRecords; ++i) {
      payload[2] = static_cast<std::uint8_t>(i % 400);
      payload[3] = static_cast<std::uint8_t>((i % 400) >> 8);
      frame.clear();
      ping::append_frame(frame, 2300, payload, 2);
      ASSERT_TRUE(writer->write_record(i * 0.05, frame));
    }
    ASSERT_TRUE(writer->close());
  }
  ASSERT_GT(std::filesystem::file_size(path), 12'000'000u);
  LogReaderOptions options;
  options.chunk_size = 4096;
  auto reader = LogReader::open(path, options);
  ASSERT_TRUE(reader);
  std::uint64_t frames = 0, errors = 0;
#ifdef PIPESCAN_TRACK_ALLOCATIONS
  g_live = 0;
  g_peak = 0;
  g_tracking = true;
#endif
  while (auto item = (*reader)->next()) {
    if (*item) {
      ++frames;
    } else {
      ++errors;
    }
  }
#ifdef PIPESCAN_TRACK_ALLOCATIONS
  g_tracking = false;
  EXPECT_LT(g_peak.load(), 256 * 1024) << "peak heap growth while reading, bytes";
#endif
  EXPECT_EQ(frames, static_cast<std::uint64_t>(kRecords));
  EXPECT_EQ(errors, 0u);
  EXPECT_EQ((*reader)->stats().records, static_cast<std::uint64_t>(kRecords));
  EXPECT_EQ((*reader)->stats().frames_by_id.at(2300), static_cast<std::uint64_t>(kRecords));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace pipescan::io::pingviewer
