#include "pipescan/core/centre/centring_controller.h"

#include <gtest/gtest.h>

namespace pipescan::core {
namespace {

CentringInput centred() {
  CentringInput in;
  in.centre_valid = true;
  in.centre_body_m = Eigen::Vector2d::Zero();
  in.centre_variance_m2 = Eigen::Vector2d::Constant(1e-4);
  return in;
}

TEST(CentringController, PositiveLateralOffsetThrustsTowardsStarboard) {
  CentringController c;
  CentringInput in = centred();
  in.centre_body_m = Eigen::Vector2d(0.05, 0.0);  // the centre is to starboard of the robot
  const auto cmd = c.update(in, 0.1);
  EXPECT_GT(cmd.sway, 0.0);
  // (K_P e_x) w_x, no derivative on the first sample.
  EXPECT_NEAR(cmd.sway, 4.0 * 0.05 * (1.0 / (1.0 + 1e-4)), 1e-12);
  CentringController d;
  in.centre_body_m.x() = -0.05;
  EXPECT_LT(d.update(in, 0.1).sway, 0.0);
}

TEST(CentringController, WeightsScaleTheLateralCommand) {
  CentringControllerOptions o;
  o.confidence_scale_m2 = 0.01;
  CentringController c(o);
  CentringInput in = centred();
  in.centre_body_m.x() = 0.05;
  in.centre_variance_m2.x() = 0.01;  // w_x = 0.5
  const auto cmd = c.update(in, 0.1);
  EXPECT_DOUBLE_EQ(cmd.weight_x, 0.5);
  EXPECT_NEAR(cmd.sway, 0.5 * 4.0 * 0.05, 1e-12);
}

TEST(CentringController, CentreAboveRaisesTheDepthTargetOnlyWhenConfident) {
  CentringControllerOptions o;
  o.depth_confidence_threshold = 0.9;
  CentringController c(o);
  CentringInput in = centred();
  in.height_m = -2.0;
  in.centre_body_m.y() = 0.1;  // centre 10 cm above
  auto cmd = c.update(in, 0.1);
  EXPECT_TRUE(cmd.height_target_updated);
  EXPECT_NEAR(cmd.height_target_m, -1.9, 1e-12);
  EXPECT_GT(cmd.heave, 0.0);  // up
  in.centre_body_m.y() = -0.1;
  in.centre_variance_m2.y() = 1.0;  // w_z = 0.5 < tau: keep the old target
  cmd = c.update(in, 0.1);
  EXPECT_FALSE(cmd.height_target_updated);
  EXPECT_NEAR(cmd.height_target_m, -1.9, 1e-12);
  EXPECT_GT(cmd.heave, 0.0);
}

TEST(CentringController, ForwardThrustOnlyInsideTheTolerance) {
  CentringController c;
  CentringInput in = centred();
  in.centre_body_m = Eigen::Vector2d(0.02, 0.01);
  auto cmd = c.update(in, 0.1);
  EXPECT_TRUE(cmd.forward_enabled);
  EXPECT_DOUBLE_EQ(cmd.surge, 0.2);
  in.centre_body_m = Eigen::Vector2d(0.06, 0.0);
  cmd = c.update(in, 0.1);
  EXPECT_FALSE(cmd.forward_enabled);
  EXPECT_EQ(cmd.surge, 0.0);
  in.centre_valid = false;
  in.centre_body_m = Eigen::Vector2d::Zero();
  cmd = c.update(in, 0.1);
  EXPECT_EQ(cmd.surge, 0.0);
  EXPECT_EQ(cmd.sway, 0.0);
}

TEST(CentringController, AttitudeCommandsOpposeTheTiltAndTheHeadingDrift) {
  CentringController c;
  CentringInput in = centred();
  in.roll_rad = 0.1;    // starboard down
  in.pitch_rad = -0.1;  // nose down
  auto cmd = c.update(in, 0.1);
  EXPECT_LT(cmd.roll, 0.0);
  EXPECT_GT(cmd.pitch, 0.0);
  // Yaw right at 0.5 rad/s for 1 s: psi_hat = 0.5; the hold commands yaw left.
  in = centred();
  for (int k = 0; k < 10; ++k)
    cmd = c.update(
        [&] {
          auto i = in;
          i.yaw_rate_rad_s = 0.5;
          return i;
        }(),
        0.1);
  EXPECT_NEAR(cmd.yaw_estimate_rad, 0.5, 1e-12);
  cmd = c.update(in, 0.1);
  EXPECT_LT(cmd.yaw, 0.0);
  EXPECT_NEAR(cmd.yaw, -1.5 * 0.5, 1e-12);
}

TEST(CentringController, CommandsAreClippedAndNonFiniteInputIsSafe) {
  CentringController c;
  CentringInput in = centred();
  in.centre_body_m.x() = 10.0;
  EXPECT_DOUBLE_EQ(c.update(in, 0.1).sway, 1.0);
  in.centre_body_m.x() = std::nan("");
  const auto cmd = c.update(in, 0.1);
  EXPECT_EQ(cmd.sway, 0.0);
  EXPECT_TRUE(std::isfinite(cmd.heave));
}

// A side load the PD answers with a steady error: the integral adds thrust while the error lasts, up to
// its limit, and only while the command is applied and the output is not saturated towards the error.
TEST(CentringController, TheLateralIntegralGrowsOnlyWhileItCanActAndWithinItsLimit) {
  CentringControllerOptions o;
  o.kp_x_per_m = 1.0;
  o.kd_x_s_per_m = 0.0;
  o.ki_x_per_m_s = 0.5;
  o.integral_limit = 0.1;
  CentringController c(o);
  CentringInput in = centred();
  in.centre_body_m.x() = 0.02;
  const double w = 1.0 / (1.0 + 1e-4);
  double sway = 0.0;
  for (int i = 0; i < 10; ++i) sway = c.update(in, 0.1).sway;  // 1 s: integral 0.02 m s
  EXPECT_NEAR(sway, w * (0.02 + 0.5 * 0.02), 1e-9);
  in.applied = false;  // held: neutral went out instead
  for (int i = 0; i < 50; ++i) c.update(in, 0.1);
  EXPECT_NEAR(c.state().integral_x_m_s, 0.02, 1e-9) << "no integration while held";
  in.applied = true;
  for (int i = 0; i < 1000; ++i) sway = c.update(in, 0.1).sway;
  EXPECT_NEAR(sway, w * 0.02 + 0.1, 1e-9) << "the integral's share stops at integral_limit";
}

TEST(CentringController, NoWindupWhileTheOutputIsSaturated) {
  CentringControllerOptions o;
  o.kd_x_s_per_m = 0.0;
  o.ki_x_per_m_s = 1.0;
  o.integral_limit = 1.0;
  CentringController c(o);
  CentringInput in = centred();
  in.centre_body_m.x() = 0.5;  // K_P e_x = 2: saturated
  for (int i = 0; i < 100; ++i) EXPECT_DOUBLE_EQ(c.update(in, 0.1).sway, 1.0);
  EXPECT_DOUBLE_EQ(c.state().integral_x_m_s, 0.0);
  in.centre_body_m.x() = -0.01;  // the error reverses: the command follows at once
  EXPECT_LT(c.update(in, 0.1).sway, 0.0);
}

TEST(CentringController, TheRateLimitBoundsEachCommandsStep) {
  CentringControllerOptions o;
  o.kd_x_s_per_m = 0.0;
  o.max_command_rate_per_s = 2.0;
  CentringController c(o);
  CentringInput in = centred();
  in.centre_body_m.x() = 0.2;  // K_P e_x = 0.8
  EXPECT_NEAR(c.update(in, 0.1).sway, 0.2, 1e-12);
  EXPECT_NEAR(c.update(in, 0.1).sway, 0.4, 1e-12);
  in.applied = false;  // neutral was sent: the next step starts from zero
  EXPECT_NEAR(c.update(in, 0.1).sway, 0.2, 1e-12);
  in.applied = true;
  EXPECT_NEAR(c.update(in, 0.1).sway, 0.2, 1e-12) << "one step from the neutral that went out";
  EXPECT_NEAR(c.update(in, 0.1).sway, 0.4, 1e-12);
  CentringControllerOptions bad = o;
  bad.max_command_rate_per_s = -1.0;
  bad.integral_limit = 2.0;
  EXPECT_EQ(validate(bad).size(), 2U);
}

}  // namespace
}  // namespace pipescan::core
