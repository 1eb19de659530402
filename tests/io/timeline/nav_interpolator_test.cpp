// NavInterpolator: interpolation between neighbours, hold within the limit (flagged), missing beyond it,
// never extrapolated; angles the short way round; out-of-order samples dropped; pruning keeps answers.
#include "pipescan/io/timeline/nav_interpolator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pipescan::io::timeline {
namespace {

NavInterpolatorOptions options(double gap = 0.5, double hold = 1.0) {
  NavInterpolatorOptions o;
  o.max_interpolation_gap_s = gap;
  o.hold_limit_s = hold;
  return o;
}

TEST(NavInterpolator, InterpolatesLinearlyBetweenNeighbours) {
  NavInterpolator nav(options());
  nav.push_depth(1.0, 2.0);
  nav.push_depth(1.2, 2.4);
  const NavAtTime a = nav.at(1.05);
  EXPECT_EQ(a.depth_status, SampleStatus::Interpolated);
  EXPECT_NEAR(*a.depth_m, 2.1, 1e-12);
  EXPECT_EQ(a.depth_age_s, 0.0);
  EXPECT_EQ(nav.at(1.2).depth_status, SampleStatus::Interpolated);  // exactly on a sample
}

TEST(NavInterpolator, HoldsTheNearestSampleInAGapAndFlagsIt) {
  NavInterpolator nav(options(0.5, 1.0));
  nav.push_depth(0.0, 1.0);
  nav.push_depth(3.0, 4.0);  // a 3 s gap: no interpolation across it
  const NavAtTime early = nav.at(0.4);
  EXPECT_EQ(early.depth_status, SampleStatus::Held);
  EXPECT_DOUBLE_EQ(*early.depth_m, 1.0);
  EXPECT_NEAR(early.depth_age_s, -0.4, 1e-12);
  const NavAtTime late = nav.at(2.5);
  EXPECT_EQ(late.depth_status, SampleStatus::Held);
  EXPECT_DOUBLE_EQ(*late.depth_m, 4.0);
  EXPECT_NEAR(late.depth_age_s, 0.5, 1e-12);
  const NavAtTime middle = nav.at(1.5);
  EXPECT_EQ(middle.depth_status, SampleStatus::Missing);
  EXPECT_FALSE(middle.depth_m.has_value());
}

TEST(NavInterpolator, NeverExtrapolatesPastTheData) {
  NavInterpolator nav(options(0.5, 0.2));
  nav.push_depth(1.0, 1.0);
  nav.push_depth(1.1, 2.0);
  EXPECT_EQ(nav.at(1.25).depth_status, SampleStatus::Held);
  EXPECT_DOUBLE_EQ(*nav.at(1.25).depth_m, 2.0);  // held, not 3.5 extrapolated
  EXPECT_EQ(nav.at(1.5).depth_status, SampleStatus::Missing);
  EXPECT_EQ(nav.at(0.7).depth_status, SampleStatus::Missing);
  EXPECT_EQ(NavInterpolator(options()).at(0.0).depth_status, SampleStatus::Missing);
}

TEST(NavInterpolator, YawInterpolatesTheShortWayRound) {
  NavInterpolator nav(options());
  const double pi = std::numbers::pi;
  nav.push_attitude(0.0, AttitudeRad{0.0, 0.0, pi - 0.1});
  nav.push_attitude(0.1, AttitudeRad{0.0, 0.0, -pi + 0.1});
  const NavAtTime a = nav.at(0.05);
  ASSERT_EQ(a.attitude_status, SampleStatus::Interpolated);
  EXPECT_NEAR(std::abs(a.attitude->yaw_rad), pi, 1e-9);
}

TEST(NavInterpolator, DropsSamplesThatGoBackInTime) {
  NavInterpolator nav(options());
  EXPECT_TRUE(nav.push_depth(1.0, 1.0));
  EXPECT_FALSE(nav.push_depth(0.5, 9.0));
  EXPECT_FALSE(nav.push_depth(2.0, std::nan("")));
  EXPECT_EQ(nav.dropped_out_of_order(), 2u);
  EXPECT_DOUBLE_EQ(*nav.at(1.0).depth_m, 1.0);
}

TEST(NavInterpolator, DiscardKeepsTheLeftNeighbour) {
  NavInterpolator nav(options());
  for (int i = 0; i <= 10; ++i) nav.push_depth(0.1 * i, i);
  nav.discard_before(0.55);
  const NavAtTime a = nav.at(0.55);
  ASSERT_EQ(a.depth_status, SampleStatus::Interpolated);
  EXPECT_NEAR(*a.depth_m, 5.5, 1e-9);
  EXPECT_TRUE(nav.covers(NavChannel::Depth, 1.0));
  EXPECT_FALSE(nav.covers(NavChannel::Depth, 1.01));
  EXPECT_FALSE(nav.covers(NavChannel::Attitude, 0.0));
}

TEST(NavInterpolator, ValidateNamesTheField) {
  NavInterpolatorOptions o;
  o.hold_limit_s = -1.0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("NavInterpolatorOptions::hold_limit_s = -1"), std::string::npos);
  EXPECT_THROW(NavInterpolator{o}, std::invalid_argument);
}

}  // namespace
// The accelerometer's channel is its specific force's running integral (trapezoid): the mean over an
// interval is the difference over the length; one instance only; a hole leaves the integral standing.
TEST(NavInterpolator, TheAccelerometerIsIntegratedOneInstanceAndNotAcrossAHole) {
  NavInterpolatorOptions o;
  o.max_interpolation_gap_s = 0.2;
  NavInterpolator nav(o);
  for (int i = 0; i <= 10; ++i) {
    const double t = 0.1 * i;
    EXPECT_TRUE(nav.push_accel(t, 0, {1.0 + t, 2.0, -9.8}));
    EXPECT_FALSE(nav.push_accel(t, 1, {50.0, 50.0, 50.0}));  // a second IMU is ignored
  }
  const auto a = nav.at(0.3), b = nav.at(0.7);
  ASSERT_TRUE(a.accel_integral_frd_m_s && b.accel_integral_frd_m_s);
  // x = 1 + t is linear: the trapezoid is exact, (0.7 + 0.49 / 2) - (0.3 + 0.09 / 2).
  EXPECT_NEAR((*b.accel_integral_frd_m_s)[0] - (*a.accel_integral_frd_m_s)[0], 0.4 + 0.2, 1e-12);
  EXPECT_NEAR((*b.accel_integral_frd_m_s)[1] - (*a.accel_integral_frd_m_s)[1], 0.8, 1e-12);
  // A second of silence: the integral does not grow across it, and inside it nothing is interpolated.
  EXPECT_TRUE(nav.push_accel(2.0, 0, {1.0, 2.0, -9.8}));
  EXPECT_FALSE(nav.at(1.5).accel_integral_frd_m_s.has_value());
  const auto after = nav.at(2.0);
  ASSERT_TRUE(after.accel_integral_frd_m_s);
  EXPECT_NEAR((*after.accel_integral_frd_m_s)[1], 2.0 * 1.0, 1e-12);  // 2 m/s^2 over the first second
}

}  // namespace pipescan::io::timeline
