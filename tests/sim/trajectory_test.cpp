// Tests of the vehicle trajectory: bounded smooth wander, following the axis, rates, determinism.
#include "pipescan/sim/trajectory.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pipescan::sim {
namespace {

TEST(Trajectory, StaysWithinTheOffsetBoundAndMovesForward) {
  const PipeModel pipe(PipeOptions{});
  TrajectoryOptions o;
  o.lateral_wander_m = 0.1;  // asks for more than the bound allows
  o.vertical_wander_m = 0.1;
  const Trajectory traj(o, pipe, 30.0, 3);
  double last_y = -1.0;
  for (double t = 0.0; t <= 30.0; t += 0.05) {
    const VehiclePose p = traj.pose(t);
    const Eigen::Vector2d axis = pipe.centreline_m(p.position_world_m.y());
    EXPECT_LE(std::hypot(p.position_world_m.x() - axis.x(), p.position_world_m.z() - axis.y()),
              o.max_offset_m + 1e-12);
    EXPECT_GT(p.position_world_m.y(), last_y);
    last_y = p.position_world_m.y();
  }
  EXPECT_NEAR(traj.pose(30.0).position_world_m.y(), 1.0 + 0.25 * 30.0, 0.5);
}

TEST(Trajectory, FollowsABendWithLagAndAlignsItsYaw) {
  PipeOptions po;
  po.bend.push_back({.start_m = 2.0, .end_m = 10.0, .lateral_offset_m = 0.2, .vertical_offset_m = 0.0});
  const PipeModel pipe(po);
  TrajectoryOptions o;
  o.lateral_wander_m = o.vertical_wander_m = 0.0;
  o.roll_wander_rad = o.pitch_wander_rad = o.yaw_wander_rad = 0.0;
  o.speed_wander_m_s = 0.0;
  const Trajectory traj(o, pipe, 40.0, 1);
  const VehiclePose mid = traj.pose(20.0);  // station 6: the steepest part of the bend
  const Eigen::Vector2d axis = pipe.centreline_m(mid.position_world_m.y());
  EXPECT_LT(mid.position_world_m.x(), axis.x());  // lags behind the bend, towards the old axis
  EXPECT_GT(mid.yaw_rad, 0.02);                   // nose to starboard, the way the axis turns
  const VehiclePose late = traj.pose(40.0);       // long after the bend: back on the axis
  EXPECT_NEAR(late.position_world_m.x(), 0.2, 1e-3);
  EXPECT_NEAR(late.yaw_rad, 0.0, 1e-6);
}

TEST(Trajectory, BodyRatesMatchTheAttitudeDerivativesForSmallAngles) {
  const PipeModel pipe(PipeOptions{});
  const Trajectory traj(TrajectoryOptions{}, pipe, 20.0, 9);
  for (double t = 1.0; t < 19.0; t += 1.7) {
    const VehiclePose a = traj.pose(t - 0.01), b = traj.pose(t + 0.01), p = traj.pose(t);
    EXPECT_NEAR(p.rates_frd_rad_s.x(), (b.roll_rad - a.roll_rad) / 0.02, 3e-3);
    EXPECT_NEAR(p.rates_frd_rad_s.y(), (b.pitch_rad - a.pitch_rad) / 0.02, 3e-3);
    EXPECT_NEAR(p.rates_frd_rad_s.z(), (b.yaw_rad - a.yaw_rad) / 0.02, 3e-3);
  }
}

TEST(Trajectory, AttitudeConventionsRotateTheBodyAxesAsDocumented) {
  const Eigen::Vector3d starboard = body_to_world(0.1, 0.0, 0.0) * Eigen::Vector3d::UnitX();
  EXPECT_LT(starboard.z(), 0.0);  // roll + : starboard side down
  const Eigen::Vector3d nose_up = body_to_world(0.0, 0.1, 0.0) * Eigen::Vector3d::UnitY();
  EXPECT_GT(nose_up.z(), 0.0);  // pitch + : nose up
  const Eigen::Vector3d nose_right = body_to_world(0.0, 0.0, 0.1) * Eigen::Vector3d::UnitY();
  EXPECT_GT(nose_right.x(), 0.0);  // yaw + : nose to starboard
}

TEST(Trajectory, SameSeedSamePosesOtherSeedOtherPoses) {
  const PipeModel pipe(PipeOptions{});
  const Trajectory a(TrajectoryOptions{}, pipe, 10.0, 5), b(TrajectoryOptions{}, pipe, 10.0, 5),
      c(TrajectoryOptions{}, pipe, 10.0, 6);
  EXPECT_EQ(a.pose(3.3).position_world_m, b.pose(3.3).position_world_m);
  EXPECT_NE(a.pose(3.3).position_world_m, c.pose(3.3).position_world_m);
}

TEST(Trajectory, StartOffsetDecaysWithTheFollowLag) {
  const PipeModel pipe(PipeOptions{});
  TrajectoryOptions o;
  o.lateral_wander_m = o.vertical_wander_m = 0.0;
  o.start_offset_x_m = 0.06;
  const Trajectory traj(o, pipe, 10.0, 1);
  EXPECT_NEAR(traj.pose(0.0).position_world_m.x(), 0.08 * std::tanh(0.06 / 0.08), 1e-9);
  EXPECT_NEAR(traj.pose(10.0).position_world_m.x(), 0.0, 1e-3);
}

}  // namespace
}  // namespace pipescan::sim
