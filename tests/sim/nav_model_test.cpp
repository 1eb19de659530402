// The simulated vehicle's navigation sensors: the accelerometer reads the body's specific force (the
// motion's acceleration less gravity, in FRD) with its bias and noise; the attitude carries its bias.
#include "pipescan/sim/nav_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pipescan::sim {
namespace {

NavOptions exact() {
  NavOptions o;
  o.depth_noise_m = o.attitude_noise_rad = o.gyro_noise_rad_s = o.gyro_bias_rad_s = 0.0;
  o.accel_noise_m_s2 = o.accel_bias_m_s2 = o.attitude_bias_rad = 0.0;
  return o;
}

// A level body accelerating 0.5 m/s^2 to starboard (world x) and 0.2 m/s^2 up.
VehiclePose pose_at(double t_s) {
  VehiclePose p;
  p.t_s = t_s;
  p.velocity_world_m_s = Eigen::Vector3d(0.5 * t_s, 0.1, 0.2 * t_s);
  return p;
}

TEST(NavModel, TheAccelerometerReadsTheSpecificForceInFrd) {
  NavModel nav(exact(), 1);
  nav.sample(pose_at(0.0));
  const NavSample s = nav.sample(pose_at(0.1));
  // FRD: forward 0, right 0.5, down -(g + 0.2).
  EXPECT_NEAR(s.accel_frd_m_s2.x(), 0.0, 1e-9);
  EXPECT_NEAR(s.accel_frd_m_s2.y(), 0.5, 1e-9);
  EXPECT_NEAR(s.accel_frd_m_s2.z(), -(exact().gravity_m_s2 + 0.2), 1e-9);
}

TEST(NavModel, TheImuErrorsAreItsBiasAndNoiseDrawnFromTheirOwnStream) {
  NavOptions o = exact();
  o.accel_bias_m_s2 = 0.04;
  o.accel_noise_m_s2 = 0.03;
  o.attitude_bias_rad = 0.0035;
  NavModel nav(o, 7);
  double sum_y = 0.0, sum_sq_y = 0.0, roll = 0.0;
  const int n = 4000;
  VehiclePose still;
  for (int k = 0; k < n; ++k) {
    still.t_s = 0.01 * k;
    const NavSample s = nav.sample(still);
    sum_y += s.accel_frd_m_s2.y();
    sum_sq_y += s.accel_frd_m_s2.y() * s.accel_frd_m_s2.y();
    roll = s.roll_rad;
  }
  const double mean = sum_y / n, sd = std::sqrt(sum_sq_y / n - mean * mean);
  EXPECT_LE(std::abs(mean), 0.04 + 0.003);  // the bias, within [-b, b]
  EXPECT_NEAR(sd, 0.03, 0.002);
  EXPECT_LE(std::abs(roll), 0.0035 + 1e-12);
  EXPECT_NE(roll, 0.0);
  // The depth's noise is not moved by the new stream: same seed, same depths with and without it.
  NavOptions plain = exact();
  plain.depth_noise_m = o.depth_noise_m = 0.003;
  NavModel a(plain, 7), b(o, 7);
  for (int k = 0; k < 10; ++k) EXPECT_EQ(a.sample(still).depth_m, b.sample(still).depth_m);
}

}  // namespace
}  // namespace pipescan::sim
