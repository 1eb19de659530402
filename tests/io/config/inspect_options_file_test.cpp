// read_inspect_options: every key of the four [inspect...] tables lands in its field, the base
// diameter's polygon follows the fit's bins, and wrong types, negative counts, unknown keys, a
// grade table of the wrong length and values a stage's validate() rejects are reported with the
// table and key, leaving nothing half-read unreported.
#include "pipescan/io/config/inspect_options_file.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace pipescan::io {
namespace {

struct Stages {
  core::CentreSmootherOptions smoothing;
  core::SectionBuilderOptions sections;
  core::SectionFitOptions fit;
  core::BaseDiameterOptions base;
  core::DefectDetectorOptions defects;
  std::vector<std::string> read(const std::string& text) {
    const auto file = ConfigFile::parse(text, "inspect.toml");
    EXPECT_TRUE(file);
    if (!file) return {"unparsed"};
    return read_inspect_options(*file, {smoothing, sections, fit, base, defects}, 0.46);
  }
};

bool mentions(const std::vector<std::string>& errors, const std::string& text) {
  for (const auto& e : errors)
    if (e.find(text) != std::string::npos) return true;
  return false;
}

TEST(InspectOptionsFile, ReadsEveryKeyOfTheFourTables) {
  Stages s;
  const auto errors = s.read(R"(
[inspect.sections]
window_rad = 3.0
stride_rad = 1.0
min_points = 30
max_gap_rad = 0.6
max_centre_gap_fraction = 0.3
max_ping_gap_s = 2.0
[inspect.section_fit]
bins = 36
max_radius_error_fraction = 0.3
tukey_c = 3.5
residual_scale_floor_m = 0.003
gross_outlier_fraction = 0.4
iterations = 12
convergence_m = 0.0
inward_support_points = 4
max_residual_fraction = 0.1
debias_axes = false
min_inlier_fraction = 0.5
[inspect.base_diameter]
use_clean_sections = false
min_clean_sections = 4
max_ovality_pct = 1.5
max_diameter_deviation_pct = 3.0
max_inward_fraction = 0.02
[inspect.defects]
constriction_area_loss_pct = 6.0
constriction_deflection_pct = 4.0
constriction_min_length_m = 0.25
elliptical_ovality_pct = 2.5
elliptical_min_length_m = 0.4
elliptical_lobe_asymmetry = 0.5
inward_min_depth_pct = 3.0
inward_noise_sigmas = 5.0
merge_gap_m = 0.2
grade_limits_pct = [4, 8, 16, 32]
)");
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(s.sections.window_rad, 3.0);
  EXPECT_EQ(s.sections.stride_rad, 1.0);
  EXPECT_EQ(s.sections.min_points, 30u);
  EXPECT_EQ(s.sections.max_gap_rad, 0.6);
  EXPECT_EQ(s.sections.max_centre_gap_fraction, 0.3);
  EXPECT_EQ(s.sections.max_ping_gap_s, 2.0);
  EXPECT_EQ(s.fit.bins, 36u);
  EXPECT_EQ(s.fit.max_radius_error_fraction, 0.3);
  EXPECT_EQ(s.fit.tukey_c, 3.5);
  EXPECT_EQ(s.fit.residual_scale_floor_m, 0.003);
  EXPECT_EQ(s.fit.gross_outlier_fraction, 0.4);
  EXPECT_EQ(s.fit.iterations, 12);
  EXPECT_EQ(s.fit.convergence_m, 0.0);
  EXPECT_EQ(s.fit.inward_support_points, 4u);
  EXPECT_EQ(s.fit.max_residual_fraction, 0.1);
  EXPECT_FALSE(s.fit.debias_axes);
  EXPECT_EQ(s.fit.min_inlier_fraction, 0.5);
  EXPECT_FALSE(s.base.use_clean_sections);
  EXPECT_EQ(s.base.min_clean_sections, 4u);
  EXPECT_EQ(s.base.max_ovality_pct, 1.5);
  EXPECT_EQ(s.base.max_diameter_deviation_pct, 3.0);
  EXPECT_EQ(s.base.max_inward_fraction, 0.02);
  EXPECT_EQ(s.base.bins, 36u) << "the base polygon follows the fit's bins";
  EXPECT_EQ(s.fit.nominal_diameter_m, 0.46) << "the pipe's, not a key";
  EXPECT_EQ(s.base.nominal_diameter_m, 0.46);
  EXPECT_EQ(s.defects.constriction_area_loss_pct, 6.0);
  EXPECT_EQ(s.defects.constriction_deflection_pct, 4.0);
  EXPECT_EQ(s.defects.constriction_min_length_m, 0.25);
  EXPECT_EQ(s.defects.elliptical_ovality_pct, 2.5);
  EXPECT_EQ(s.defects.elliptical_min_length_m, 0.4);
  EXPECT_EQ(s.defects.elliptical_lobe_asymmetry, 0.5);
  EXPECT_EQ(s.defects.inward_min_depth_pct, 3.0);
  EXPECT_EQ(s.defects.inward_noise_sigmas, 5.0);
  EXPECT_EQ(s.defects.merge_gap_m, 0.2);
  EXPECT_EQ(s.defects.grade_limits_pct, (std::array<double, 4>{4, 8, 16, 32}));
}

TEST(InspectOptionsFile, AnEmptyConfigKeepsTheDefaults) {
  Stages s;
  EXPECT_TRUE(s.read("").empty());
  EXPECT_EQ(s.fit.bins, core::SectionFitOptions{}.bins);
  EXPECT_EQ(s.defects.grade_limits_pct, core::DefectDetectorOptions{}.grade_limits_pct);
}

TEST(InspectOptionsFile, ReportsTypesCountsUnknownKeysGradesAndRules) {
  Stages s;
  const auto errors = s.read(R"(
[inspect.sections]
min_points = -3
[inspect.section_fit]
bins = 30
tukey = 4.0
iterations = 2.5
inward_support_points = 3.0
[inspect.base_diameter]
use_clean_sections = "yes"
[inspect.defects]
grade_limits_pct = [5, 10, 20]
merge_gap_m = -1.0
)");
  EXPECT_TRUE(mentions(errors, "inspect.sections.min_points = -3: expected a non-negative integer"));
  EXPECT_TRUE(mentions(errors, "SectionFitOptions::bins = 30")) << "a multiple of 4";
  EXPECT_TRUE(mentions(errors, "inspect.section_fit.tukey: unknown key"));
  EXPECT_TRUE(mentions(errors, "inspect.section_fit.inward_support_points: expected a non-negative integer"));
  EXPECT_FALSE(mentions(errors, "BaseDiameterOptions::bins")) << "the fit's bins, reported once";
  EXPECT_TRUE(mentions(errors, "inspect.section_fit.iterations: expected an integer"));
  EXPECT_TRUE(mentions(errors, "inspect.base_diameter.use_clean_sections: expected true or false"));
  EXPECT_TRUE(mentions(errors, "grade_limits_pct: 3 values, expected 4"));
  EXPECT_TRUE(mentions(errors, "merge_gap_m = -1"));
  for (const auto& e : errors) EXPECT_NE(e.find("inspect.toml"), std::string::npos) << e;
}

}  // namespace
}  // namespace pipescan::io
