#include "pipescan/core/centre/mounting.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Mounting, DefaultHeadAngleZeroPointsUpAndGrowsTowardsStarboard) {
  const Ping360MountingOptions m;
  const auto up = ping360_wall_point(m, 0.0, 0.2);
  const auto starboard = ping360_wall_point(m, kPi / 2, 0.2);
  const auto down = ping360_wall_point(m, kPi, 0.2);
  ASSERT_TRUE(up && starboard && down);
  EXPECT_NEAR(up->x(), 0.0, 1e-12);
  EXPECT_NEAR(up->y(), 0.2, 1e-12);
  EXPECT_NEAR(starboard->x(), 0.2, 1e-12);
  EXPECT_NEAR(starboard->y(), 0.0, 1e-12);
  EXPECT_NEAR(down->y(), -0.2, 1e-12);
}

TEST(Mounting, ZeroClockHourAndCounterClockwiseSenseAreApplied) {
  Ping360MountingOptions m;
  m.zero_clock_hour = 3.0;  // head angle 0 to starboard
  m.counter_clockwise = true;
  const auto p0 = ping360_wall_point(m, 0.0, 1.0);
  const auto p90 = ping360_wall_point(m, kPi / 2, 1.0);  // ccw from starboard = up
  ASSERT_TRUE(p0 && p90);
  EXPECT_NEAR(p0->x(), 1.0, 1e-12);
  EXPECT_NEAR(p90->x(), 0.0, 1e-12);
  EXPECT_NEAR(p90->y(), 1.0, 1e-12);
}

TEST(Mounting, OffsetsShiftWallPointsAndPing1dLooksDown) {
  SensorMountingOptions m;
  m.ping360.x_m = 0.05;
  m.ping360.z_m = 0.02;
  m.ping1d.x_m = -0.03;
  m.ping1d.z_m = -0.1;
  const auto sweep = ping360_wall_point(m.ping360, kPi / 2, 0.1);
  const auto down = ping1d_wall_point(m.ping1d, 0.12);
  ASSERT_TRUE(sweep && down);
  EXPECT_NEAR(sweep->x(), 0.15, 1e-12);
  EXPECT_NEAR(sweep->y(), 0.02, 1e-12);
  EXPECT_NEAR(down->x(), -0.03, 1e-12);
  EXPECT_NEAR(down->y(), -0.22, 1e-12);
}

TEST(Mounting, BadRangesGiveNoPointAndBadOptionsAreNamed) {
  EXPECT_FALSE(ping360_wall_point({}, 0.0, -0.1));
  EXPECT_FALSE(ping360_wall_point({}, std::nan(""), 0.1));
  EXPECT_FALSE(ping1d_wall_point({}, std::numeric_limits<double>::infinity()));
  SensorMountingOptions bad;
  bad.ping360.zero_clock_hour = 13.0;
  const auto errors = validate(bad);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "SensorMountingOptions::ping360.zero_clock_hour = 13: must be in [0, 12]");
}

TEST(Mounting, ClockAngleOfIsTheInverseOfClockDirection) {
  for (double a = 0.0; a < 2 * kPi; a += 0.3) EXPECT_NEAR(clock_angle_of(clock_direction(a)), a, 1e-12);
}

}  // namespace
}  // namespace pipescan::core
