// The field-list reader: every key of every table reads into its field, nested tables and unknown
// keys are handled, derived fields are not keys; and docs/formats.md's key table names every key
// of every table (one row a table), so the reference cannot drift from the code.
#include "pipescan/io/config/options_reader.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "pipescan/core/centre/centre_tracker.h"
#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/centre_smoother.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/io/timeline/nav_interpolator.h"

namespace pipescan::io {
namespace {

// Table name -> its keys, from the field lists.
class KeyCollector {
 public:
  KeyCollector(std::string table, std::map<std::string, std::vector<std::string>>& keys)
      : table_(std::move(table)), keys_(keys) {
    keys_[table_];
  }
  template <class T>
  void operator()(std::string_view key, T&) {
    keys_[table_].emplace_back(key);
  }
  template <class T>
  void derived(std::string_view, T&) {}
  template <class S>
  void table(std::string_view name, S& nested) {
    KeyCollector c(table_ + "." + std::string(name), keys_);
    visit_fields(c, nested);
  }

 private:
  std::string table_;
  std::map<std::string, std::vector<std::string>>& keys_;
};

std::map<std::string, std::vector<std::string>> all_keys() {
  std::map<std::string, std::vector<std::string>> keys;
  auto add = [&keys](const char* table, auto options) {
    KeyCollector c(table, keys);
    visit_fields(c, options);
  };
  add("ranges", core::RangeExtractorOptions{});
  add("track", core::CentreTrackerOptions{});
  add("track", timeline::NavInterpolatorOptions{});  // [track] holds the interpolation's keys too
  add("inspect.centre_smoothing", core::CentreSmootherOptions{});
  add("inspect.sections", core::SectionBuilderOptions{});
  add("inspect.section_fit", core::SectionFitOptions{});
  add("inspect.base_diameter", core::BaseDiameterOptions{});
  add("inspect.defects", core::DefectDetectorOptions{});
  return keys;
}

TEST(OptionsKeys, TheDocsKeyTableNamesEveryKeyOfEveryTable) {
  std::ifstream in(std::filesystem::path(PIPESCAN_SOURCE_DIR) / "docs" / "formats.md");
  ASSERT_TRUE(in);
  std::map<std::string, std::string> rows;  // table -> its row
  for (std::string line; std::getline(in, line);) {
    const std::string head = "| `[";
    if (line.rfind(head, 0) != 0) continue;
    const auto end = line.find("]`", head.size());
    if (end != std::string::npos) rows[line.substr(head.size(), end - head.size())] = line;
  }
  std::size_t keys_checked = 0;
  for (const auto& [table, keys] : all_keys()) {
    ASSERT_TRUE(rows.count(table)) << "docs/formats.md has no row for [" << table << "]";
    for (const auto& key : keys) {
      EXPECT_NE(rows[table].find("`" + key + "`"), std::string::npos) << "[" << table << "] " << key;
      ++keys_checked;
    }
  }
  EXPECT_GT(keys_checked, 100u);
}

TEST(OptionsReader, ReadsNestedTablesValidatesLeavesAndRefusesUnknownKeys) {
  auto file = ConfigFile::parse(
      "[ranges]\ndetector = \"paper\"\nfilter_enabled = true\n"
      "[ranges.paper]\nfirst_bin = 30\n"
      "[ranges.first_return]\ngate_m = 0.05\nnot_a_key = 1\n"
      "[ranges.threshold]\nthreshold = -5\n",
      "t.toml");
  ASSERT_TRUE(file);
  core::RangeExtractorOptions o;
  std::vector<std::string> errors;
  OptionsReader::read_table(*file, "ranges", o, errors);
  EXPECT_EQ(o.detector, core::Detector::Paper);
  EXPECT_TRUE(o.filter_enabled);
  EXPECT_EQ(o.paper.first_bin, 30);
  EXPECT_DOUBLE_EQ(o.first_return.gate_m, 0.05);
  ASSERT_EQ(errors.size(), 2u);
  // In the field list's order: [ranges.threshold] before [ranges.first_return].
  EXPECT_NE(errors[0].find("t.toml: [ranges.threshold] ThresholdDetectorOptions::threshold = -5"),
            std::string::npos)
      << errors[0];
  EXPECT_NE(errors[1].find("t.toml:8: ranges.first_return.not_a_key: unknown key"), std::string::npos)
      << errors[1];
}

TEST(OptionsReader, DerivedFieldsAreNotKeysAndArraysHaveTheirLength) {
  auto file = ConfigFile::parse(
      "[inspect.section_fit]\nnominal_diameter_m = 0.5\n[inspect.defects]\ngrade_limits_pct = [1, 2]\n",
      "d.toml");
  ASSERT_TRUE(file);
  core::SectionFitOptions fit;
  core::DefectDetectorOptions defects;
  std::vector<std::string> errors;
  OptionsReader::read_table(*file, "inspect.section_fit", fit, errors);
  OptionsReader::read_table(*file, "inspect.defects", defects, errors);
  EXPECT_FALSE(fit.nominal_diameter_m);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_NE(errors[0].find("nominal_diameter_m: unknown key"), std::string::npos) << errors[0];
  EXPECT_NE(errors[1].find("grade_limits_pct: 2 values, expected 4"), std::string::npos) << errors[1];
}

// [track]'s tables are read without their rules (the caller checks them after the command line), and
// an optional number is off only at 0: a negative one stays for validate() to refuse.
TEST(OptionsReader, TrackTablesAreCheckedByTheCallerAndOptionalNumbersOffOnlyAtZero) {
  auto file = ConfigFile::parse(
      "[track.circle_fit]\nmax_age_s = -2.0\n[track.estimator]\nfit_every_updates = 0\n", "t.toml");
  ASSERT_TRUE(file);
  core::CentreTrackerOptions tracker;
  timeline::NavInterpolatorOptions nav;
  std::vector<std::string> errors;
  OptionsReader reader(*file, "track", false);
  visit_fields(reader, tracker);
  visit_fields(reader, nav);
  reader.finish(tracker, errors);
  EXPECT_TRUE(errors.empty()) << errors.front();
  ASSERT_TRUE(tracker.estimator.circle_fit.max_age_s);
  EXPECT_EQ(*tracker.estimator.circle_fit.max_age_s, -2.0);
  EXPECT_FALSE(core::validate(tracker).empty());
  auto off = ConfigFile::parse("[track.circle_fit]\nmax_age_s = 0\n", "o.toml");
  ASSERT_TRUE(off);
  OptionsReader::read_table(*off, "track.circle_fit", tracker.estimator.circle_fit, errors, false);
  EXPECT_FALSE(tracker.estimator.circle_fit.max_age_s);
}

}  // namespace
}  // namespace pipescan::io
