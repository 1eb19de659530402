// The tuning panel's saved config reads back to the options it was written from (every table it
// holds, compared through options_json), and a written file is a config every command accepts.
#include "pipescan/pipeline/options_toml.h"

#include <gtest/gtest.h>

#include "pipescan/io/config/inspect_options_file.h"
#include "pipescan/io/config/pipeline_config.h"
#include "pipescan/pipeline/options_json.h"

namespace pipescan::pipeline {
namespace {

InspectionOptions changed() {
  InspectionOptions o;
  o.ranges.detector = core::Detector::Paper;
  o.ranges.paper.edge_threshold = 123.456789;
  o.ranges.first_return.gate_m = 0.0345;
  o.ranges.filter_enabled = true;
  o.tracker.gap_s = 2.5;
  o.timeline.nav.causal = true;
  o.fit.bins = 36;
  o.defects.constriction_area_loss_pct = 7.25;
  o.defects.grade_limits_pct = {4, 9, 19, 29};
  o.sections.min_points = 17;
  return o;
}

TEST(OptionsToml, ReadsBackToTheSameOptions) {
  const InspectionOptions written = changed();
  const std::string text = options_toml(written);
  const auto file = io::ConfigFile::parse(text, "tuned.toml");
  ASSERT_TRUE(file) << io::to_string(file.error()) << "\n" << text;
  InspectionOptions read;
  auto problems = io::read_pipeline_options(*file, read.ranges, read.tracker, read.timeline.nav);
  const auto inspect = io::read_inspect_options(
      *file, {read.centre_smoothing, read.sections, read.fit, read.base, read.defects}, 2 * read.radius_m);
  problems.insert(problems.end(), inspect.begin(), inspect.end());
  EXPECT_TRUE(problems.empty()) << problems.front() << "\n" << text;
  const auto a = options_json(written)["stages"], b = options_json(read)["stages"];
  EXPECT_EQ(a["ranges"], b["ranges"]);
  EXPECT_EQ(a["inspect"], b["inspect"]);
  EXPECT_EQ(a["track"]["gap_s"], b["track"]["gap_s"]);
  EXPECT_EQ(a["track"]["causal"], b["track"]["causal"]);
  EXPECT_EQ(text.find("[track.estimator]"), std::string::npos) << "the tuned estimator is not pinned";
}

}  // namespace
}  // namespace pipescan::pipeline
