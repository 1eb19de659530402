// ScanRangePredictor: from inside an offset circle the last turn's ranges predict the next ones to
// a millimetre; a stray range is dropped; half a turn, or ranges that are no smooth wall, give none.
#include "pipescan/core/sonar/scan_range_predictor.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <numbers>

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.23;
constexpr double kStep = 2.0 * kPi / 40.0;  // 9 degrees a ping

// Range from the point p inside a circle of radius kR about the origin, along (sin a, cos a).
double range_from(const Eigen::Vector2d& p, double a) {
  const Eigen::Vector2d u(std::sin(a), std::cos(a));
  const double pu = p.dot(u);
  return -pu + std::sqrt(pu * pu + kR * kR - p.squaredNorm());
}

TEST(ScanRangePredictor, PredictsTheNextRangesFromInsideAnOffsetCircle) {
  const Eigen::Vector2d p(0.05, -0.03);  // 5.8 cm off the axis: the range swings by 12 cm over a turn
  ScanRangePredictor predictor;
  for (int k = 0; k < 40; ++k) predictor.add(k * kStep, range_from(p, k * kStep));
  const auto fit = predictor.fit();
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->points, 40u);
  EXPECT_LT(fit->rms_m, 0.001);
  for (int k = 40; k < 45; ++k) EXPECT_NEAR(fit->at(k * kStep), range_from(p, k * kStep), 0.001) << k;
}

TEST(ScanRangePredictor, DropsAStrayRange) {
  const Eigen::Vector2d p(-0.04, 0.02);
  ScanRangePredictor predictor;
  for (int k = 0; k < 40; ++k) predictor.add(k * kStep, range_from(p, k * kStep) + (k == 17 ? 0.12 : 0.0));
  const auto fit = predictor.fit();
  ASSERT_TRUE(fit);
  EXPECT_EQ(fit->points, 39u);
  EXPECT_NEAR(fit->at(17 * kStep), range_from(p, 17 * kStep), 0.001);
}

TEST(ScanRangePredictor, NeedsMostOfATurnAndASmoothWall) {
  const Eigen::Vector2d p(0.03, 0.0);
  ScanRangePredictor half;
  for (int k = 0; k < 16; ++k) half.add(k * kStep, range_from(p, k * kStep));  // 144 degrees: two quadrants
  EXPECT_FALSE(half.fit());
  ScanRangePredictor rough;  // open water: ranges to whatever is there
  for (int k = 0; k < 40; ++k) rough.add(k * kStep, 0.5 + 0.3 * std::sin(7.3 * k * k));
  EXPECT_FALSE(rough.fit());
  // Points more than a turn old leave: a second turn from another place replaces the first.
  ScanRangePredictor moved;
  const Eigen::Vector2d q(-0.05, 0.04);
  for (int k = 0; k < 40; ++k) moved.add(k * kStep, range_from(p, k * kStep));
  for (int k = 40; k < 80; ++k) moved.add(k * kStep, range_from(q, k * kStep));
  const auto fit = moved.fit();
  ASSERT_TRUE(fit);
  EXPECT_NEAR(fit->at(80 * kStep), range_from(q, 80 * kStep), 0.001);
  moved.reset();
  EXPECT_FALSE(moved.fit());
}

}  // namespace
}  // namespace pipescan::core
