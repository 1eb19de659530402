// scipy.signal.find_peaks(x, height=h) semantics; expectations are scipy 1.10's answers.
#include "pipescan/core/sonar/peak_finder.h"

#include <gtest/gtest.h>

#include <vector>

namespace pipescan::core {
namespace {

std::vector<PeakPlateau> all_peaks(const std::vector<double>& x, double h = -1e300) {
  std::vector<PeakPlateau> out;
  for_each_peak<double>(x, h, [&](const PeakPlateau& p) {
    out.push_back(p);
    return true;
  });
  return out;
}

TEST(PeakFinder, SingleSampleMaximum) {
  EXPECT_EQ(all_peaks({0, 1, 0}), (std::vector<PeakPlateau>{{1, 1, 1}}));
}

TEST(PeakFinder, EndsAreNeverPeaks) {
  EXPECT_TRUE(all_peaks({5, 1, 0}).empty());
  EXPECT_TRUE(all_peaks({0, 1, 5}).empty());
  EXPECT_TRUE(all_peaks({5, 5, 5}).empty());
  EXPECT_TRUE(all_peaks({1, 2}).empty());
  EXPECT_TRUE(all_peaks({}).empty());
}

TEST(PeakFinder, EvenPlateauReportsItsLeftMiddle) {
  EXPECT_EQ(all_peaks({0, 2, 2, 0}), (std::vector<PeakPlateau>{{1, 2, 1}}));
}

TEST(PeakFinder, OddPlateauReportsItsMiddle) {
  EXPECT_EQ(all_peaks({0, 2, 2, 2, 0}), (std::vector<PeakPlateau>{{1, 3, 2}}));
}

TEST(PeakFinder, PlateauTouchingTheEndIsNoPeak) {
  EXPECT_TRUE(all_peaks({0, 2, 2, 2}).empty());
  EXPECT_TRUE(all_peaks({2, 2, 1}).empty());
}

TEST(PeakFinder, ShoulderIsNoPeak) {
  // A flat run that rises again on the right is not a peak; the later maximum is.
  EXPECT_EQ(all_peaks({0, 2, 2, 3, 0}), (std::vector<PeakPlateau>{{3, 3, 3}}));
  // A flat run entered from above is not a peak either.
  EXPECT_TRUE(all_peaks({3, 2, 2, 1}).empty());
}

TEST(PeakFinder, EqualHeightsGiveSeparatePeaksNearestFirst) {
  EXPECT_EQ(all_peaks({0, 5, 0, 5, 0}), (std::vector<PeakPlateau>{{1, 1, 1}, {3, 3, 3}}));
}

TEST(PeakFinder, HeightTestIsAtLeast) {
  const std::vector<double> x{0, 5, 0, 7, 0};
  ASSERT_TRUE(first_peak_at_least<double>(x, 5.0));
  EXPECT_EQ(first_peak_at_least<double>(x, 5.0)->peak, 1u);
  EXPECT_EQ(first_peak_at_least<double>(x, 5.0000001)->peak, 3u);
  EXPECT_FALSE(first_peak_at_least<double>(x, 7.5));
}

TEST(PeakFinder, LowPeaksDoNotHideALaterHighOne) {
  const std::vector<int> x{0, 1, 0, 2, 2, 0, 9, 3};
  const auto p = first_peak_at_least<int>(x, 5);
  ASSERT_TRUE(p);
  EXPECT_EQ(p->peak, 6u);
}

}  // namespace
}  // namespace pipescan::core
