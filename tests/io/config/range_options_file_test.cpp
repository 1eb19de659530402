// read_range_options: TOML [ranges.*] sections into core::RangeExtractorOptions.
#include "pipescan/io/config/range_options_file.h"

#include <gtest/gtest.h>

namespace pipescan::io {
namespace {

core::RangeExtractorOptions read(std::string_view text, std::vector<std::string>& errors) {
  auto file = ConfigFile::parse(text, "test.toml");
  EXPECT_TRUE(file.has_value());
  core::RangeExtractorOptions options;
  errors = read_range_options(*file, options);
  return options;
}

TEST(RangeOptionsFile, EmptyConfigKeepsTheDefaults) {
  core::RangeExtractorOptions options;
  EXPECT_TRUE(read_range_options(ConfigFile(), options).empty());
  // The defaults: first_return with the edge_centre mapping (--method paper selects the published one).
  EXPECT_EQ(options.detector, core::Detector::FirstReturn);
  EXPECT_EQ(options.mapping, core::BinMapping::EdgeCentre);
  EXPECT_EQ(options.first_return.acquire_threshold, 4.0);
  EXPECT_EQ(options.first_return.multipath_tolerance_m, 0.01);
  EXPECT_EQ(options.paper.first_bin, 20);
  EXPECT_EQ(options.filter.measurement_variance_m2, 5.0);
}

TEST(RangeOptionsFile, ReadsEverySectionByFieldName) {
  std::vector<std::string> errors;
  const auto o = read(R"(
[ranges]
detector = "cwt"
mapping = "edge_centre"
filter_enabled = false
[ranges.paper]
first_bin = 25
gaussian_sigma_bins = 2.5
edge_window_bins = 11
edge_threshold = 120
[ranges.cwt]
widths_bins = [3, 6, 12]
min_length = 3
noise_percentile = 20
[ranges.threshold]
threshold = 180
min_range_m = 0.05
[ranges.strongest]
min_intensity = 30
[ranges.first_return]
acquire_threshold = 5.0
gate_m = 0.03
gate_prior_sd_m = 0.015
predicted_gated_threshold = 0.75
track = false
multipath_tolerance_m = 0.0
[ranges.filter]
measurement_variance_m2 = 2.0
initial_range_m = 0.23
)",
                      errors);
  EXPECT_TRUE(errors.empty()) << (errors.empty() ? "" : errors[0]);
  EXPECT_EQ(o.detector, core::Detector::Cwt);
  EXPECT_EQ(o.mapping, core::BinMapping::EdgeCentre);
  EXPECT_FALSE(o.filter_enabled);
  EXPECT_EQ(o.paper.first_bin, 25);
  EXPECT_EQ(o.paper.gaussian_sigma_bins, 2.5);
  EXPECT_EQ(o.paper.edge_window_bins, 11);
  EXPECT_EQ(o.paper.edge_threshold, 120.0);
  EXPECT_EQ(o.cwt.widths_bins, (std::vector<double>{3, 6, 12}));
  EXPECT_EQ(o.cwt.min_length, 3);
  EXPECT_EQ(o.cwt.noise_percentile, 20.0);
  EXPECT_EQ(o.threshold.threshold, 180);
  EXPECT_EQ(o.threshold.min_range_m, 0.05);
  EXPECT_EQ(o.strongest.min_intensity, 30);
  EXPECT_EQ(o.filter.measurement_variance_m2, 2.0);
  EXPECT_EQ(o.filter.initial_range_m, 0.23);
  EXPECT_EQ(o.first_return.acquire_threshold, 5.0);
  EXPECT_EQ(o.first_return.gate_m, 0.03);
  EXPECT_EQ(o.first_return.gate_prior_sd_m, 0.015);
  EXPECT_EQ(o.first_return.predicted_gated_threshold, 0.75);
  EXPECT_FALSE(o.first_return.track);
  EXPECT_EQ(o.first_return.multipath_tolerance_m, 0.0);
}

TEST(RangeOptionsFile, ReportsUnknownNamesKeysTypesAndRules) {
  std::vector<std::string> errors;
  read(R"(
[ranges]
detector = "neural"
[ranges.paper]
edge_treshold = 100
edge_window_bins = 1
[ranges.filter]
process_variance_m2 = "big"
)",
       errors);
  ASSERT_EQ(errors.size(), 4u);
  const auto has = [&](std::string_view needle) {
    for (const auto& e : errors) {
      if (e.find(needle) != std::string::npos) return true;
    }
    return false;
  };
  EXPECT_TRUE(has("ranges.detector = \"neural\": not one of the known names"));
  EXPECT_TRUE(has("ranges.paper.edge_treshold: unknown key"));
  EXPECT_TRUE(has("PaperDetectorOptions::edge_window_bins = 1: in [2, 255]"));
  EXPECT_TRUE(has("ranges.filter.process_variance_m2: expected a number"));
}

}  // namespace
}  // namespace pipescan::io
