#include "pipescan/core/centre/centre_estimator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "pipescan/core/centre/mounting.h"

namespace pipescan::core {
namespace {

constexpr double kR = 0.23;

// Wall points of a static, noise-free pipe whose centre is `centre` from the robot.
CentreEstimatorInput input_at(const Eigen::Vector2d& centre, int step) {
  auto hit = [&](const Eigen::Vector2d& dir) {
    const double pd = -centre.dot(dir);
    return Eigen::Vector2d((-pd + std::sqrt(pd * pd - centre.squaredNorm() + kR * kR)) * dir);
  };
  CentreEstimatorInput in;
  in.down_wall_body_m = hit({0.0, -1.0});
  in.sweep_wall_body_m = hit(clock_direction(step * 9.0 * std::numbers::pi / 180.0));
  in.pose = SectionPose{};
  return in;
}

TEST(CentreEstimator, BothVariantsFindAStaticCentre) {
  const Eigen::Vector2d centre(0.07, -0.03);
  for (const auto& options : {paper_estimator_options(kR), ours_estimator_options(kR)}) {
    CentreEstimator est(options);
    CentreEstimatorOutput out;
    for (int k = 1; k <= 40; ++k) out = est.update(input_at(centre, k), 0.1125);
    EXPECT_TRUE(out.estimate.initialised) << to_string(options.method);
    EXPECT_NEAR((out.estimate.centre_body_m - centre).norm(), 0.0, 2e-3) << to_string(options.method);
  }
}

TEST(CentreEstimator, OursUsesTheCircleFitOnceEnoughPointsArrive) {
  CentreEstimator est(ours_estimator_options(kR));
  const Eigen::Vector2d centre(0.05, 0.05);
  EXPECT_EQ(est.update(input_at(centre, 10), 0.1).source, CentreSource::TwoPoint);
  CentreEstimatorOutput out;
  for (int k = 11; k < 20; ++k) out = est.update(input_at(centre, k), 0.1);
  EXPECT_EQ(out.source, CentreSource::CircleFit);
  EXPECT_TRUE(out.circle_fit.usable());
}

TEST(CentreEstimator, OursWorksWithoutPing1d) {
  CentreEstimator est(ours_estimator_options(kR));
  const Eigen::Vector2d centre(-0.04, 0.06);
  CentreEstimatorOutput out;
  for (int k = 0; k < 40; ++k) {
    auto in = input_at(centre, k);
    in.down_wall_body_m.reset();
    out = est.update(in, 0.1);
  }
  EXPECT_EQ(out.source, CentreSource::CircleFit);
  EXPECT_NEAR((out.estimate.centre_body_m - centre).norm(), 0.0, 2e-3);
}

TEST(CentreEstimator, AnAmbiguousFirstReadingIsNotTrusted) {
  // Opposite beams (up and down) through a robot near the port wall: the two candidates are mirror
  // images and the inside test cannot tell them apart with noise. Ours must report a large variance.
  const Eigen::Vector2d centre(0.19, 0.0);
  CentreEstimator ours(ours_estimator_options(kR));
  const auto out = ours.update(input_at(centre, 0), 0.1);
  ASSERT_TRUE(out.measurement.has_value());
  EXPECT_GT(out.measurement->covariance_m2(0, 0), 0.01);
}

// fit_every_updates = 3: once a fit is usable, two updates in three only predict (fit_skipped, no
// measurement), the third refits over all the points added since; the centre is still found, and the
// schedule is part of the saved state (a restore in the middle of it replays exactly).
TEST(CentreEstimator, OursRefitsOnItsScheduleAndKeepsItInTheState) {
  CentreEstimatorOptions o = ours_estimator_options(kR);
  o.fit_every_updates = 3;
  CentreEstimator est(o);
  const Eigen::Vector2d centre(-0.03, 0.04);
  int k = 0;
  while (est.update(input_at(centre, k++), 0.1).source != CentreSource::CircleFit) ASSERT_LT(k, 30);
  std::string pattern;
  CentreEstimatorOutput out;
  for (int i = 0; i < 9; ++i) {
    out = est.update(input_at(centre, k++), 0.1);
    EXPECT_EQ(out.fit_skipped, !out.measurement.has_value());
    pattern += out.fit_skipped ? '-' : 'F';
  }
  EXPECT_EQ(pattern, "--F--F--F");
  EXPECT_NEAR((out.estimate.centre_body_m - centre).norm(), 0.0, 2e-3);
  const auto saved = est.state();  // one update into a new cycle
  const auto a1 = est.update(input_at(centre, k), 0.1), a2 = est.update(input_at(centre, k + 1), 0.1);
  est.reset();
  est.restore(saved);
  const auto b1 = est.update(input_at(centre, k), 0.1), b2 = est.update(input_at(centre, k + 1), 0.1);
  EXPECT_EQ(a1.fit_skipped, b1.fit_skipped);
  EXPECT_EQ(a2.fit_skipped, b2.fit_skipped);
  EXPECT_EQ(a2.estimate.centre_body_m, b2.estimate.centre_body_m);
  o.fit_every_updates = 0;
  EXPECT_EQ(validate(o).at(0), "CentreEstimatorOptions::fit_every_updates = 0: must be >= 1");
  o.fit_every_updates = 1;
  o.point_update_window_radius_fraction = -0.1;
  EXPECT_EQ(validate(o).at(0),
            "CentreEstimatorOptions::point_update_window_radius_fraction = -0.1: must be >= 0");
}

TEST(CentreEstimator, StateRestoreReplaysExactly) {
  CentreEstimator est(ours_estimator_options(kR));
  const Eigen::Vector2d centre(0.02, -0.02);
  for (int k = 0; k < 10; ++k) est.update(input_at(centre, k), 0.1);
  const auto saved = est.state();
  const auto a = est.update(input_at(centre, 10), 0.1);
  est.reset();
  est.restore(saved);
  const auto b = est.update(input_at(centre, 10), 0.1);
  EXPECT_EQ(a.estimate.centre_body_m, b.estimate.centre_body_m);
}

}  // namespace
}  // namespace pipescan::core
