// BinMapping: the published mapping's bias and the edge-centred one, measured on synthetic
// rising edges at sub-bin positions (the figures in docs/range-extraction.md come from here).
#include "pipescan/core/sonar/bin_mapping.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>

#include "pipescan/core/sonar/paper_detector.h"
#include "synthetic_profiles.h"

namespace pipescan::core {
namespace {

using testing::make_profile;
using testing::SplitMix64;

// Wall onset at continuous position x (samples): sample i is high when i >= x, the straddling
// sample linearly in between; plus +-noise counts of speckle.
std::vector<std::uint8_t> edge_at(double x, int low, int high, int noise, SplitMix64& rng) {
  std::vector<std::uint8_t> v(666);
  for (std::size_t i = 0; i < v.size(); ++i) {
    const double f = std::clamp(static_cast<double>(i) - x + 0.5, 0.0, 1.0);
    const int s = static_cast<int>(std::lround(low + (high - low) * f)) +
                  static_cast<int>(rng.below(static_cast<std::uint64_t>(2 * noise + 1))) - noise;
    v[i] = static_cast<std::uint8_t>(std::clamp(s, 0, 255));
  }
  return v;
}

struct Bias {
  double published = 0.0;
  double edge_centre = 0.0;
  double edge_centre_abs_max = 0.0;
};

Bias measure(int noise) {
  PaperDetector detector;
  SplitMix64 rng(7);
  Bias b;
  int n = 0;
  for (int amp : {60, 120, 200}) {
    for (int q = 0; q < 40; ++q) {
      const double x = 150.0 + 3.7 * q + q / 40.0;
      const auto samples = edge_at(x, 15, 15 + amp, noise, rng);
      const SonarProfile p = make_profile(samples);
      const RangeDetection pub = detector.detect(p, BinMapping::Published);
      const RangeDetection ctr = detector.detect(p, BinMapping::EdgeCentre);
      EXPECT_TRUE(pub.ok() && ctr.ok()) << x;
      if (!pub.ok() || !ctr.ok()) continue;
      b.published += *pub.bin - x;
      b.edge_centre += *ctr.bin - x;
      b.edge_centre_abs_max = std::max(b.edge_centre_abs_max, std::abs(*ctr.bin - x));
      ++n;
    }
  }
  b.published /= n;
  b.edge_centre /= n;
  return b;
}

TEST(BinMapping, PublishedMappingLandsAboutSevenBinsPastTheEdge) {
  for (int noise : {0, 4}) {
    const Bias b = measure(noise);
    std::cout << "noise +-" << noise << ": mean bias published " << b.published << " bins, edge_centre "
              << b.edge_centre << " bins (max |err| " << b.edge_centre_abs_max << ")\n";
    EXPECT_GT(b.published, 6.0);
    EXPECT_LT(b.published, 7.5);
    EXPECT_LT(std::abs(b.edge_centre), 0.35);
    EXPECT_LT(b.edge_centre_abs_max, 2.0);
  }
}

TEST(BinMapping, NamesRoundTrip) {
  for (BinMapping m : {BinMapping::Published, BinMapping::EdgeCentre}) {
    EXPECT_EQ(parse_bin_mapping(to_string(m)), m);
  }
  EXPECT_FALSE(parse_bin_mapping("Published"));
  EXPECT_FALSE(parse_bin_mapping(""));
}

TEST(BinMapping, PublishedBinIsClippedToTheLastSample) {
  std::vector<std::uint8_t> v(100, 0);
  const SonarProfile p = make_profile(v);
  const MappedRange m = map_edge_peak(BinMapping::Published, {90, 90, 90}, 20, 15, p);
  EXPECT_EQ(m.bin, 99.0);
  EXPECT_DOUBLE_EQ(m.range_m, p.max_range_m());
}

}  // namespace
}  // namespace pipescan::core
