#include "pipescan/core/centre/centre_filter.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pipescan::core {
namespace {

CentreMeasurement at(double x, double z, double var) {
  return {Eigen::Vector2d(x, z), var * Eigen::Matrix2d::Identity()};
}

TEST(CentreFilter, ConvergesOnAStaticCentre) {
  CentreFilterOptions o;
  o.process_noise = 1e-4;
  CentreFilter f(o);
  std::uint64_t s = 7;
  auto noise = [&]() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return (static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5) * 0.08;  // U(-0.04, 0.04)
  };
  CentreEstimate e;
  for (int k = 0; k < 200; ++k) e = f.update(at(0.1 + noise(), -0.05 + noise(), 5.3e-4), 0.1);
  EXPECT_EQ(e.update, CentreUpdate::Fused);
  EXPECT_NEAR(e.centre_body_m.x(), 0.1, 0.01);
  EXPECT_NEAR(e.centre_body_m.y(), -0.05, 0.01);
  EXPECT_LT(e.covariance_m2(0, 0), 5.3e-4 / 5);
}

TEST(CentreFilter, WallPointsAroundTheCircleFindItsCentre) {
  // Started 6 cm off; points on the wall of a 0.23 m pipe centred at (0.05, -0.03), one every 9
  // degrees with +-5 mm range noise, each a scalar update along its own direction.
  CentreFilterOptions o;
  o.process_noise = 1e-4;
  CentreFilter f(o);
  f.update(at(0.05 + 0.05, -0.03 - 0.035, 4e-3), 0.0);
  const Eigen::Vector2d centre(0.05, -0.03);
  std::uint64_t s = 11;
  int fused = 0;
  for (int k = 0; k < 80; ++k) {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    const double noise = (static_cast<double>(s >> 11) * 0x1.0p-53 - 0.5) * 0.01;
    const double a = k * 0.15707963267948966;
    const Eigen::Vector2d p = centre + (0.23 + noise) * Eigen::Vector2d(std::cos(a), std::sin(a));
    f.update(std::nullopt, 0.0667);
    fused += f.update_wall_point(p, 0.23, 0.01 * 0.01, 9.0) ? 1 : 0;
  }
  EXPECT_EQ(fused, 80);
  EXPECT_NEAR(f.estimate().centre_body_m.x(), 0.05, 0.004);
  EXPECT_NEAR(f.estimate().centre_body_m.y(), -0.03, 0.004);
  EXPECT_LT(f.estimate().covariance_m2(0, 0), 1e-4);
}

TEST(CentreFilter, AWallPointFarOffTheCircleIsGatedAndChangesNothing) {
  CentreFilterOptions o;
  o.process_noise = 1e-4;
  CentreFilter f(o);
  EXPECT_FALSE(f.update_wall_point(Eigen::Vector2d(0.23, 0.0), 0.23, 1e-4, 9.0)) << "uninitialised";
  f.update(at(0.0, 0.0, 1e-4), 0.0);
  const CentreFilterState before = f.state();
  // A multipath range 12 cm long at 3 o'clock: 12 sigmas of the innovation's spread.
  EXPECT_FALSE(f.update_wall_point(Eigen::Vector2d(0.35, 0.0), 0.23, 1e-4, 9.0));
  EXPECT_EQ(f.state().x, before.x);
  EXPECT_EQ(f.state().p, before.p);
  EXPECT_FALSE(f.update_wall_point(Eigen::Vector2d(0.0, 0.0), 0.23, 1e-4, 9.0)) << "at the centre";
  EXPECT_FALSE(f.update_wall_point(Eigen::Vector2d(0.23, 0.0), std::nan(""), 1e-4, 9.0)) << "no radius";
  EXPECT_FALSE(f.update_wall_point(Eigen::Vector2d(0.23, 0.0), 0.23, INFINITY, 0.0)) << "no variance";
  EXPECT_EQ(f.state().x, before.x);
  // Ungated, the same point moves the centre towards it along its direction only.
  EXPECT_TRUE(f.update_wall_point(Eigen::Vector2d(0.35, 0.0), 0.23, 1e-4, 0.0));
  EXPECT_GT(f.estimate().centre_body_m.x(), 0.05);
  EXPECT_NEAR(f.estimate().centre_body_m.y(), 0.0, 1e-12);
}

TEST(CentreFilter, VarianceGrowsInAGapAndIsCapped) {
  CentreFilterOptions o;
  o.process_noise = 0.01;
  o.max_variance_m2 = 0.05;
  CentreFilter f(o);
  EXPECT_EQ(f.update(std::nullopt, 0.1).update, CentreUpdate::Uninitialised);
  EXPECT_EQ(f.update(at(0.0, 0.0, 1e-3), 0.1).update, CentreUpdate::Initialised);
  double last = f.estimate().covariance_m2(0, 0);
  for (int k = 0; k < 5; ++k) {
    const auto e = f.update(std::nullopt, 0.1);
    EXPECT_EQ(e.update, CentreUpdate::Predicted);
    EXPECT_NEAR(e.covariance_m2(0, 0), last + 0.01 * 0.1, 1e-12);
    last = e.covariance_m2(0, 0);
  }
  for (int k = 0; k < 1000; ++k) f.update(std::nullopt, 0.1);
  EXPECT_LE(f.estimate().covariance_m2(0, 0), 0.05 + 1e-12);
}

TEST(CentreFilter, GatesAnOutlierThenReacquiresAfterRepeatedRejections) {
  CentreFilterOptions o;
  o.process_noise = 1e-4;
  o.max_consecutive_rejections = 3;
  CentreFilter f(o);
  for (int k = 0; k < 20; ++k) f.update(at(0.0, 0.0, 1e-4), 0.1);
  EXPECT_EQ(f.update(at(0.15, 0.0, 1e-4), 0.1).update, CentreUpdate::Gated);
  EXPECT_NEAR(f.estimate().centre_body_m.x(), 0.0, 1e-3);
  EXPECT_EQ(f.update(at(0.15, 0.0, 1e-4), 0.1).update, CentreUpdate::Gated);
  const auto e = f.update(at(0.15, 0.0, 1e-4), 0.1);
  EXPECT_EQ(e.update, CentreUpdate::Reacquired);
  EXPECT_NEAR(e.centre_body_m.x(), 0.15, 1e-12);
}

TEST(CentreFilter, RobotDisplacementMovesTheCentreTheOtherWay) {
  CentreFilter f;
  f.update(at(0.1, 0.0, 1e-4), 0.1);
  const auto e = f.update(std::nullopt, 0.1, Eigen::Vector2d(0.04, -0.01));
  EXPECT_NEAR(e.centre_body_m.x(), 0.06, 1e-12);
  EXPECT_NEAR(e.centre_body_m.y(), 0.01, 1e-12);
}

TEST(CentreFilter, ConstantVelocityTracksADriftingCentre) {
  CentreFilterOptions o;
  o.model = MotionModel::ConstantVelocity;
  o.process_noise = 1e-3;
  CentreFilter f(o);
  CentreEstimate e;
  for (int k = 0; k < 100; ++k) e = f.update(at(0.01 * k * 0.1, 0.0, 1e-4), 0.1);  // 0.01 m/s
  EXPECT_NEAR(e.velocity_body_m_s.x(), 0.01, 2e-3);
}

TEST(CentreFilter, StateRestoreReplaysExactly) {
  CentreFilter f;
  f.update(at(0.1, 0.0, 1e-3), 0.1);
  const CentreFilterState saved = f.state();
  const auto a = f.update(at(0.12, 0.01, 1e-3), 0.1);
  f.restore(saved);
  const auto b = f.update(at(0.12, 0.01, 1e-3), 0.1);
  EXPECT_EQ(a.centre_body_m, b.centre_body_m);
  EXPECT_EQ(a.covariance_m2, b.covariance_m2);
}

TEST(CentreFilter, InvalidInputLeavesTheStateAlone) {
  CentreFilter f;
  f.update(at(0.1, 0.0, 1e-3), 0.1);
  const auto before = f.state();
  EXPECT_EQ(f.update(at(0.1, 0.0, 1e-3), -1.0).update, CentreUpdate::InvalidInput);
  EXPECT_EQ(f.update(at(std::nan(""), 0.0, 1e-3), 0.1).update, CentreUpdate::InvalidInput);
  EXPECT_EQ(f.update(at(0.1, 0.0, 0.0), 0.1).update, CentreUpdate::InvalidInput);
  EXPECT_EQ(f.state().x, before.x);
  CentreFilterOptions bad;
  bad.process_noise = -1.0;
  EXPECT_THROW(CentreFilter{bad}, std::invalid_argument);
  EXPECT_EQ(validate(bad).at(0), "CentreFilterOptions::process_noise = -1: must be finite and > 0");
}

}  // namespace
}  // namespace pipescan::core
