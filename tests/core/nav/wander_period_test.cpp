// The wander period from a depth record: a sway of one period, a damped random wander of known natural
// period, both under sensor noise and on a sloping pipe; too short or too still a record gives none.
#include "pipescan/core/nav/wander_period.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>
#include <vector>

namespace pipescan::core {
namespace {

constexpr double kStep_s = 0.1;
constexpr double kPi = std::numbers::pi;

TEST(WanderPeriod, ASwayOfOnePeriodOnASlopeUnderNoiseIsFound) {
  std::mt19937 gen(3);
  std::normal_distribution<double> noise(0.0, 0.002);
  std::vector<double> depth;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kStep_s;
    depth.push_back(2.0 + 0.002 * t + 0.03 * std::sin(2.0 * kPi * t / 3.0) + noise(gen));
  }
  const auto period = wander_period_s(depth, kStep_s);
  ASSERT_TRUE(period);
  EXPECT_NEAR(*period, 3.0, 0.1);
}

TEST(WanderPeriod, ADampedRandomWanderGivesItsNaturalPeriod) {
  // c'' = -w^2 c - 2 zeta w c' + white noise, damping 1/sqrt 2, natural period 6 s.
  std::mt19937 gen(5);
  std::normal_distribution<double> kick(0.0, 1.0);
  const double w = 2.0 * kPi / 6.0, zeta = std::sqrt(0.5), h = 0.01;
  double c = 0.0, v = 0.0;
  std::vector<double> depth;
  for (int k = 0; k < 60000; ++k) {  // 600 s
    v += h * (-w * w * c - 2.0 * zeta * w * v) + std::sqrt(h) * 0.02 * kick(gen);
    c += h * v;
    if (k % 10 == 0) depth.push_back(5.0 + c);
  }
  const auto period = wander_period_s(depth, kStep_s);
  ASSERT_TRUE(period);
  EXPECT_NEAR(*period, 6.0, 1.2);  // Rice's rate for a broad spectrum, over 100 periods
}

TEST(WanderPeriod, TooFewSwingsOrAStillVehicleGiveNone) {
  std::vector<double> still(2000, 3.0), short_record;
  EXPECT_FALSE(wander_period_s(still, kStep_s));
  for (int k = 0; k < 100; ++k) short_record.push_back(0.03 * std::sin(2.0 * kPi * k * kStep_s / 3.0));
  EXPECT_FALSE(wander_period_s(short_record, kStep_s));  // 10 s: fewer than 10 crossings
  EXPECT_FALSE(wander_period_s(still, 0.0));
}

}  // namespace
}  // namespace pipescan::core
