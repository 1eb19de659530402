// StrongestDetector: the argmax baseline.
#include "pipescan/core/sonar/strongest_detector.h"

#include <gtest/gtest.h>

#include "baseline_detectors_common.h"
#include "synthetic_profiles.h"

namespace pipescan::core {
namespace {

using testing::make_profile;
using testing::ring_and_return;

TEST(StrongestDetector, ArgmaxBeyondTheMinimumRangeFirstOfEqualMaxima) {
  auto samples = ring_and_return(300, 150);
  samples[500] = 150;  // an equal maximum further out loses
  const RangeDetection det = StrongestDetector().detect(make_profile(samples));
  ASSERT_TRUE(det.ok());
  EXPECT_EQ(*det.bin, 300.0);
  EXPECT_GT(det.confidence, 0.5);
  EXPECT_LE(det.confidence, 1.0);
}

TEST(StrongestDetector, RingDownWinsWithoutAMinimumRange) {
  StrongestDetectorOptions o;
  o.min_range_m = 0.0;
  const RangeDetection det = StrongestDetector(o).detect(make_profile(ring_and_return(300, 150)));
  ASSERT_TRUE(det.ok());
  EXPECT_EQ(*det.bin, 0.0);
}

TEST(StrongestDetector, WeakMaximumIsNoReturn) {
  StrongestDetectorOptions o;
  o.min_intensity = 100;
  const RangeDetection det = StrongestDetector(o).detect(make_profile(ring_and_return(300, 99)));
  EXPECT_EQ(det.status, RangeStatus::NoReturn);
  EXPECT_FALSE(det.range_m);
}

TEST(StrongestDetector, BadProfiles) {
  StrongestDetector detector;
  EXPECT_EQ(detector.detect(make_profile({})).fault, ProfileFault::NoSamples);
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(100, 0))).fault, ProfileFault::AllZeros);
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(100, 255))).fault,
            ProfileFault::AllSaturated);
  EXPECT_EQ(detector.detect(make_profile(std::vector<std::uint8_t>(10, 3))).fault, ProfileFault::TooShort);
}

TEST(StrongestDetectorOptions, Validate) {
  EXPECT_TRUE(validate(StrongestDetectorOptions{}).empty());
  StrongestDetectorOptions o;
  o.min_range_m = -1.0;
  ASSERT_EQ(validate(o).size(), 1u);
  EXPECT_EQ(validate(o)[0], "StrongestDetectorOptions::min_range_m = -1: >= 0");
}

}  // namespace
}  // namespace pipescan::core
