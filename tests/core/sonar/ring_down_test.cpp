// ring_down_end_sample: the first sample under the level after a saturated start; a profile that
// never saturates early is searched from kRingDownSaturationWithin on; one that never falls below
// the level ends at its size; an empty one at 0.
#include "pipescan/core/sonar/ring_down.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace pipescan::core {
namespace {

TEST(RingDown, EndsAtTheFirstSampleUnderTheLevelAfterSaturating) {
  // 3 samples rising, saturated to sample 39, decaying: under 200 from sample 52; a later return of
  // 230 (a wall) does not extend it.
  std::vector<std::uint8_t> x(300, 20);
  for (std::size_t i = 0; i < 3; ++i) x[i] = static_cast<std::uint8_t>(80 * i);
  for (std::size_t i = 3; i < 40; ++i) x[i] = 255;
  for (std::size_t i = 40; i < 52; ++i) x[i] = 240;
  x[52] = 199;
  for (std::size_t i = 53; i < 60; ++i) x[i] = 120;
  x[100] = x[101] = 230;
  EXPECT_EQ(ring_down_end_sample(x, 200), 52u);
  EXPECT_EQ(ring_down_end_sample(x, 250), 40u);
}

TEST(RingDown, NoSaturatedStartSearchesFromTheFirstSamplesOn) {
  std::vector<std::uint8_t> x(300, 30);
  EXPECT_EQ(ring_down_end_sample(x, 200), kRingDownSaturationWithin);
  x[25] = 210;  // above the level past the first samples: still part of the "ring-down"
  EXPECT_EQ(ring_down_end_sample(x, 200), kRingDownSaturationWithin);
  x[20] = 210;
  EXPECT_EQ(ring_down_end_sample(x, 200), kRingDownSaturationWithin + 1);
}

TEST(RingDown, AProfileThatNeverFallsBelowTheLevelEndsAtItsSize) {
  const std::vector<std::uint8_t> saturated(120, 255);
  EXPECT_EQ(ring_down_end_sample(saturated, 200), saturated.size());
  EXPECT_EQ(ring_down_end_sample({}, 200), 0u);
}

}  // namespace
}  // namespace pipescan::core
