#include "pipescan/core/centre/beam_covariance.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "pipescan/core/centre/mounting.h"

namespace pipescan::core {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kR = 0.23;

TEST(BeamCovariance, PaperMixturePeaksAtColinearAndDipsAtOrthogonal) {
  const BeamCovarianceOptions o;
  const double v0 = paper_variance_m2(0.0, o);
  const double v180 = paper_variance_m2(180 * kDeg, o);
  const double v359 = paper_variance_m2(359.9 * kDeg, o);
  const double v90 = paper_variance_m2(90 * kDeg, o);
  const double v270 = paper_variance_m2(270 * kDeg, o);
  EXPECT_GT(v0, 20 * v90);
  EXPECT_GT(v180, 20 * v90);
  EXPECT_GT(v359, 20 * v270);
  // Minimum of the whole curve sits at 90 and 270 deg (equal widths: midway between the peaks).
  double min_v = 1e9, min_deg = -1;
  for (int d = 0; d < 180; ++d) {
    const double v = paper_variance_m2(d * kDeg, o);
    if (v < min_v) min_v = v, min_deg = d;
  }
  EXPECT_NEAR(min_deg, 90.0, 1.0);
  EXPECT_NEAR(v90, v270, 1e-12);
  // The formula by hand at 90 deg: A [e^-4.5 + e^-4.5 + e^-40.5] + floor.
  EXPECT_NEAR(v90, o.amplitude_m2 * (2 * std::exp(-4.5) + std::exp(-40.5)) + o.floor_m2, 1e-12);
}

TEST(BeamCovariance, SeparationIsClockwiseFromTheDownPoint) {
  const Eigen::Vector2d down(0.0, -1.0);
  EXPECT_NEAR(beam_separation_rad(down, {-1.0, 0.0}), 90 * kDeg, 1e-12);  // port: 9 o'clock
  EXPECT_NEAR(beam_separation_rad(down, {0.0, 1.0}), 180 * kDeg, 1e-12);  // up
  EXPECT_NEAR(beam_separation_rad(down, {1.0, 0.0}), 270 * kDeg, 1e-12);  // starboard
  EXPECT_NEAR(beam_separation_rad(down, down), 0.0, 1e-12);
}

TEST(BeamCovariance, PropagatedMatchesMonteCarloOfTheTwoPointSolution) {
  BeamCovarianceOptions o;
  o.model = CovarianceModel::Propagated;
  o.point_sigma_m = 0.01;
  TwoPointCentreOptions tp;
  tp.radius_m = kR;
  const Eigen::Vector2d down(0.0, -kR);
  const Eigen::Vector2d sweep = kR * clock_direction(std::numbers::pi + 100 * kDeg);
  const auto s = solve_two_point_centre(down, sweep, tp);
  const Eigen::Matrix2d cov = two_point_covariance(s, down, sweep, kR, o);
  // Deterministic Monte Carlo with a small LCG, Gaussian by Box-Muller.
  std::uint64_t state = 12345;
  auto uniform = [&]() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (static_cast<double>(state >> 11) + 0.5) * 0x1.0p-53;
  };
  auto gauss = [&]() {
    return std::sqrt(-2 * std::log(uniform())) * std::cos(2 * std::numbers::pi * uniform());
  };
  Eigen::Matrix2d mc = Eigen::Matrix2d::Zero();
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d d = down + o.point_sigma_m * Eigen::Vector2d(gauss(), gauss());
    const Eigen::Vector2d w = sweep + o.point_sigma_m * Eigen::Vector2d(gauss(), gauss());
    const auto si = solve_two_point_centre(d, w, tp, *s.centre_body_m);
    ASSERT_TRUE(si.ok());
    const Eigen::Vector2d e = *si.centre_body_m - *s.centre_body_m;
    mc += e * e.transpose() / n;
  }
  EXPECT_NEAR(cov(0, 0), mc(0, 0), 0.1 * mc(0, 0));
  EXPECT_NEAR(cov(1, 1), mc(1, 1), 0.1 * mc(1, 1));
}

TEST(BeamCovariance, PropagatedGrowsTowardsColinearBeamsAndDiffersPerAxis) {
  BeamCovarianceOptions o;
  o.model = CovarianceModel::Propagated;
  TwoPointCentreOptions tp;
  tp.radius_m = kR;
  const Eigen::Vector2d down(0.0, -kR);
  auto cov_at = [&](double deg) {
    const Eigen::Vector2d sweep = kR * clock_direction(std::numbers::pi + deg * kDeg);
    return two_point_covariance(solve_two_point_centre(down, sweep, tp), down, sweep, kR, o);
  };
  EXPECT_GT(cov_at(170).trace(), 5 * cov_at(90).trace());
  EXPECT_GT(cov_at(10).trace(), 5 * cov_at(90).trace());
  // At 90 deg (port point) the centre's x comes from the port point's x alone, z from the down point's z.
  const Eigen::Matrix2d c90 = cov_at(90);
  EXPECT_NEAR(c90(0, 0), o.point_sigma_m * o.point_sigma_m + o.floor_m2, 1e-9);
  // Near 180 deg, the lateral axis is the poorly constrained one.
  const Eigen::Matrix2d c170 = cov_at(170);
  EXPECT_GT(c170(0, 0), 3 * c170(1, 1));
}

TEST(BeamCovariance, ConfidenceWeightsFollowTheFormula) {
  EXPECT_DOUBLE_EQ(confidence_weight(0.0), 1.0);
  EXPECT_DOUBLE_EQ(confidence_weight(1.0), 0.5);
  EXPECT_DOUBLE_EQ(confidence_weight(0.01, 0.01), 0.5);
  EXPECT_EQ(confidence_weight(std::nan("")), 0.0);
  EXPECT_EQ(confidence_weight(-1.0), 0.0);
}

}  // namespace
}  // namespace pipescan::core
