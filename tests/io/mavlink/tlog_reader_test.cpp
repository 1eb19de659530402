// The .tlog reader: writer -> reader round trips, truncation at every offset, corruption at every
// offset, garbage, small read windows, file offsets in errors.
#include "pipescan/io/mavlink/tlog_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "pipescan/io/mavlink/tlog_writer.h"
#include "test_vectors.h"

namespace pipescan::io::mavlink {
namespace {

using testing::section_1_9_vectors;

constexpr std::uint64_t kT0_us = 1'700'000'000'000'000ULL;  // 2023-11-14, a plausible Unix time
constexpr std::uint64_t kStep_us = 50'000;

struct Expected {
  std::uint64_t file_offset;
  std::uint64_t timestamp_us;
  std::vector<std::uint8_t> frame;
};

// The §1.9 vectors as a tlog, repeated `rounds` times, 50 ms apart.
std::vector<std::uint8_t> vector_tlog(std::vector<Expected>* expected = nullptr, int rounds = 1) {
  std::vector<std::uint8_t> out;
  std::uint64_t t = kT0_us;
  for (int r = 0; r < rounds; ++r) {
    for (const auto& v : section_1_9_vectors()) {
      if (expected) expected->push_back({out.size(), t, v.bytes});
      append_tlog_record(out, t, v.bytes);
      t += kStep_us;
    }
  }
  return out;
}

struct Read {
  std::vector<Expected> records;
  std::vector<IoError> errors;
  TlogReaderStats stats;
};

Read read_all(std::span<const std::uint8_t> bytes, const TlogReaderOptions& options = {}) {
  Read r;
  auto reader = TlogReader::open_memory(bytes, "test.tlog", options);
  if (!reader) {
    ADD_FAILURE() << to_string(reader.error());
    return r;
  }
  std::size_t guard = 0;
  while (auto item = (*reader)->next()) {
    if (++guard > 100000) {
      ADD_FAILURE() << "reader does not end";
      break;
    }
    if (*item) {
      const TlogRecord& rec = **item;
      EXPECT_EQ(rec.frame.offset, rec.file_offset + kTlogTimestampSize);
      r.records.push_back(
          {rec.file_offset, rec.timestamp_us, {rec.frame.bytes.begin(), rec.frame.bytes.end()}});
    } else {
      r.errors.push_back(item->error());
    }
  }
  r.stats = (*reader)->stats();
  EXPECT_EQ(r.stats.file_size, r.stats.record_bytes + r.stats.bytes_skipped);
  EXPECT_EQ(r.stats.problems, r.errors.size());
  return r;
}

bool operator==(const Expected& a, const Expected& b) {
  return a.file_offset == b.file_offset && a.timestamp_us == b.timestamp_us && a.frame == b.frame;
}

TEST(TlogReader, RoundTripsThroughTheWriterFile) {
  const auto dir = std::filesystem::temp_directory_path() / "pipescan_tlog_reader_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "roundtrip.tlog";
  {
    auto writer = TlogWriter::create(path);
    ASSERT_TRUE(writer) << to_string(writer.error());
    std::uint64_t t = kT0_us;
    for (const auto& v : section_1_9_vectors()) {
      ASSERT_TRUE(writer->write(t, v.message, v.header));
      t += kStep_us;
    }
    ASSERT_TRUE(writer->close());
    EXPECT_EQ(writer->records_written(), 14U);
  }
  auto reader = TlogReader::open(path);
  ASSERT_TRUE(reader) << to_string(reader.error());
  std::uint64_t t = kT0_us;
  std::size_t i = 0;
  const auto vectors = section_1_9_vectors();
  while (auto item = (*reader)->next()) {
    ASSERT_TRUE(*item) << to_string(item->error());
    ASSERT_LT(i, vectors.size());
    EXPECT_EQ((*item)->timestamp_us, t);
    EXPECT_DOUBLE_EQ((*item)->t_s, static_cast<double>(t) * 1e-6);
    EXPECT_EQ((*item)->record, i);
    EXPECT_TRUE(std::equal((*item)->frame.bytes.begin(), (*item)->frame.bytes.end(), vectors[i].bytes.begin(),
                           vectors[i].bytes.end()))
        << vectors[i].name;
    EXPECT_EQ((*item)->message, vectors[i].message) << vectors[i].name;
    t += kStep_us;
    ++i;
  }
  EXPECT_EQ(i, vectors.size());
  const auto& s = (*reader)->stats();
  EXPECT_EQ(s.records, 14U);
  EXPECT_EQ(s.frames_v1, 2U);
  EXPECT_EQ(*s.first_timestamp_us, kT0_us);
  EXPECT_EQ(*s.last_timestamp_us, kT0_us + 13 * kStep_us);
  EXPECT_EQ(s.frames_by_id.at(msgid::kHeartbeat), 3U);
  std::filesystem::remove_all(dir);
}

TEST(TlogReader, SmallReadWindowsGiveTheSameRecords) {
  std::vector<Expected> expected;
  const auto bytes = vector_tlog(&expected, 30);
  for (std::size_t chunk : {512, 700, 4096}) {
    TlogReaderOptions options;
    options.chunk_size = chunk;
    const Read r = read_all(bytes, options);
    EXPECT_EQ(r.records, expected) << chunk;
    EXPECT_TRUE(r.errors.empty()) << chunk;
  }
}

TEST(TlogReader, EmptyFileHasNoRecordsAndNoErrors) {
  const Read r = read_all({});
  EXPECT_TRUE(r.records.empty());
  EXPECT_TRUE(r.errors.empty());
}

TEST(TlogReader, TruncationAtEveryOffsetKeepsAllWholeRecordsPlusOneError) {
  std::vector<Expected> expected;
  const auto bytes = vector_tlog(&expected);
  for (std::size_t cut = 1; cut < bytes.size(); ++cut) {
    const Read r = read_all(std::span(bytes).first(cut));
    std::vector<Expected> whole;
    for (const auto& e : expected) {
      if (e.file_offset + kTlogTimestampSize + e.frame.size() <= cut) whole.push_back(e);
    }
    EXPECT_EQ(r.records, whole) << "cut " << cut;
    const bool at_boundary =
        whole.empty() ? false
                      : whole.back().file_offset + kTlogTimestampSize + whole.back().frame.size() == cut;
    if (at_boundary) {
      EXPECT_TRUE(r.errors.empty()) << "cut " << cut;
    } else {
      ASSERT_EQ(r.errors.size(), 1U) << "cut " << cut;
      const std::uint64_t tail_start =
          whole.empty() ? 0 : whole.back().file_offset + kTlogTimestampSize + whole.back().frame.size();
      EXPECT_EQ(r.errors[0].offset, tail_start) << "cut " << cut;
      EXPECT_EQ(r.errors[0].file, "test.tlog");
      EXPECT_EQ(r.stats.bytes_skipped, cut - tail_start) << "cut " << cut;
    }
  }
}

TEST(TlogReader, CorruptionAtEveryOffsetLosesOnlyTheDamagedRecord) {
  std::vector<Expected> expected;
  const auto clean = vector_tlog(&expected);
  for (std::size_t i = 0; i < clean.size(); ++i) {
    std::size_t hit = 0;
    while (!(expected[hit].file_offset <= i &&
             i < expected[hit].file_offset + kTlogTimestampSize + expected[hit].frame.size())) {
      ++hit;
    }
    const bool in_timestamp = i < expected[hit].file_offset + kTlogTimestampSize;
    for (const std::uint8_t mask : {0x01, 0xFF}) {
      auto bytes = clean;
      bytes[i] ^= mask;
      const Read r = read_all(bytes);
      if (in_timestamp) {
        // No CRC covers the timestamp: the record comes through with the damaged time, and a time
        // that now goes back (this record's, or the next one's) is the one problem.
        ASSERT_EQ(r.records.size(), expected.size()) << i;
        EXPECT_NE(r.records[hit].timestamp_us, expected[hit].timestamp_us);
        ASSERT_LE(r.errors.size(), 1U) << i;
        for (const auto& e : r.errors) EXPECT_EQ(e.field, "tlog.record.timestamp") << i;
        continue;
      }
      std::vector<Expected> want = expected;
      want.erase(want.begin() + static_cast<std::ptrdiff_t>(hit));
      std::vector<Expected> checked;
      for (const auto& rec : r.records) {
        if (rec.file_offset != expected[hit].file_offset) checked.push_back(rec);
      }
      EXPECT_EQ(checked, want) << "byte " << i << " ^ " << int(mask);
      ASSERT_LE(r.errors.size(), 1U) << i;
      if (!r.errors.empty()) {
        EXPECT_EQ(r.errors[0].offset, expected[hit].file_offset) << i;
        EXPECT_EQ(r.errors[0].record, hit) << i;
      }
    }
  }
}

TEST(TlogReader, GarbageBetweenRecordsIsSkippedWithItsOffset) {
  std::vector<Expected> expected;
  auto bytes = vector_tlog(&expected);
  const std::size_t at = expected[5].file_offset;
  const std::vector<std::uint8_t> garbage = {0xFD, 0x01, 0x02, 0xFE, 0x33, 0x00,
                                             0xFD, 0xFD, 0x10, 0x20, 0x30};
  bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), garbage.begin(), garbage.end());
  const Read r = read_all(bytes);
  ASSERT_EQ(r.records.size(), expected.size());
  ASSERT_EQ(r.errors.size(), 1U);
  EXPECT_EQ(r.errors[0].offset, at);
  EXPECT_EQ(r.stats.bytes_skipped, garbage.size());
  EXPECT_EQ(r.records[5].file_offset, at + garbage.size());
  EXPECT_NE(r.errors[0].what.find("bytes skipped"), std::string::npos) << r.errors[0].what;
}

TEST(TlogReader, PureGarbageIsOneErrorAndNoRecords) {
  std::vector<std::uint8_t> bytes(5000);
  std::uint32_t state = 7;
  for (auto& b : bytes) {
    state = state * 1664525U + 1013904223U;
    b = static_cast<std::uint8_t>(state >> 24);
  }
  const Read r = read_all(bytes);
  EXPECT_LE(r.records.size(), 2U);  // a chance frame of an unknown id at most
  EXPECT_GE(r.errors.size(), 1U);
}

TEST(TlogReader, ResyncRefusesCandidatesWithImplausibleTimestamps) {
  std::vector<Expected> expected;
  auto bytes = vector_tlog(&expected);
  // Damage record 3's frame and give record 4 a timestamp ten days off. Record 4 is then the first
  // resync candidate, and its timestamp is too far from record 2's to be believed.
  bytes[expected[3].file_offset + kTlogTimestampSize + 3] ^= 0xFF;
  const std::uint64_t far = kT0_us + 10ULL * 86400 * 1000000;
  for (int k = 0; k < 8; ++k)
    bytes[expected[4].file_offset + k] = static_cast<std::uint8_t>(far >> (8 * (7 - k)));
  const Read r = read_all(bytes);
  // Records 3 (damaged) and 4 (implausible time after damage) are skipped; 5 onwards come back.
  ASSERT_EQ(r.errors.size(), 1U);
  ASSERT_EQ(r.records.size(), expected.size() - 2);
  EXPECT_EQ(r.records[3].file_offset, expected[5].file_offset);
  TlogReaderOptions wide;
  wide.resync_time_window_s = 30.0 * 86400;
  EXPECT_EQ(read_all(bytes, wide).records.size(), expected.size() - 1);
}

TEST(TlogReader, UnknownIdsAreDeliveredUncheckedBetweenRecords) {
  std::vector<std::uint8_t> bytes;
  std::vector<std::uint8_t> frame;
  FrameHeader h;
  const std::vector<std::uint8_t> payload = {1, 2, 3};
  append_frame(frame, h, 33333, 0, payload, 3);
  append_tlog_record(bytes, kT0_us, frame);
  append_tlog_record(bytes, kT0_us + 1, section_1_9_vectors()[8].bytes);
  append_tlog_record(bytes, kT0_us + 2, frame);
  const Read r = read_all(bytes);
  ASSERT_EQ(r.records.size(), 3U);
  EXPECT_TRUE(r.errors.empty());
  EXPECT_EQ(r.stats.unknown_id_frames, 2U);
}

TEST(TlogReader, SignedFramesAreReadWhole) {
  std::vector<std::uint8_t> bytes;
  FrameHeader h = section_1_9_vectors()[8].header;
  h.signature = std::array<std::uint8_t, kSignatureSize>{0xFD, 0xFE, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
  append_tlog_record(bytes, kT0_us, encode(section_1_9_vectors()[8].message, h));
  append_tlog_record(bytes, kT0_us + 1, section_1_9_vectors()[0].bytes);
  const Read r = read_all(bytes);
  ASSERT_EQ(r.records.size(), 2U);
  EXPECT_EQ(r.stats.signed_frames, 1U);
  EXPECT_TRUE(r.errors.empty());
}

TEST(TlogReader, RecognisesTlogsAndNotOtherFiles) {
  const auto bytes = vector_tlog();
  EXPECT_TRUE(TlogReader::recognises(bytes));
  EXPECT_TRUE(TlogReader::recognises(std::span(bytes).first(12)));
  EXPECT_FALSE(TlogReader::recognises(std::span(bytes).first(8)));
  auto bad = bytes;
  bad[8 + 20] ^= 0xFF;  // the first frame's CRC
  EXPECT_FALSE(TlogReader::recognises(bad));
  // A Ping Viewer log starts with a u32 length and UTF-16 text.
  const std::vector<std::uint8_t> ping = {0, 0, 0, 0x38, 0, 'P', 0, 'i', 0, 'n', 0, 'g'};
  EXPECT_FALSE(TlogReader::recognises(ping));
}

TEST(TlogReader, InvalidOptionsAndMissingFilesFailToOpen) {
  TlogReaderOptions bad;
  bad.chunk_size = 10;
  bad.resync_time_window_s = 0;
  const auto r = TlogReader::open_memory({}, "x.tlog", bad);
  ASSERT_FALSE(r);
  EXPECT_NE(r.error().what.find("chunk_size"), std::string::npos);
  EXPECT_NE(r.error().what.find("resync_time_window_s"), std::string::npos);
  EXPECT_EQ(validate(TlogReaderOptions{}).size(), 0U);
  EXPECT_FALSE(TlogReader::open("/nonexistent/dir/x.tlog"));
}

}  // namespace
}  // namespace pipescan::io::mavlink
