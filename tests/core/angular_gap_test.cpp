// max_angular_gap_rad against the plain method (atan2 of every direction, sorted, neighbours'
// differences and the wrap-around) on random direction sets of every shape the callers meet: full
// turns, arcs, clusters, repeated and axis-aligned directions; and the approximate angle's error
// bound and monotonicity, on which its exactness rests.
#include "pipescan/core/angular_gap.h"

#include <gtest/gtest.h>

#include <random>
#include <vector>

namespace pipescan::core {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double plain_max_gap(const std::vector<Eigen::Vector2d>& d) {
  if (d.size() < 2) return kTwoPi;
  std::vector<double> a;
  for (const auto& v : d) a.push_back(clock_angle_rad(v));
  std::sort(a.begin(), a.end());
  double gap = a.front() + kTwoPi - a.back();
  for (std::size_t i = 1; i < a.size(); ++i) gap = std::max(gap, a[i] - a[i - 1]);
  return gap;
}

TEST(ApproxClockAngle, StaysWithinItsErrorAndIncreasesWithTheAngle) {
  double worst = 0.0, previous = -1.0;
  constexpr int kSteps = 400000;
  for (int k = 0; k < kSteps; ++k) {
    const double theta = kTwoPi * k / kSteps;
    const Eigen::Vector2d d(std::sin(theta) * 0.3, std::cos(theta) * 0.3);
    const double approx = approx_clock_angle_rad(d);
    double error = std::abs(approx - clock_angle_rad(d));
    error = std::min(error, kTwoPi - error);  // across the wrap
    worst = std::max(worst, error);
    if (k > 0) {
      ASSERT_GT(approx, previous) << "theta " << theta;
    }
    previous = approx;
    ASSERT_GE(approx, 0.0);
    ASSERT_LT(approx, kTwoPi);
  }
  EXPECT_LT(worst, kApproxClockAngleError_rad);
  EXPECT_GT(worst, 0.003) << "the rational arctangent's known error (0.0038 rad)";
  EXPECT_EQ(approx_clock_angle_rad({0.0, 1.0}), 0.0);
  EXPECT_EQ(approx_clock_angle_rad({1.0, 0.0}), 0.5 * std::numbers::pi);
  EXPECT_EQ(approx_clock_angle_rad({0.0, -1.0}), std::numbers::pi);
  EXPECT_EQ(approx_clock_angle_rad({-1.0, 0.0}), 1.5 * std::numbers::pi);
}

TEST(MaxAngularGap, EqualsSortingTheExactAnglesOnEveryKindOfSet) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<AngleOrder> scratch(512);
  int checked = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    const int kind = trial % 5;
    const std::size_t n = 1 + static_cast<std::size_t>(unit(rng) * 300);
    const double start = kTwoPi * unit(rng);
    const double span = kind == 0 ? kTwoPi : kind == 1 ? 0.5 * unit(rng) : kTwoPi * unit(rng);
    std::vector<Eigen::Vector2d> d;
    for (std::size_t i = 0; i < n; ++i) {
      double theta = start + span * unit(rng);
      if (kind == 3) theta = start + span * std::floor(unit(rng) * 6.0) / 6.0;      // repeated
      if (kind == 4) theta = 0.5 * std::numbers::pi * std::floor(unit(rng) * 4.0);  // on the axes
      const double radius = 0.1 + unit(rng);
      d.emplace_back(radius * std::sin(theta), radius * std::cos(theta));
    }
    const double gap = max_angular_gap_rad(
        n, [&](std::size_t i) { return d[i]; }, scratch.data());
    ASSERT_EQ(gap, plain_max_gap(d)) << "trial " << trial << ", " << n << " directions";
    ++checked;
  }
  EXPECT_EQ(checked, 4000);
  EXPECT_EQ(max_angular_gap_rad(
                1, [](std::size_t) { return Eigen::Vector2d(1.0, 0.0); }, scratch.data()),
            kTwoPi);
}

}  // namespace
}  // namespace pipescan::core
