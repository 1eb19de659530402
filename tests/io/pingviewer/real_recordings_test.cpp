// The real Ping360 recordings in shared/datasets/public (ping-formats.md §8.1): exact message counts,
// angle-step and sample-count histograms and problems, against the independent Python count in
// scripts/independent_log_count.py; every decoded message re-encodes to its own frame; and seeded
// random corruption of the real files (flipped bytes, cut chunks, inserted garbage) loses only the
// frames near the damage. The recordings are required: a missing folder fails, it does not skip.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/frame.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/io/pingviewer/log_summary.h"
#include "pipescan/io/pingviewer/log_writer.h"

namespace pipescan::io::pingviewer {
namespace {

using Bytes = std::vector<std::uint8_t>;
using Histogram = std::map<int, std::uint64_t>;

const std::filesystem::path kData = std::filesystem::path(PIPESCAN_SHARED_DIR) / "datasets" / "public";

struct Recording {
  std::string path;  // under kData
  std::map<std::uint16_t, std::uint64_t> counts;
  Histogram steps;
  Histogram samples;
  std::uint64_t checksum_failures = 0;
  bool truncated_last_record = false;
  std::optional<std::string> start_time;  // from the file name
};

// Expected values: output of scripts/independent_log_count.py over these files.
const std::vector<Recording> kRecordings = {
    {"Ping-Reader/20200926-110158491.bin",
     {{4, 22}, {2300, 1207}},
     {{1, 1206}},
     {{1200, 1207}},
     0,
     false,
     "2020-09-26T11:01:58.491"},
    {"Ping-Reader/۲۰۲۱۰۶۱۹-۲۱۳۳۳۸۴۹۲.bin",
     {{4, 22}, {2300, 2131}},
     {{-1, 649}, {1, 1481}},
     {{666, 758}, {1200, 1373}},
     0,
     false,
     "2021-06-19T21:33:38.492"},
    {"Ping-Reader/۲۰۲۱۰۸۲۹-۰۰۰۲۲۰۳۴۶-1.bin",
     {{4, 22}, {2300, 164}},
     {{-63, 1}, {-1, 66}, {1, 96}},
     {{1200, 164}},
     0,
     false,
     "2021-08-29T00:02:20.346"},
    {"Ping-Reader/۲۰۲۱۰۸۲۹-۰۰۲۰۲۳۹۷۵.bin",
     {{4, 22}, {2300, 1989}},
     {{1, 1988}},
     {{1200, 1989}},
     0,
     false,
     "2021-08-29T00:20:23.975"},
    {"Ping-Reader/۲۰۲۱۰۸۲۹-۰۰۵۵۱۶۶۶۶.bin",
     {{4, 22}, {2300, 395}},
     {{-1, 200}, {0, 2}, {1, 192}},
     {{1200, 395}},
     0,
     false,
     "2021-08-29T00:55:16.666"},
    {"Ping-Reader/۲۰۲۴۰۸۱۴-۰۹۴۲۵۳۱۶۲.bin",
     {{4, 22}, {2300, 145}},
     {{1, 144}},
     {{1200, 145}},
     0,
     false,
     "2024-08-14T09:42:53.162"},
    {"Ping-Reader/۲۰۲۴۰۸۱۴-۱۰۳۷۰۷۷۵۵.bin",
     {{4, 22}, {2300, 378}},
     {{-70, 1}, {-1, 156}, {0, 1}, {1, 219}},
     {{666, 3}, {1200, 375}},
     0,
     true,
     "2024-08-14T10:37:07.755"},
    {"robosub-ros/10meterdata.bin",
     {{4, 22}, {2300, 1153}},
     {{0, 4}, {1, 1148}},
     {{1200, 1153}},
     4,
     false,
     std::nullopt},
    {"robosub-ros/SampleTylerData.bin",
     {{4, 22}, {2300, 505}},
     {{-1, 252}, {0, 3}, {1, 249}},
     {{1200, 505}},
     3,
     false,
     std::nullopt},
};

Bytes read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint32_t be32(const Bytes& b, std::uint64_t at) {
  return (std::uint32_t{b[at]} << 24) | (std::uint32_t{b[at + 1]} << 16) | (std::uint32_t{b[at + 2]} << 8) |
         b[at + 3];
}

// The record layout, walked independently of the reader (as scripts/independent_log_count.py does).
struct Layout {
  std::uint64_t header_size = 0;
  struct Record {
    std::uint64_t start = 0, data_at = 0, data_size = 0, stream_start = 0;
  };
  std::vector<Record> records;
  std::uint64_t max_record_bytes = 0;  // largest header + data

  explicit Layout(const Bytes& b) {
    std::uint64_t pos = 0;
    if (be32(b, 0) == 0x34) {
      pos = 4 + 0x34 + 4;
      for (int i = 0; i < 5; ++i) {
        const std::uint32_t n = be32(b, pos);
        pos += 4 + (n == 0xFFFFFFFFu ? 0 : n);
      }
      pos += 8;
    }
    header_size = pos;
    std::uint64_t stream = 0;
    while (pos + 4 <= b.size()) {
      const std::uint32_t n = be32(b, pos);
      if (pos + 4 + n + 4 > b.size()) break;
      const std::uint32_t m = be32(b, pos + 4 + n);
      const std::uint64_t data_at = pos + 8 + n;
      const std::uint64_t size = std::min<std::uint64_t>(m, b.size() - data_at);
      records.push_back({pos, data_at, size, stream});
      max_record_bytes = std::max<std::uint64_t>(max_record_bytes, 8 + n + m);
      stream += size;
      pos = data_at + m;
    }
  }
  const Record& record_at_file(std::uint64_t file_offset) const {
    auto it = std::upper_bound(records.begin(), records.end(), file_offset,
                               [](std::uint64_t v, const Record& r) { return v < r.start; });
    return *(it - 1);
  }
  std::uint64_t stream_to_file(std::uint64_t s) const {
    auto it = std::upper_bound(records.begin(), records.end(), s,
                               [](std::uint64_t v, const Record& r) { return v < r.stream_start; });
    while ((it - 1)->data_size == 0) --it;
    return (it - 1)->data_at + (s - (it - 1)->stream_start);
  }
  // One past the file offset of the last byte of a frame of `size` bytes starting at file_offset.
  std::uint64_t frame_end(std::uint64_t file_offset, std::size_t size) const {
    const Record& r = record_at_file(file_offset);
    return stream_to_file(r.stream_start + (file_offset - r.data_at) + size - 1) + 1;
  }
  bool in_a_record_header(std::uint64_t a,
                          std::uint64_t b) const {  // [a, b] meets some record's 32-odd header bytes
    for (const auto& r : records) {
      if (a <= r.data_at && r.start <= b) return true;
    }
    return false;
  }
};

void PrintTo(const Recording& r, std::ostream* os) { *os << r.path; }

class RealRecording : public testing::TestWithParam<Recording> {};

TEST(RealRecordings, TheDatasetFolderIsThere) {
  ASSERT_TRUE(std::filesystem::is_directory(kData))
      << kData << " is missing: the real recordings are required";
  for (const auto& r : kRecordings) EXPECT_TRUE(std::filesystem::is_regular_file(kData / r.path)) << r.path;
}

TEST_P(RealRecording, SummaryMatchesTheIndependentCount) {
  const Recording& expected = GetParam();
  const auto path = kData / expected.path;
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path << " is missing";
  auto summary = summarize_log(path);
  ASSERT_TRUE(summary) << to_string(summary.error());
  const LogSummary& s = *summary;
  EXPECT_TRUE(s.header.present);
  EXPECT_EQ(s.header.sensor_type, SensorType::Ping360);
  EXPECT_EQ(s.stats.file_size, std::filesystem::file_size(path));
  EXPECT_EQ(s.stats.frames_by_id, expected.counts);
  EXPECT_EQ(s.angle_steps_grad, expected.steps);
  EXPECT_EQ(s.samples, expected.samples);
  EXPECT_EQ(s.ping360_profiles, expected.counts.at(2300));
  EXPECT_EQ(s.ping360_bad_profiles, 0u);
  EXPECT_EQ(s.stats.decode_failures, 0u);
  EXPECT_EQ(s.stats.checksum_failures, expected.checksum_failures);
  ASSERT_TRUE(s.device);
  EXPECT_EQ(s.device->device_type, 2);
  EXPECT_EQ(s.device->device_revision, 67);
  EXPECT_EQ(s.device->firmware_version_major, 3);
  ASSERT_EQ(s.start_time.has_value(), expected.start_time.has_value());
  if (expected.start_time) {
    EXPECT_EQ(s.start_time->iso8601(), *expected.start_time);
  }
  EXPECT_GT(s.duration_s, 5.0);
  EXPECT_EQ(s.problems_total, s.problems.size());

  // Checksum problems point at a real frame start: 'B' 'R' and id 2300 in the file at that offset.
  const Bytes bytes = read_file(path);
  std::uint64_t checksum_problems = 0;
  for (const auto& p : s.problems) {
    ASSERT_LT(p.offset, bytes.size()) << to_string(p);
    if (p.field == "ping.frame.checksum") {
      ++checksum_problems;
      ASSERT_LT(p.offset + 6, bytes.size());
      EXPECT_EQ(bytes[p.offset], 'B') << to_string(p);
      EXPECT_EQ(bytes[p.offset + 1], 'R') << to_string(p);
      EXPECT_EQ(bytes[p.offset + 4] | (bytes[p.offset + 5] << 8), 2300) << to_string(p);
    }
  }
  EXPECT_EQ(checksum_problems, expected.checksum_failures);
  const Layout layout(bytes);
  bool truncated_record = false;
  for (const auto& p : s.problems) {
    if (p.field == "pingviewer.record.data" && p.what.find("truncated record") != std::string::npos) {
      truncated_record = true;
      EXPECT_EQ(p.offset, layout.records.back().start) << to_string(p);
      EXPECT_EQ(p.record, layout.records.size() - 1) << to_string(p);
    }
  }
  EXPECT_EQ(truncated_record, expected.truncated_last_record);
  EXPECT_EQ(s.stats.records, layout.records.size());
}

TEST_P(RealRecording, EveryMessageReEncodesToItsFrameAndSitsWhereTheReaderSays) {
  const auto path = kData / GetParam().path;
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path << " is missing";
  const Bytes bytes = read_file(path);
  const Layout layout(bytes);
  auto reader = LogReader::open_memory(bytes, path);
  ASSERT_TRUE(reader);
  std::uint64_t frames = 0;
  double last_t = -1.0;
  while (auto item = (*reader)->next()) {
    if (!*item) continue;
    const LogMessage& m = **item;
    Bytes frame;
    ping::append_frame(frame, m.frame.message_id, m.frame.payload, m.frame.src_device_id,
                       m.frame.dst_device_id);
    EXPECT_EQ(ping::encode(m.message, m.frame.src_device_id, m.frame.dst_device_id), frame);
    // Its header and checksum bytes are in the file where the reader says (mapped through the
    // independently walked records, since a frame may span them), and its record holds its last byte.
    const Layout::Record& first = layout.record_at_file(m.file_offset);
    const std::uint64_t s0 = first.stream_start + (m.file_offset - first.data_at);
    for (std::size_t i : {0, 1, 2, 3, 4, 5, 6, 7}) {
      EXPECT_EQ(bytes[layout.stream_to_file(s0 + i)], frame[i])
          << "frame " << frames << " at " << m.file_offset;
    }
    for (std::size_t i : {frame.size() - 2, frame.size() - 1})
      EXPECT_EQ(bytes[layout.stream_to_file(s0 + i)], frame[i]);
    const Layout::Record& last = layout.record_at_file(layout.frame_end(m.file_offset, frame.size()) - 1);
    EXPECT_EQ(m.record, static_cast<std::size_t>(&last - layout.records.data()));
    EXPECT_GE(m.t_s, last_t - 1e-9);  // elapsed time never goes back in these files
    last_t = m.t_s;
    ++frames;
  }
  EXPECT_EQ(frames, GetParam().counts.at(4) + GetParam().counts.at(2300));
}

struct Op {
  enum Kind { Flip, Cut, Insert } kind = Flip;
  std::uint64_t at = 0, length = 0;  // original-file range [at, at + length) (insert: length bytes at `at`)
  Bytes bytes;                       // flip masks or inserted garbage
};

// Applies non-overlapping ops; origin[i] = the original offset of corrupted byte i, or -1 if inserted.
Bytes corrupt(const Bytes& clean, std::vector<Op> ops, std::vector<std::int64_t>& origin) {
  std::sort(ops.begin(), ops.end(), [](const Op& a, const Op& b) { return a.at < b.at; });
  Bytes out;
  origin.clear();
  std::uint64_t pos = 0;
  auto copy_to = [&](std::uint64_t end) {
    for (; pos < end; ++pos) {
      out.push_back(clean[pos]);
      origin.push_back(static_cast<std::int64_t>(pos));
    }
  };
  for (const Op& op : ops) {
    copy_to(op.at);
    if (op.kind == Op::Flip) {
      for (std::size_t i = 0; i < op.length; ++i, ++pos) {
        out.push_back(clean[pos] ^ op.bytes[i]);
        origin.push_back(static_cast<std::int64_t>(pos));
      }
    } else if (op.kind == Op::Cut) {
      pos += op.length;
    } else {
      out.insert(out.end(), op.bytes.begin(), op.bytes.end());
      origin.insert(origin.end(), op.bytes.size(), -1);
    }
  }
  copy_to(clean.size());
  return out;
}

// Seeded damage of the real file, in memory: every delivered frame is a frame of the clean file
// at its own (mapped) offset, and every clean frame outside the damage window of each op is still
// delivered. The window: the damaged bytes themselves for a flip inside record data (only the frame
// holding them is lost); otherwise up to max_record_size (+ two records) past the damage, since a
// damaged or misaligned length word may claim that much before the reader resyncs.
TEST_P(RealRecording, RandomCorruptionLosesOnlyFramesNearTheDamage) {
  const auto path = kData / GetParam().path;
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path << " is missing";
  const Bytes clean = read_file(path);
  const Layout layout(clean);
  // Real records hold <= 1224 bytes. A misaligned read (after a cut or an insert inside a record)
  // can land on bytes that pass for a record header with a data length of up to max_record_size
  // before the reader resyncs: a 16 KiB limit keeps the damage window of such an op small enough for
  // the check to mean something.
  LogReaderOptions options;
  options.max_record_size = 16 * 1024;

  struct CleanFrame {
    std::uint64_t offset = 0, end = 0;
    Bytes payload;
  };
  std::vector<CleanFrame> clean_frames;
  std::map<std::uint64_t, std::size_t> by_offset;
  {
    auto reader = LogReader::open_memory(clean, path);
    ASSERT_TRUE(reader);
    while (auto item = (*reader)->next()) {
      if (!*item) continue;
      const auto& m = **item;
      by_offset[m.file_offset] = clean_frames.size();
      clean_frames.push_back({m.file_offset, layout.frame_end(m.file_offset, m.frame.size()),
                              Bytes(m.frame.payload.begin(), m.frame.payload.end())});
    }
  }

  std::mt19937_64 rng(std::hash<std::string>{}(GetParam().path) ^ 0x5eed);
  constexpr int kTrials = 6;
  for (int trial = 0; trial < kTrials; ++trial) {
    std::vector<Op> ops;
    const int n_ops = 1 + static_cast<int>(rng() % 3);
    for (int k = 0; k < 200 && static_cast<int>(ops.size()) < n_ops; ++k) {
      Op op;
      op.kind = static_cast<Op::Kind>(rng() % 3);
      op.at = layout.header_size + rng() % (clean.size() - layout.header_size - 1);
      op.length = op.kind == Op::Flip ? 1 + rng() % 8 : 1 + rng() % 3000;
      if (op.kind != Op::Insert) op.length = std::min<std::uint64_t>(op.length, clean.size() - op.at);
      for (std::size_t i = 0; i < (op.kind == Op::Cut ? 0 : op.length); ++i) {
        op.bytes.push_back(static_cast<std::uint8_t>(op.kind == Op::Flip ? 1 + rng() % 255 : rng()));
      }
      const std::uint64_t span = op.kind == Op::Insert ? 0 : op.length;
      const bool overlaps = std::any_of(ops.begin(), ops.end(), [&](const Op& o) {
        const std::uint64_t o_span = o.kind == Op::Insert ? 0 : o.length;
        return op.at <= o.at + o_span && o.at <= op.at + span;
      });
      if (!overlaps) ops.push_back(op);
    }
    std::vector<std::int64_t> origin;
    const Bytes damaged = corrupt(clean, ops, origin);
    std::string what;
    for (const Op& op : ops) {
      what += std::string(op.kind == Op::Flip  ? " flip "
                          : op.kind == Op::Cut ? " cut "
                                               : " insert ") +
              std::to_string(op.length) + "@" + std::to_string(op.at);
    }
    SCOPED_TRACE("trial " + std::to_string(trial) + ":" + what);

    auto reader = LogReader::open_memory(damaged, path, options);
    ASSERT_TRUE(reader) << to_string(reader.error());
    std::vector<bool> delivered(clean_frames.size(), false);
    std::size_t steps = 0, errors = 0;
    while (auto item = (*reader)->next()) {
      ASSERT_LT(++steps, 10'000'000u) << "no end";
      if (!*item) {
        ++errors;
        continue;
      }
      const auto& m = **item;
      ASSERT_LT(m.file_offset, origin.size());
      const std::int64_t original = origin[m.file_offset];
      ASSERT_GE(original, 0) << "a frame delivered from inserted garbage at " << m.file_offset;
      auto it = by_offset.find(static_cast<std::uint64_t>(original));
      ASSERT_NE(it, by_offset.end()) << "false frame at " << m.file_offset << " (original " << original
                                     << ")";
      EXPECT_EQ(Bytes(m.frame.payload.begin(), m.frame.payload.end()), clean_frames[it->second].payload);
      delivered[it->second] = true;
    }
    EXPECT_GT(errors, 0u);
    const LogReaderStats& st = (*reader)->stats();
    EXPECT_EQ(st.header_bytes + st.framing_bytes + st.stream_bytes + st.unread_bytes, damaged.size())
        << "every byte is header, record framing, sensor data or unread";

    std::size_t lost_far = 0, checked = 0;
    for (std::size_t f = 0; f < clean_frames.size(); ++f) {
      const CleanFrame& cf = clean_frames[f];
      bool near = false;
      for (const Op& op : ops) {
        const std::uint64_t span = op.kind == Op::Insert ? 0 : op.length;
        const bool header_hit = layout.in_a_record_header(op.at, op.at + span);
        std::uint64_t window = 0;
        if (header_hit || op.kind != Op::Flip)
          window = options.max_record_size + 2 * layout.max_record_bytes + 64;
        near = near || (cf.offset < op.at + std::max<std::uint64_t>(span, 1) + window && op.at < cf.end);
      }
      if (near) continue;
      ++checked;
      if (!delivered[f]) {
        ++lost_far;
        ADD_FAILURE() << "frame at " << cf.offset << ".." << cf.end << " is far from the damage but was lost";
        if (lost_far > 5) break;
      }
    }
    EXPECT_GT(checked, 0u);
  }
}

// A v1 header as LogWriter writes it, in front of a headerless log's records.
Bytes with_written_header(const Bytes& records, const std::filesystem::path& source) {
  const auto file =
      std::filesystem::temp_directory_path() / ("pipescan_header_" + source.filename().string());
  LogHeader header;
  header.build_hash = "36168c2";
  header.os_name = "Debian GNU/Linux 12";
  auto writer = LogWriter::create(file, header);
  EXPECT_TRUE(writer && writer->close());
  Bytes bytes = read_file(file);
  std::filesystem::remove(file);
  bytes.insert(bytes.end(), records.begin(), records.end());
  return bytes;
}

// One bit flipped in each byte of the header in turn: the log stays readable (the damage is
// reported, the records after the header are found) and every byte is accounted for.
TEST_P(RealRecording, EveryHeaderBitFlipLeavesTheRecordsReadable) {
  const auto path = kData / GetParam().path;
  ASSERT_TRUE(std::filesystem::is_regular_file(path)) << path << " is missing";
  Bytes clean = read_file(path);
  if (!Layout(clean).header_size) clean = with_written_header(clean, path);  // a headerless log gets one
  const Layout layout(clean);
  ASSERT_GT(layout.header_size, 0u);
  constexpr std::size_t kItems = 400;  // enough to meet the first records' messages
  std::size_t unreadable = 0;
  for (std::size_t at = 0; at < layout.header_size; ++at) {
    Bytes damaged = clean;
    damaged[at] ^= static_cast<std::uint8_t>(1u << (at % 8));
    auto reader = LogReader::open_memory(damaged, path);
    if (!reader) {
      ++unreadable;
      ADD_FAILURE() << "flip at " << at << ": " << to_string(reader.error());
      continue;
    }
    std::size_t messages = 0;
    for (std::size_t k = 0; k < kItems; ++k) {
      auto item = (*reader)->next();
      if (!item) break;
      messages += item->has_value();
    }
    EXPECT_GT(messages, 0u) << "flip at " << at;
  }
  EXPECT_EQ(unreadable, 0u) << "of " << layout.header_size << " header bytes";
}

INSTANTIATE_TEST_SUITE_P(PublicDatasets, RealRecording, testing::ValuesIn(kRecordings),
                         [](const testing::TestParamInfo<Recording>& param) {
                           return "file" + std::to_string(param.index);
                         });

}  // namespace
}  // namespace pipescan::io::pingviewer
