// The released scalar Kalman filter (filterpy, R = 5, Q = 1, x0 = 0, P0 = 1, update then predict).
#include "pipescan/core/sonar/range_filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pipescan::core {
namespace {

TEST(RangeFilter, FirstOutputIsASixthOfTheRange) {
  // K = P0 / (P0 + R) = 1/6 from x0 = 0 (paper-code.md 1.1 step 10).
  RangeFilter filter;
  const auto out = filter.update(0.45);
  ASSERT_TRUE(out);
  EXPECT_DOUBLE_EQ(*out, 0.45 / 6.0);
  EXPECT_DOUBLE_EQ(filter.state().gain, 1.0 / 6.0);
  // Posterior P = (1 - K) P0 = 5/6, then + Q.
  EXPECT_DOUBLE_EQ(filter.state().variance_m2, 5.0 / 6.0 + 1.0);
}

TEST(RangeFilter, SteadyStateGainIsAbout0358) {
  RangeFilter filter;
  for (int i = 0; i < 100; ++i) filter.update(0.3);
  const double expected = 2.0 / (1.0 + std::sqrt(1.0 + 4.0 * 5.0 / 1.0));
  EXPECT_NEAR(filter.state().gain, expected, 1e-12);
  EXPECT_NEAR(filter.state().gain, 0.358, 5e-4);
  EXPECT_NEAR(filter.state().variance_m2, (1.0 + std::sqrt(21.0)) / 2.0, 1e-12);
  EXPECT_NEAR(filter.state().range_m, 0.3, 1e-12);
}

TEST(RangeFilter, InvalidPingsSkipTheFilter) {
  RangeFilter filter;
  filter.update(0.4);
  const RangeFilterState before = filter.state();
  EXPECT_FALSE(filter.update(std::nullopt));
  EXPECT_FALSE(filter.update(std::nan("")));
  EXPECT_FALSE(filter.update(INFINITY));
  EXPECT_EQ(filter.state(), before);
}

TEST(RangeFilter, RestoreReplaysIdentically) {
  RangeFilter filter;
  for (double r : {0.2, 0.25, 0.22}) filter.update(r);
  const RangeFilterState snapshot = filter.state();
  const double a = *filter.update(0.5);
  const double b = *filter.update(0.1);
  filter.restore(snapshot);
  EXPECT_EQ(*filter.update(0.5), a);
  EXPECT_EQ(*filter.update(0.1), b);
  filter.reset();
  EXPECT_EQ(filter.state(), RangeFilter().state());
  EXPECT_EQ(filter.state().updates, 0u);
}

TEST(RangeFilter, TracksAStepWithTheSteadyGain) {
  RangeFilter filter;
  for (int i = 0; i < 100; ++i) filter.update(0.2);
  const double k = filter.state().gain;
  const double out = *filter.update(0.4);
  EXPECT_NEAR(out, 0.2 + k * 0.2, 1e-12);
}

TEST(RangeFilterOptions, ValidateNamesTheField) {
  RangeFilterOptions o;
  EXPECT_TRUE(validate(o).empty());
  o.measurement_variance_m2 = 0.0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "RangeFilterOptions::measurement_variance_m2 = 0: > 0");
  EXPECT_THROW(RangeFilter{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::core
