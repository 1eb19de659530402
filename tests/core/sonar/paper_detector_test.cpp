// PaperDetector against the released numpy/scipy pipeline (fixtures from
// scripts/compare_range_scipy.py fixtures tests/core/sonar/data) and on hand-made edge cases.
#include "pipescan/core/sonar/paper_detector.h"

#include <gtest/gtest.h>

#include <cstdlib>
#include <sstream>

#include "synthetic_profiles.h"

namespace pipescan::core {
namespace {

using testing::data_path;
using testing::generate_profile;
using testing::make_profile;
using testing::read_lines;

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

double hex(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

TEST(PaperDetector, EveryStageMatchesScipyBitForBit) {
  const auto lines = read_lines(data_path("paper_stages.txt"));
  ASSERT_EQ(lines.size() % 5, 0u);
  ASSERT_GE(lines.size(), 5u * 8u);
  PaperDetector detector;
  for (std::size_t c = 0; c < lines.size(); c += 5) {
    const auto head = words(lines[c]);
    const std::string name = head[1] + " " + head[2] + " " + head[3];
    const auto samples = generate_profile(head[1], std::stoull(head[2]), std::stoul(head[3]));
    const PaperStages stages = detector.stages(samples);
    const auto g = words(lines[c + 1]);
    ASSERT_EQ(stages.smoothed.size(), g.size() - 1) << name;
    for (std::size_t i = 1; i < g.size(); ++i) {
      ASSERT_EQ(stages.smoothed[i - 1], std::stoi(g[i])) << name << " g[" << i - 1 << "]";
    }
    const auto d = words(lines[c + 2]);
    ASSERT_EQ(stages.edge_response.size(), d.size() - 1) << name;
    for (std::size_t k = 1; k < d.size(); ++k) {
      ASSERT_EQ(stages.edge_response[k - 1], hex(d[k])) << name << " d[" << k - 1 << "]";
    }
    const auto peak = words(lines[c + 3]);
    const auto range = words(lines[c + 4]);
    const RangeDetection det = detector.detect(make_profile(samples));
    if (peak[1] == "none") {
      EXPECT_FALSE(stages.peak) << name;
      EXPECT_EQ(det.status, RangeStatus::NoReturn) << name;
      EXPECT_FALSE(det.range_m) << name;
    } else {
      ASSERT_TRUE(stages.peak) << name;
      EXPECT_EQ(stages.peak->peak, std::stoul(peak[1])) << name;
      ASSERT_TRUE(det.ok()) << name;
      EXPECT_EQ(*det.range_m, hex(range[1])) << name;
    }
  }
}

TEST(PaperDetector, RangesMatchScipyOnHundredsOfProfiles) {
  const auto lines = read_lines(data_path("paper_ranges.txt"));
  ASSERT_GE(lines.size(), 400u);
  PaperDetector detector;
  std::size_t with_range = 0;
  for (const std::string& line : lines) {
    const auto w = words(line);
    const std::size_t n = std::stoul(w[2]);
    const auto samples = generate_profile(w[0], std::stoull(w[1]), n);
    const RangeDetection det = detector.detect(make_profile(samples));
    if (w[3] == "none") {
      EXPECT_NE(det.status, RangeStatus::Ok) << line;
      EXPECT_FALSE(det.range_m) << line;
      continue;
    }
    ++with_range;
    ASSERT_TRUE(det.ok()) << line << " status " << to_string(det.status);
    const double expected_bin = std::min<double>(20.0 + std::stod(w[3]) + 14.0, static_cast<double>(n - 1));
    EXPECT_EQ(*det.bin, expected_bin) << line;
    EXPECT_EQ(*det.range_m, hex(w[4])) << line;
  }
  EXPECT_GT(with_range, 200u);  // the fixture exercises the peak path, not only NoReturn
  // Flat runs and near-integer sums occur in these profiles: the exact paths really ran.
  EXPECT_GT(detector.diagnostics().exact_smoothing_samples, 0u);
  EXPECT_GT(detector.diagnostics().tie_resolutions, 0u);
}

TEST(PaperDetector, IdealStepLandsSixBinsPastTheEdgeWithThePublishedMapping) {
  // paper-code.md 1.1: a clean rising step at truncated index e peaks on the plateau k = e-8, e-7;
  // find_peaks reports e-8, so b* = n0 + e + 6.
  for (std::size_t edge_bin : {100u, 173u, 400u}) {
    std::vector<std::uint8_t> samples(666, 10);
    for (std::size_t i = edge_bin; i < samples.size(); ++i) samples[i] = 200;
    PaperDetector detector;
    const SonarProfile profile = make_profile(samples);
    const RangeDetection published = detector.detect(profile, BinMapping::Published);
    ASSERT_TRUE(published.ok());
    EXPECT_EQ(*published.bin, static_cast<double>(edge_bin + 6));
    EXPECT_DOUBLE_EQ(*published.range_m, (edge_bin + 6.0) / 665.0 * profile.max_range_m());
    const RangeDetection centred = detector.detect(profile, BinMapping::EdgeCentre);
    ASSERT_TRUE(centred.ok());
    // Midway between the last low and the first high sample.
    EXPECT_DOUBLE_EQ(*centred.bin, edge_bin - 0.5);
    EXPECT_DOUBLE_EQ(*centred.range_m, (edge_bin - 0.5) * profile.range_step_m());
  }
}

TEST(PaperDetector, StrongerEdgesGetMoreConfidence) {
  PaperDetector detector;
  double previous = -1.0;
  for (int high : {60, 100, 160, 255}) {
    std::vector<std::uint8_t> samples(300, 0);
    for (std::size_t i = 150; i < samples.size(); ++i) samples[i] = static_cast<std::uint8_t>(high);
    const RangeDetection det = detector.detect(make_profile(samples));
    ASSERT_TRUE(det.ok()) << high;
    EXPECT_GT(det.confidence, previous) << high;
    EXPECT_GE(det.confidence, 0.0);
    EXPECT_LE(det.confidence, 1.0);
    previous = det.confidence;
  }
  EXPECT_DOUBLE_EQ(previous, 1.0);  // a 0 -> 255 step is full scale
  std::vector<std::uint8_t> full(300, 0);
  for (std::size_t i = 150; i < full.size(); ++i) full[i] = 255;
  // 0.84 of 4 x 255: sigma = 3 spreads the step beyond the ramp (docs/range-extraction.md).
  EXPECT_NEAR(detector.detect(make_profile(full)).strength, 860.7, 0.1);
}

TEST(PaperDetector, WeakEdgesBelowTauAreNoReturn) {
  std::vector<std::uint8_t> samples(300, 20);
  for (std::size_t i = 150; i < samples.size(); ++i) samples[i] = 50;  // rise 30 -> d ~ 120 < 150
  PaperDetector detector;
  const RangeDetection det = detector.detect(make_profile(samples));
  EXPECT_EQ(det.status, RangeStatus::NoReturn);
  EXPECT_EQ(det.fault, ProfileFault::None);
  EXPECT_FALSE(det.range_m);
  EXPECT_FALSE(det.bin);
  EXPECT_EQ(det.confidence, 0.0);
}

TEST(PaperDetector, UnusableProfilesAreBadProfileNeverARange) {
  PaperDetector detector;
  const auto expect_fault = [&](const std::vector<std::uint8_t>& samples, ProfileFault fault,
                                double period_s = 2e-6) {
    SonarProfile p = make_profile(samples);
    p.sample_period_s = period_s;
    const RangeDetection det = detector.detect(p);
    EXPECT_EQ(det.status, RangeStatus::BadProfile) << to_string(fault);
    EXPECT_EQ(det.fault, fault) << to_string(det.fault);
    EXPECT_FALSE(det.range_m);
    EXPECT_FALSE(det.bin);
  };
  expect_fault({}, ProfileFault::NoSamples);
  expect_fault(std::vector<std::uint8_t>(666, 0), ProfileFault::AllZeros);
  expect_fault(std::vector<std::uint8_t>(666, 255), ProfileFault::AllSaturated);
  expect_fault(std::vector<std::uint8_t>(666, 80), ProfileFault::NoRangeScale, 0.0);
  std::vector<std::uint8_t> short_profile(detector.min_samples() - 1, 10);
  short_profile.back() = 250;
  expect_fault(short_profile, ProfileFault::TooShort);
  // One sample longer is analysed (and has no peak: the edge response is too short to hold one
  // away from its ends).
  std::vector<std::uint8_t> just_enough(detector.min_samples(), 10);
  EXPECT_NE(detector.detect(make_profile(just_enough)).status, RangeStatus::BadProfile);
}

TEST(PaperDetector, FlatProfileHasNoReturn) {
  PaperDetector detector;
  const std::vector<std::uint8_t> flat(666, 90);
  EXPECT_EQ(detector.detect(make_profile(flat)).status, RangeStatus::NoReturn);
}

TEST(PaperDetector, EarlyExitFindsTheSamePeakAsTheFullStages) {
  PaperDetector detector;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const auto samples = generate_profile("echo", seed, 666);
    const PaperStages stages = detector.stages(samples);
    const RangeDetection det = detector.detect(make_profile(samples));
    ASSERT_EQ(stages.peak.has_value(), det.ok()) << seed;
    if (stages.peak) {
      EXPECT_EQ(*det.bin, std::min(20.0 + stages.peak->peak + 14.0, 665.0)) << seed;
    }
  }
}

TEST(PaperDetector, NoAllocationPerProfileUpToCapacity) {
  PaperDetector detector({}, 1000);
  EXPECT_EQ(detector.diagnostics().capacity_samples, 1000u);
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const auto samples = generate_profile("echo", seed, 200 + 16 * seed);
    detector.detect(make_profile(samples));
  }
  EXPECT_EQ(detector.diagnostics().buffer_growths, 0u);
  EXPECT_EQ(detector.diagnostics().capacity_samples, 1000u);
  EXPECT_EQ(detector.diagnostics().profiles, 50u);
  const auto longer = generate_profile("echo", 1, 1500);
  detector.detect(make_profile(longer));
  EXPECT_EQ(detector.diagnostics().buffer_growths, 1u);
  EXPECT_EQ(detector.diagnostics().capacity_samples, 1500u);
  detector.detect(make_profile(longer));
  detector.detect(make_profile(generate_profile("echo", 2, 666)));
  EXPECT_EQ(detector.diagnostics().buffer_growths, 1u);
}

TEST(PaperDetectorOptions, DefaultsAreTheReleasedValuesAndValid) {
  const PaperDetectorOptions o;
  EXPECT_EQ(o.first_bin, 20);
  EXPECT_EQ(o.gaussian_sigma_bins, 3.0);
  EXPECT_EQ(o.gaussian_truncate, 4.0);
  EXPECT_EQ(o.edge_window_bins, 15);
  EXPECT_EQ(o.edge_threshold, 150.0);
  EXPECT_TRUE(validate(o).empty());
}

TEST(PaperDetectorOptions, ValidateNamesEachBrokenField) {
  PaperDetectorOptions o;
  o.first_bin = -1;
  o.edge_window_bins = 1;
  o.edge_threshold = 0.0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(errors[0], "PaperDetectorOptions::first_bin = -1: >= 0");
  EXPECT_EQ(errors[1], "PaperDetectorOptions::edge_window_bins = 1: in [2, 255]");
  EXPECT_EQ(errors[2], "PaperDetectorOptions::edge_threshold = 0: > 0");
  EXPECT_THROW(PaperDetector{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::core
