// The vehicle's acceleration in the sections' level frame from the accelerometer and the attitude: zero
// at rest in any attitude, a sideways or upward push where it is, whatever the roll and pitch.
#include "pipescan/core/nav/level_acceleration.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>

namespace pipescan::core {
namespace {

// The specific force an accelerometer on a body with this roll and pitch reads for a level-frame
// acceleration (east, down) in NED: f = R' (a - g).
Eigen::Vector3d specific_force(double roll, double pitch, const Eigen::Vector3d& a_ned) {
  const Eigen::Matrix3d r =
      (Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
          .toRotationMatrix();
  return r.transpose() * (a_ned - Eigen::Vector3d(0.0, 0.0, kStandardGravity_m_s2));
}

TEST(LevelAcceleration, AtRestItIsZeroInAnyAttitude) {
  for (const double roll : {0.0, 0.3, -0.5})
    for (const double pitch : {0.0, 0.2, -0.4}) {
      const Eigen::Vector2d a =
          level_acceleration(specific_force(roll, pitch, Eigen::Vector3d::Zero()), roll, pitch);
      EXPECT_NEAR(a.norm(), 0.0, 1e-12) << roll << " " << pitch;
    }
}

TEST(LevelAcceleration, ASidewaysAndAnUpwardPushAreWhereTheyAre) {
  const double roll = 0.25, pitch = -0.15;
  // 0.3 m/s^2 to starboard (east with the heading north), 0.2 m/s^2 up (down = -0.2), 1 m/s^2 forward.
  const Eigen::Vector2d a = level_acceleration(specific_force(roll, pitch, {1.0, 0.3, -0.2}), roll, pitch);
  EXPECT_NEAR(a.x(), 0.3, 1e-12);
  EXPECT_NEAR(a.y(), 0.2, 1e-12);
  // Level and at rest, the accelerometer reads -1 g on its z (down) axis.
  EXPECT_NEAR(level_acceleration({0.0, 0.0, -kStandardGravity_m_s2}, 0.0, 0.0).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace pipescan::core
