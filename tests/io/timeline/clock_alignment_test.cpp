// Clock alignment: the depth/downward-range search recovers a known offset (with and without a
// name-derived candidate), refuses a flat depth record, and the span and file-name rules.
#include "pipescan/io/timeline/clock_alignment.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pipescan::io::timeline {
namespace {

constexpr double kUnixStart = 1717243200.0;

// Vertical wander as the simulator makes it (sum of sinusoids, 4-20 s periods, a few cm).
double height_m(double t) { return 0.02 * std::sin(0.9 * t) + 0.015 * std::sin(0.35 * t + 1.0) + 0.01 * std::sin(1.7 * t); }

// Depth on the Unix clock (telemetry starts 5 s before the sonar log) and the Ping1D range on the log's
// clock, in a level pipe: depth = 2 - h, range = 0.23 + h, small deterministic "noise".
void make_series(double true_offset_s, std::vector<TimedValue>& depth, std::vector<TimedValue>& down, double amp = 1.0) {
  for (int i = 0; i < 45 * 30; ++i) {
    const double t = i / 30.0 - 5.0;  // sonar clock
    depth.push_back({t - true_offset_s, 2.0 - amp * height_m(t) + 0.002 * std::sin(37.0 * i)});
  }
  for (int i = 0; i < 35 * 30; ++i) {
    const double t = i / 30.0;
    down.push_back({t, 0.23 + amp * height_m(t) + 0.003 * std::cos(23.0 * i)});
  }
}

TEST(ClockAlignment, DepthCorrelationFindsTheTelemetryOffset) {
  std::vector<TimedValue> depth, down;
  const double offset = -kUnixStart;
  make_series(offset, depth, down);
  const AlignmentResult a = align_telemetry_by_depth(depth, down, std::nullopt);
  EXPECT_EQ(a.method, AlignmentMethod::DepthCorrelation) << a.message;
  EXPECT_NEAR(a.offset_s, offset, 0.05) << a.message;
  EXPECT_LT(a.score_ratio, 0.3);
}

TEST(ClockAlignment, NameCandidatesNarrowTheSearchToTimeZones) {
  std::vector<TimedValue> depth, down;
  // The log was named at local 14:00:00 in UTC+2 and its first record came 3.2 s later than the name.
  const double offset = -(kUnixStart + 3.2);
  make_series(offset, depth, down);
  const double name_local = kUnixStart + 2 * 3600.0;
  const AlignmentResult a = align_telemetry_by_depth(depth, down, name_local);
  EXPECT_EQ(a.method, AlignmentMethod::DepthCorrelation) << a.message;
  EXPECT_NEAR(a.offset_s, offset, 0.05) << a.message;
}

TEST(ClockAlignment, AFlatDepthRecordIsNotTrusted) {
  std::vector<TimedValue> depth, down;
  make_series(-kUnixStart, depth, down, 0.0);
  const AlignmentResult a = align_telemetry_by_depth(depth, down, std::nullopt);
  EXPECT_EQ(a.method, AlignmentMethod::None) << a.message;
}

TEST(ClockAlignment, TooLittleDataSaysWhy) {
  const AlignmentResult a = align_telemetry_by_depth({{0.0, 1.0}}, {{0.0, 1.0}}, std::nullopt);
  EXPECT_EQ(a.method, AlignmentMethod::None);
  EXPECT_FALSE(a.message.empty());
}

TEST(ClockAlignment, EqualSpansAlignAtTheirStarts) {
  const AlignmentResult a = align_by_span(kUnixStart, kUnixStart + 30.0, 0.0, 29.5);
  EXPECT_EQ(a.method, AlignmentMethod::SpanStart);
  EXPECT_DOUBLE_EQ(a.offset_s, -kUnixStart);
  EXPECT_EQ(align_by_span(kUnixStart, kUnixStart + 600.0, 0.0, 30.0).method, AlignmentMethod::None);
}

TEST(ClockAlignment, FileNamesGiveTheStartDifference) {
  const auto d = name_start_difference_s("20210619-213338492.bin", "20210619-213340000-1.bin");
  ASSERT_TRUE(d.has_value());
  EXPECT_NEAR(*d, 1.508, 1e-6);  // both near 1.6e9 s: doubles resolve 0.24 us there
  EXPECT_FALSE(name_start_difference_s("ping360.bin", "20210619-213340000.bin").has_value());
  const auto local = name_start_local_s("20240601-120000000.bin");
  ASSERT_TRUE(local.has_value());
  EXPECT_DOUBLE_EQ(*local, kUnixStart);
}

TEST(ClockAlignment, BinningAveragesWithinBins) {
  const auto b = bin_series({{0.01, 1.0}, {0.05, 3.0}, {0.12, 5.0}}, 0.1);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_DOUBLE_EQ(b[0].value, 2.0);
  EXPECT_NEAR(b[0].t_s, 0.03, 1e-12);
  EXPECT_DOUBLE_EQ(b[1].value, 5.0);
}

}  // namespace
}  // namespace pipescan::io::timeline
