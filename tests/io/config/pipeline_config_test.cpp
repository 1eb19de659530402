// unknown_pipeline_tables: a table no reader reads (a misspelt one) is an error naming its line;
// every table the range, track and inspect readers read is known.
#include "pipescan/io/config/pipeline_config.h"

#include <gtest/gtest.h>

#include "pipescan/io/config/inspect_options_file.h"
#include "pipescan/io/config/range_options_file.h"
#include "pipescan/io/config/track_options_file.h"

namespace pipescan::io {
namespace {

TEST(PipelineTables, EveryTableTheReadersReadIsKnown) {
  // One real key in each table: the readers accept them all, and none is an unknown table.
  const auto file = ConfigFile::parse(
      "[ranges]\ndetector = \"paper\"\n[ranges.paper]\nfirst_bin = 20\n[ranges.cwt]\nmin_snr = 1.0\n"
      "[ranges.threshold]\nthreshold = 200\n[ranges.strongest]\nmin_range_m = 0.03\n"
      "[ranges.first_return]\nacquire_threshold = 4.0\n[ranges.filter]\nprocess_variance_m2 = 1.0\n"
      "[track]\ngap_s = 1.0\n[track.ping360]\nx_m = 0.1\n[track.ping1d]\nx_m = 0.1\n"
      "[track.circle_fit]\nwindow_points = 80\n[track.estimator]\nfit_every_updates = 2\n"
      "point_update_window_radius_fraction = 0.05\n"
      "[inspect.sections]\nmin_points = 24\n[inspect.section_fit]\nbins = 36\n"
      "[inspect.base_diameter]\nmin_clean_sections = 5\n[inspect.defects]\nmerge_gap_m = 0.5\n",
      "all.toml");
  ASSERT_TRUE(file);
  EXPECT_TRUE(unknown_pipeline_tables(*file).empty());
  core::RangeExtractorOptions ranges;
  core::CentreTrackerOptions tracker;
  timeline::NavInterpolatorOptions nav;
  const auto range_errors = read_range_options(*file, ranges);
  const auto track_errors = read_track_options(*file, tracker, nav);
  EXPECT_TRUE(range_errors.empty()) << range_errors.front();
  EXPECT_TRUE(track_errors.empty()) << track_errors.front();
  core::CentreSmootherOptions smoothing;
  core::SectionBuilderOptions sections;
  core::SectionFitOptions fit;
  core::BaseDiameterOptions base;
  core::DefectDetectorOptions defects;
  const auto inspect_errors = read_inspect_options(*file, {smoothing, sections, fit, base, defects}, 0.46);
  EXPECT_TRUE(inspect_errors.empty()) << inspect_errors.front();
  EXPECT_EQ(fit.bins, 36u);
  EXPECT_EQ(tracker.estimator.fit_every_updates, 2);
  EXPECT_EQ(tracker.estimator.point_update_window_radius_fraction, 0.05);
}

TEST(PipelineTables, AMisspeltTableOrATopLevelKeyIsNamedWithItsLine) {
  const auto file =
      ConfigFile::parse("speed = 1500\n[track.estimator.circle_fit]\nwindow_points = 40\n", "typo.toml");
  ASSERT_TRUE(file);
  const auto errors = unknown_pipeline_tables(*file);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("typo.toml:3: [track.estimator.circle_fit]: unknown table (known: ranges,"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("typo.toml:1: [top level]: unknown table"), std::string::npos) << errors[1];
}

}  // namespace
}  // namespace pipescan::io
