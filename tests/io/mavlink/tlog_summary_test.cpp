// summarize_tlog over a tlog written here: counts, names, sources, times, depth range, problems.
#include "pipescan/io/mavlink/tlog_summary.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipescan/io/mavlink/tlog_writer.h"
#include "test_vectors.h"

namespace pipescan::io::mavlink {
namespace {

constexpr std::uint64_t kT0_us = 1'700'000'000'000'000ULL;

TEST(TlogSummary, SummarisesAWrittenDive) {
  const auto dir = std::filesystem::temp_directory_path() / "pipescan_tlog_summary_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "dive.tlog";
  std::vector<std::uint8_t> bytes;
  const auto vectors = testing::section_1_9_vectors();
  FrameHeader vehicle = testing::vehicle(0);
  std::uint64_t t = kT0_us;
  // A 10 s dive: pressure from 1013.25 hPa (surface) down and back; ATTITUDE and heartbeats.
  for (int i = 0; i <= 100; ++i, t += 100'000) {
    ScaledPressure2 p;
    p.press_abs = static_cast<float>(1013.25 + 100.0 * (i <= 50 ? i : 100 - i) / 50.0);  // up to +100 hPa
    append_tlog_record(bytes, t, encode(p, vehicle));
    append_tlog_record(bytes, t, encode(Attitude{}, vehicle));
    if (i % 10 == 0) {
      append_tlog_record(bytes, t, vectors[1].bytes);  // ArduSub heartbeat
      append_tlog_record(bytes, t, vectors[0].bytes);  // GCS heartbeat
    }
  }
  append_tlog_record(bytes, t, vectors[11].bytes);  // STATUSTEXT "Hello"
  const std::size_t damaged_at = bytes.size();
  append_tlog_record(bytes, t, vectors[8].bytes);
  bytes[damaged_at + 8 + 12] ^= 0xFF;  // a payload byte of that ATTITUDE
  {
    std::ofstream out(path, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  const auto s = summarize_tlog(path);
  ASSERT_TRUE(s) << to_string(s.error());
  EXPECT_EQ(s->messages.at(msgid::kScaledPressure2).count, 101U);
  EXPECT_EQ(s->messages.at(msgid::kScaledPressure2).name, "SCALED_PRESSURE2");
  EXPECT_EQ(s->messages.at(msgid::kAttitude).count, 101U);
  EXPECT_EQ(s->messages.at(msgid::kHeartbeat).count, 22U);
  EXPECT_EQ(s->messages.at(msgid::kStatustext).count, 1U);
  EXPECT_EQ((s->sources.at({1, 1})), 101U * 2 + 11 + 1);
  EXPECT_EQ((s->sources.at({255, 190})), 11U);
  EXPECT_DOUBLE_EQ(*s->first_t_s, 1'700'000'000.0);
  EXPECT_NEAR(s->duration_s, 10.1, 1e-6);
  ASSERT_EQ(s->problems_total, 1U);
  EXPECT_EQ(s->problems[0].offset, damaged_at);
  EXPECT_EQ(s->problems[0].field, "mavlink.frame.checksum");
  ASSERT_TRUE(s->vehicle_heartbeat);
  EXPECT_EQ(s->vehicle_heartbeat->custom_mode, sub_mode::kAltHold);
  EXPECT_EQ(s->depth_samples, 101U);
  EXPECT_NEAR(*s->depth_min_m, 0.0, 1e-3);
  // 100 hPa = 10 000 Pa: 1.0228 m in fresh water (telemetry_units_test has the hand computation).
  EXPECT_NEAR(*s->depth_max_m, 1.022784566677962, 1e-4);
  EXPECT_EQ(s->attitude_samples, 101U);
  ASSERT_EQ(s->statustexts.size(), 1U);
  EXPECT_EQ(s->statustexts[0].text, "Hello");
  EXPECT_EQ(s->stats.file_size, bytes.size());
  std::filesystem::remove_all(dir);
}

TEST(TlogSummary, MissingFileFails) { EXPECT_FALSE(summarize_tlog("/nonexistent/dir/x.tlog")); }

}  // namespace
}  // namespace pipescan::io::mavlink
