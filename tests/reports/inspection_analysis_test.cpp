// analyse_inspection on a bundled simulated session: the per-ping records and the sections' profiles
// go to the spool and come back whole (memory flat in the log's length, docs/performance.md).
#include "pipescan/reports/inspection_analysis.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <numeric>

namespace pipescan::reports {
namespace {

const std::filesystem::path kSim = std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";

TEST(InspectionAnalysis, SpoolsPingsAndSectionProfilesAndReadsThemBackWhole) {
  io::Session session;
  const auto dir = kSim / "dent_and_constriction";
  session.folder = dir;
  session.ping360 = dir / "ping360.bin";
  session.ping1d = dir / "ping1d.bin";
  session.telemetry = dir / "telemetry.tlog";
  InspectionOptions options;
  apply_session(session, options, false);
  auto result = analyse_inspection(session, options);
  ASSERT_TRUE(result) << io::to_string(result.error());
  // All the pings, in time order (451 records of 72 bytes fit the first 64 KiB chunk: in memory).
  EXPECT_EQ(result->pings.size(), 451u);
  double last_t = -INFINITY;
  std::size_t seen = 0, with_range = 0;
  result->pings.for_each([&](const PingRecord& p) {
    EXPECT_GE(p.t_s, last_t);
    last_t = p.t_s;
    ++seen;
    with_range += std::isfinite(p.range_m) ? 1 : 0;
  });
  EXPECT_EQ(seen, 451u);
  EXPECT_GT(with_range, 440u);
  // Summaries hold no profile; section(k) brings it back, and it is the section's own: D_mean is
  // twice the mean of its radial profile.
  ASSERT_GT(result->sections.size(), 5u);
  ASSERT_EQ(result->section_profiles.size(), result->sections.size());
  EXPECT_TRUE(result->section_profiles.on_disk()) << "2.3 KB a section: past the first chunk";
  std::size_t checked = 0;
  for (std::size_t k = 0; k < result->sections.size(); ++k) {
    EXPECT_EQ(result->sections[k].fit.bins, 0u);
    EXPECT_TRUE(result->sections[k].fit.radius_m.empty());
    const SectionRecord s = result->section(k);
    ASSERT_EQ(s.fit.bins, result->section_bins);
    ASSERT_EQ(s.fit.radius_m.size(), result->section_bins);
    if (!s.fit.fitted) continue;
    const double mean_r =
        std::accumulate(s.fit.radius_m.begin(), s.fit.radius_m.end(), 0.0) / static_cast<double>(s.fit.bins);
    EXPECT_NEAR(2.0 * mean_r, s.fit.d_mean_m, 1e-12) << k;
    EXPECT_NEAR(s.fit.deviation_m[5], s.fit.radius_m[5] - s.fit.base.diameter_m / 2, 1e-12) << k;
    ++checked;
  }
  EXPECT_GT(checked, 5u);
}

}  // namespace
}  // namespace pipescan::reports
