// ThresholdDetector: the ROS driver's first-sample-above-200 baseline.
#include "pipescan/core/sonar/threshold_detector.h"

#include <gtest/gtest.h>

#include "baseline_detectors_common.h"
#include "synthetic_profiles.h"

namespace pipescan::core {
namespace {

using testing::make_profile;
using testing::ring_and_return;

TEST(ThresholdDetector, FirstSampleAtThresholdBeyondTheMinimumRange) {
  ThresholdDetector detector;
  const auto samples = ring_and_return(300, 200);  // exactly the threshold counts
  const SonarProfile p = make_profile(samples);
  const RangeDetection det = detector.detect(p);
  ASSERT_TRUE(det.ok());
  EXPECT_EQ(*det.bin, 300.0);  // ring-down (bins 0..14 < 0.03 m = 20 bins) is skipped
  EXPECT_DOUBLE_EQ(*det.range_m, 300 * p.range_step_m());
  EXPECT_EQ(det.confidence, 0.0);
}

// A minimum range past the profile (1e300 m overflowed a size_t conversion) is a too-short profile.
TEST(ThresholdDetector, AMinimumRangeBeyondTheProfileIsTooShortNotOverflow) {
  for (const double min_range_m : {5.0, 1e17, 1e300}) {
    ThresholdDetectorOptions o;
    o.min_range_m = min_range_m;
    const RangeDetection det = ThresholdDetector(o).detect(make_profile(ring_and_return(300, 250)));
    EXPECT_EQ(det.status, RangeStatus::BadProfile) << min_range_m;
    EXPECT_EQ(det.fault, ProfileFault::TooShort) << min_range_m;
  }
}

TEST(ThresholdDetector, RingDownPastTheMinimumRangeIsTakenForTheWall) {
  // The weakness the paper's method fixes: a static threshold stops at the first bright sample.
  ThresholdDetectorOptions o;
  o.min_range_m = 0.0;
  const RangeDetection det = ThresholdDetector(o).detect(make_profile(ring_and_return(300, 250)));
  ASSERT_TRUE(det.ok());
  EXPECT_EQ(*det.bin, 0.0);
  EXPECT_EQ(det.confidence, 1.0);
}

TEST(ThresholdDetector, NothingBrightEnoughIsNoReturn) {
  const RangeDetection det = ThresholdDetector().detect(make_profile(ring_and_return(300, 199)));
  EXPECT_EQ(det.status, RangeStatus::NoReturn);
  EXPECT_FALSE(det.range_m);
}

TEST(ThresholdDetector, BadProfiles) {
  ThresholdDetector detector;
  EXPECT_EQ(detector.detect(make_profile({})).fault, ProfileFault::NoSamples);
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(100, 0))).fault, ProfileFault::AllZeros);
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(100, 255))).fault,
            ProfileFault::AllSaturated);
  // Shorter than the minimum range (20 bins).
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(20, 210))).fault, ProfileFault::TooShort);
}

TEST(ThresholdDetectorOptions, Validate) {
  EXPECT_TRUE(validate(ThresholdDetectorOptions{}).empty());
  ThresholdDetectorOptions o;
  o.threshold = 256;
  ASSERT_EQ(validate(o).size(), 1u);
  EXPECT_EQ(validate(o)[0], "ThresholdDetectorOptions::threshold = 256: in [0, 255]");
  EXPECT_THROW(ThresholdDetector{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::core
