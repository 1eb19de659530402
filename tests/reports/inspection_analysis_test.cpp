// analyse_inspection on a bundled simulated session: the per-ping records and the sections' profiles
// go to the spool and come back whole (memory flat in the log's length, docs/performance.md).
#include "pipescan/reports/inspection_analysis.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <numeric>

#include "auto_transmit_log.h"

namespace pipescan::reports {
namespace {

const std::filesystem::path kSim = std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";

io::Session bundled_session(const std::string& name) {
  io::Session session;
  const auto dir = kSim / name;
  session.folder = dir;
  session.ping360 = dir / "ping360.bin";
  session.ping1d = dir / "ping1d.bin";
  session.telemetry = dir / "telemetry.tlog";
  return session;
}

// A viewer's cancel: progress answering false stops the run with "cancelled"; true lets it finish.
TEST(InspectionAnalysis, ProgressCanCancelTheRun) {
  const io::Session session = bundled_session("dent_and_constriction");
  pipeline::InspectionOptions options;
  pipeline::apply_session(session, options);
  std::vector<double> seen;
  auto stopped = analyse_inspection(session, options, {}, [&](double f) {
    seen.push_back(f);
    return seen.size() < 2;
  });
  ASSERT_FALSE(stopped);
  EXPECT_NE(stopped.error().what.find("cancelled"), std::string::npos);
  EXPECT_EQ(seen.size(), 2U);
  EXPECT_LT(seen.back(), 0.6);
  auto finished = analyse_inspection(session, options, {}, [](double) { return true; });
  EXPECT_TRUE(finished);
}

TEST(InspectionAnalysis, SpoolsPingsAndSectionProfilesAndReadsThemBackWhole) {
  const io::Session session = bundled_session("dent_and_constriction");
  pipeline::InspectionOptions options;
  pipeline::apply_session(session, options);
  auto result = analyse_inspection(session, options);
  ASSERT_TRUE(result) << io::to_string(result.error());
  // All the pings, in time order.
  EXPECT_EQ(result->pings.size(), 901u);
  double last_t = -INFINITY;
  std::size_t seen = 0, with_range = 0;
  result->pings.for_each([&](const PingRecord& p) {
    EXPECT_GE(p.t_s, last_t);
    last_t = p.t_s;
    ++seen;
    with_range += std::isfinite(p.range_m) ? 1 : 0;
  });
  EXPECT_EQ(seen, 901u);
  EXPECT_GT(with_range, 880u);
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

// Without the figures' data (inspect) the analysis is the same, to the last bit: only the waterfall
// and the kept sweeps are left empty.
TEST(InspectionAnalysis, WithoutFigureDataTheAnalysisIsTheSame) {
  const io::Session session = bundled_session("dent_and_constriction");
  pipeline::InspectionOptions options;
  pipeline::apply_session(session, options);
  FigureDataOptions no_figures;
  no_figures.enabled = false;
  auto a = analyse_inspection(session, options);
  auto b = analyse_inspection(session, options, no_figures);
  ASSERT_TRUE(a && b);
  EXPECT_FALSE(a->sweeps.empty());
  EXPECT_TRUE(b->sweeps.empty());
  EXPECT_GT(std::count_if(a->waterfall.cells.begin(), a->waterfall.cells.end(),
                          [](float v) { return std::isfinite(v); }),
            1000);
  EXPECT_EQ(std::count_if(b->waterfall.cells.begin(), b->waterfall.cells.end(),
                          [](float v) { return std::isfinite(v); }),
            0);
  ASSERT_EQ(a->pings.size(), b->pings.size());
  static_assert(sizeof(PingRecord) == sizeof(double) + 18 * sizeof(float),
                "no padding: memcmp sees fields only");
  for (std::size_t k = 0; k < a->pings.size(); ++k) {
    const PingRecord p = a->pings[k], q = b->pings[k];
    ASSERT_EQ(std::memcmp(&p, &q, sizeof p), 0) << "ping " << k;
  }
  ASSERT_EQ(a->sections.size(), b->sections.size());
  for (std::size_t k = 0; k < a->sections.size(); ++k) {
    const SectionRecord s = a->section(k), t = b->section(k);
    EXPECT_EQ(s.fit.d_mean_m, t.fit.d_mean_m) << k;
    EXPECT_EQ(s.fit.ovality_pct, t.fit.ovality_pct) << k;
    EXPECT_EQ(s.fit.radius_m, t.fit.radius_m) << k;
  }
  EXPECT_EQ(a->defects.size(), b->defects.size());
}

// An auto-transmit log (auto_device_data 2301) fills the report's waterfall as a device_data log
// does: its first pass sizes the grid from both messages (it read 2300 only, leaving it empty).
TEST(InspectionAnalysis, AutoTransmitLogFillsTheWaterfall) {
  const auto dir = std::filesystem::temp_directory_path() / "pipescan_analysis_2301";
  std::filesystem::create_directories(dir);
  io::Session session = bundled_session("straight_clean");
  const auto original = *session.ping360;
  session.ping360 = dir / "ping360_auto.bin";
  ASSERT_GT(test::write_auto_transmit_copy(original, *session.ping360), 400u);
  pipeline::InspectionOptions options;
  pipeline::apply_session(session, options);
  auto auto_result = analyse_inspection(session, options);
  session.ping360 = original;
  pipeline::apply_session(session, options);
  auto device_result = analyse_inspection(session, options);
  ASSERT_TRUE(auto_result && device_result);
  auto finite = [](const Waterfall& w) {
    return std::count_if(w.cells.begin(), w.cells.end(), [](float v) { return std::isfinite(v); });
  };
  EXPECT_GT(finite(auto_result->waterfall), 1000);
  EXPECT_EQ(finite(auto_result->waterfall), finite(device_result->waterfall));
  EXPECT_EQ(auto_result->waterfall.max_range_m, device_result->waterfall.max_range_m);
  EXPECT_EQ(auto_result->waterfall.t1_s, device_result->waterfall.t1_s);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pipescan::reports
