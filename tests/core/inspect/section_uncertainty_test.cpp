// Section uncertainties: on evenly spread points the propagated figures match the closed forms of
// least squares (D_mean 2 sigma / sqrt N, second harmonic sigma sqrt(2 / N)); a centre error shared
// by a block of points moves the fitted centre, not the diameter; an error between the side looks
// reaches the shape; and the fit reports them, base-relative ones with the base's own.
#include "pipescan/core/inspect/section_uncertainty.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/section_fit.h"

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.23;
constexpr std::size_t kN = 40;

// kN points on a round wall, one head turn in ping order, each with the centre covariance `cov`.
Section ring(const Eigen::Matrix2d& cov) {
  Section s;
  s.point_count = s.pings = kN;
  for (std::size_t i = 0; i < kN; ++i) {
    const double t = 2.0 * kPi * (static_cast<double>(i) + 0.5) / static_cast<double>(kN);
    s.points[i].pipe_m = kR * Eigen::Vector2d(std::sin(t), std::cos(t));
    s.points[i].centre_cov_m2 = cov;
  }
  return s;
}

SectionUncertainty propagate(const Section& s, double noise_m) {
  std::vector<std::size_t> order(kN);
  std::vector<double> clock(kN), scratch(kN);
  std::vector<SectionUncertaintyBasis> gain(kN);
  for (std::size_t i = 0; i < kN; ++i) {
    order[i] = i;
    clock[i] = std::atan2(s.points[i].pipe_m.x(), s.points[i].pipe_m.y());
  }
  // by_angle in clock order: the points start at the first clock past 0.
  return propagate_uncertainty({s, order, clock, Eigen::Vector2d::Zero()}, noise_m, scratch, gain);
}

TEST(SectionUncertainty, IndependentNoiseGivesTheLeastSquaresClosedForms) {
  const SectionUncertainty u = propagate(ring(Eigen::Matrix2d::Zero()), 0.003);
  const double n = static_cast<double>(kN);
  EXPECT_NEAR(u.d_mean_m, 2.0 * 0.003 / std::sqrt(n), 1e-9);
  EXPECT_NEAR(u.ovality_pct, 100.0 * 0.003 * std::sqrt(2.0 / n) / kR, 1e-6);
  EXPECT_NEAR(u.area_m2, 2.0 * kPi * kR * 0.003 / std::sqrt(n), 1e-9);
  EXPECT_NEAR(u.inward_depth_m, 0.003, 1e-12);
  EXPECT_NEAR(u.minor_axis_clock_rad, 0.5 * kPi, 1e-12);  // round: the axes have no direction
}

TEST(SectionUncertainty, ACentreErrorSharedByTheWholeTurnMovesTheCentreNotTheDiameter) {
  // Half a turn per block (over phases): each block shares one offset error of 1 cm.
  const Eigen::Matrix2d cov = 1e-4 * Eigen::Matrix2d::Identity();
  const SectionUncertainty u = propagate(ring(cov), 0.0);
  EXPECT_GT(u.d_mean_m, 0.0);
  // A rigid offset is harmonic 1, absorbed by the centre; two independent halves leak a little.
  EXPECT_LT(u.d_mean_m, 0.01);
  EXPECT_GT(u.ovality_pct, 0.5);  // the halves' different offsets look like a shape
  EXPECT_NEAR(u.profile_radius_m, 0.01, 1e-9);
  const SectionUncertainty one_block = propagate(ring(Eigen::Matrix2d::Zero()), 0.0);
  EXPECT_EQ(one_block.d_mean_m, 0.0);
}

TEST(SectionUncertainty, TheFitReportsItAndTheBaseAddsItsOwn) {
  Section s = ring(Eigen::Matrix2d::Zero());
  for (std::size_t i = 0; i < kN; ++i) s.points[i].pipe_m *= 1.0 + 0.004 * std::sin(7.0 * i);  // ~1 mm
  SectionFitOptions o;
  o.nominal_diameter_m = 2.0 * kR;
  SectionFitter fitter(o);
  SectionBase base{2.0 * kR, polygon_area_m2(2.0 * kR, 72), BaseSource::CleanSections};
  const SectionFit sure = fitter.fit(s, base);
  ASSERT_TRUE(sure.fitted);
  EXPECT_GT(sure.sd.d_mean_m, 0.0);
  EXPECT_LT(sure.sd.d_mean_m, 0.002);
  EXPECT_GT(sure.sd.area_loss_pct, 0.0);
  base.diameter_sd_m = 0.005;
  base.area_sd_m2 = base.area_m2 * 2.0 * 0.005 / base.diameter_m;
  const SectionFit doubtful = fitter.fit(s, base);
  EXPECT_GT(doubtful.sd.area_loss_pct, 2.0 * sure.sd.area_loss_pct);
  EXPECT_GT(doubtful.sd.deflection_pct, 2.0 * sure.sd.deflection_pct);
  EXPECT_NEAR(doubtful.sd.max_inward_deviation_m, std::hypot(doubtful.sd.profile_radius_m, 0.0025), 1e-12);
}

}  // namespace
}  // namespace pipescan::core
