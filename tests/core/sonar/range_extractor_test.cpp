// RangeExtractor: detector selection by name, mapping, filtering across pings.
#include "pipescan/core/sonar/range_extractor.h"

#include <gtest/gtest.h>

#include "synthetic_profiles.h"

namespace pipescan::core {
namespace {

using testing::generate_profile;
using testing::make_profile;

std::vector<std::uint8_t> step(std::size_t at) {
  std::vector<std::uint8_t> v(666, 10);
  for (std::size_t i = at; i < v.size(); ++i) v[i] = 210;
  return v;
}

TEST(RangeExtractor, DetectorNamesRoundTrip) {
  for (Detector d : kAllDetectors) {
    EXPECT_EQ(parse_detector(to_string(d)), d);
  }
  EXPECT_EQ(to_string(Detector::Cwt), "cwt");
  EXPECT_EQ(to_string(Detector::FirstReturn), "first_return");
  EXPECT_FALSE(parse_detector("kalman"));
}

TEST(RangeExtractor, EveryDetectorFindsACleanWall) {
  const auto samples = step(300);
  for (Detector d : kAllDetectors) {
    RangeExtractorOptions o;
    o.detector = d;
    o.mapping = BinMapping::EdgeCentre;
    o.filter_enabled = false;
    RangeExtractor extractor(o);
    // first_return reports a return once a second ping has it too.
    if (d == Detector::FirstReturn) extractor.process(make_profile(samples));
    const RangeEstimate e = extractor.process(make_profile(samples));
    ASSERT_TRUE(e.detection.ok()) << to_string(d);
    EXPECT_NEAR(*e.detection.bin, 300.0, 2.0) << to_string(d);
    EXPECT_EQ(e.filtered_range_m, e.detection.range_m);
  }
}

// The A-scan's stages: first_return's candidates hold the wall it picks, the threshold lies above the
// floor, the paper's edge response crosses its threshold at the wall; taking them leaves the track be.
TEST(RangeExtractor, StagesShowWhatTheDetectorSawWithoutTouchingItsTrack) {
  const auto samples = step(300);
  RangeExtractor fr{RangeExtractorOptions{}};
  const DetectorStages s = fr.stages(make_profile(samples));
  ASSERT_FALSE(s.smoothed.empty());
  EXPECT_EQ(s.smoothed.size(), s.floor.size());
  EXPECT_EQ(s.smoothed.size(), samples.size() - s.start);
  ASSERT_FALSE(s.candidate_bins.empty());
  EXPECT_NEAR(s.candidate_bins.front(), 300.0, 2.0);
  for (std::size_t i = 0; i < s.floor.size(); ++i) EXPECT_GE(s.threshold[i], s.floor[i]);
  EXPECT_FALSE(fr.state().first_return.track_m);
  RangeExtractorOptions paper;
  paper.detector = Detector::Paper;
  RangeExtractor pe(paper);
  const DetectorStages p = pe.stages(make_profile(samples));
  ASSERT_FALSE(p.response.empty());
  const auto peak = std::max_element(p.response.begin(), p.response.end());
  EXPECT_GT(*peak, p.response_threshold);
  EXPECT_NEAR(static_cast<double>(p.response_start + (peak - p.response.begin())), 300.0, 20.0);
}

TEST(RangeExtractor, DefaultsAreFirstReturnWithoutFilterAndThePublishedPipelineIsThePaper) {
  const RangeExtractorOptions o;
  EXPECT_EQ(o.detector, Detector::FirstReturn);
  EXPECT_EQ(o.mapping, BinMapping::EdgeCentre);
  EXPECT_FALSE(o.filter_enabled);
  const RangeExtractorOptions paper = published_pipeline_options();
  EXPECT_EQ(paper.detector, Detector::Paper);
  EXPECT_EQ(paper.mapping, BinMapping::Published);
  EXPECT_TRUE(paper.filter_enabled);
  EXPECT_EQ(paper.filter.measurement_variance_m2, 5.0);
  EXPECT_EQ(paper.paper.edge_threshold, 150.0);
}

TEST(RangeExtractor, FilterSmoothsAndSkipsInvalidPings) {
  RangeExtractor extractor(published_pipeline_options());
  const auto wall = step(300);
  const SonarProfile p = make_profile(wall);
  const RangeEstimate first = extractor.process(p);
  ASSERT_TRUE(first.detection.ok());
  EXPECT_DOUBLE_EQ(*first.filtered_range_m, *first.detection.range_m / 6.0);
  const RangeFilterState before = extractor.filter_state();
  const std::vector<std::uint8_t> zeros(666, 0);
  const RangeEstimate bad = extractor.process(make_profile(zeros));
  EXPECT_EQ(bad.detection.status, RangeStatus::BadProfile);
  EXPECT_FALSE(bad.filtered_range_m);
  EXPECT_EQ(extractor.filter_state(), before);
  const auto d = extractor.diagnostics();
  EXPECT_EQ(d.profiles, 2u);
  EXPECT_EQ(d.ok, 1u);
  EXPECT_EQ(d.bad_profile, 1u);
}

TEST(RangeExtractor, RestoreFilterReplaysASeek) {
  RangeExtractor extractor(published_pipeline_options());
  std::vector<std::vector<std::uint8_t>> pings;
  for (std::uint64_t s = 0; s < 20; ++s) pings.push_back(generate_profile("echo", s, 666));
  for (std::size_t i = 0; i < 10; ++i) extractor.process(make_profile(pings[i]));
  const RangeFilterState seek = extractor.filter_state();
  std::vector<std::optional<double>> first;
  for (std::size_t i = 10; i < 20; ++i)
    first.push_back(extractor.process(make_profile(pings[i])).filtered_range_m);
  extractor.restore_filter(seek);
  for (std::size_t i = 10; i < 20; ++i) {
    EXPECT_EQ(extractor.process(make_profile(pings[i])).filtered_range_m, first[i - 10]) << i;
  }
}

TEST(RangeExtractor, NoGrowthForProfilesWithinCapacity) {
  RangeExtractorOptions o;
  for (Detector d : {Detector::Paper, Detector::Cwt, Detector::FirstReturn}) {
    o.detector = d;
    RangeExtractor extractor(o, 1200);
    for (std::uint64_t s = 0; s < 40; ++s) extractor.process(make_profile(generate_profile("echo", s, 1200)));
    EXPECT_EQ(extractor.diagnostics().buffer_growths, 0u) << to_string(d);
    EXPECT_EQ(extractor.diagnostics().capacity_samples, 1200u) << to_string(d);
  }
}

TEST(RangeExtractor, InvalidOptionsListEveryProblem) {
  RangeExtractorOptions o;
  o.paper.edge_threshold = -1.0;
  o.filter.initial_variance_m2 = 0.0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 2u);
  EXPECT_EQ(errors[0], "PaperDetectorOptions::edge_threshold = -1: > 0");
  EXPECT_EQ(errors[1], "RangeFilterOptions::initial_variance_m2 = 0: > 0");
  EXPECT_THROW(RangeExtractor{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::core
