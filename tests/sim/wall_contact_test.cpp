// The hull against the wall: no contact when centred in the paper's 46 cm pipe (the hull's corners
// clear the wall by about 2 cm), a push back towards the axis when off-centre, a rest position where
// the spring balances a steady sway force, and a recorded contact at a dent in the crown.
#include "pipescan/sim/vehicle/wall_contact.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace pipescan::sim {
namespace {

PipeModel round_pipe(std::vector<DentOptions> dents = {}) {
  PipeOptions o;
  o.radius_m = 0.23;
  o.dent = std::move(dents);
  return PipeModel(o);
}

RovState at(double north_m, double east_m, double down_m) {
  RovState s;
  s.pose.head<3>() << north_m, east_m, down_m;
  return s;
}

TEST(WallContact, TheFramesMapAlongThePipe) {
  const Eigen::Vector3d ned(3.0, 0.1, 0.2);
  EXPECT_EQ(pipe_from_ned(ned), Eigen::Vector3d(0.1, 3.0, -0.2));  // starboard, along, up
  EXPECT_EQ(ned_from_pipe(pipe_from_ned(ned)), ned);
}

TEST(WallContact, CentredInThePapersPipeTheHullClearsTheWall) {
  const PipeModel pipe = round_pipe();
  const WallContact wall(pipe);
  std::vector<Contact> contacts;
  EXPECT_EQ(wall.wrench(at(5.0, 0.0, 0.0), 0.0, contacts), Vector6d::Zero());
  EXPECT_TRUE(contacts.empty());
  EXPECT_EQ(wall.hull_points_body_m().size(), 26u);
}

TEST(WallContact, OffCentreTheWallPushesBackTowardsTheAxis) {
  const PipeModel pipe = round_pipe();
  const WallContact wall(pipe);
  std::vector<Contact> contacts;
  const Vector6d starboard = wall.wrench(at(5.0, 0.05, 0.0), 1.5, contacts);
  EXPECT_LT(starboard[1], 0.0);  // pushed to port
  EXPECT_NEAR(starboard[0], 0.0, 1e-9);
  EXPECT_NEAR(starboard[5], 0.0, 1e-9);  // the box is symmetric fore and aft: no yaw
  ASSERT_FALSE(contacts.empty());
  for (const Contact& c : contacts) {
    EXPECT_EQ(c.t_s, 1.5);
    EXPECT_GT(c.penetration_m, 0.0);
    EXPECT_GT(c.point_pipe_m.x(), 0.0);  // on the starboard side
  }
  contacts.clear();
  const Vector6d down = wall.wrench(at(5.0, 0.0, 0.12), 0.0, contacts);
  EXPECT_LT(down[2], 0.0);  // pushed up
}

TEST(WallContact, ASteadySwayForceComesToRestAgainstTheWall) {
  const PipeModel pipe = round_pipe();
  const WallContact wall(pipe);
  const RovDynamics rov;
  RovState s = at(5.0, 0.0, 0.0);
  Vector6d push = Vector6d::Zero();
  push[1] = 20.0;
  push -= rov.restoring(s.pose);  // hold depth and attitude against weight and buoyancy
  std::vector<Contact> contacts;
  for (int k = 0; k < 2000; ++k) {  // 10 s
    contacts.clear();
    const Vector6d contact = wall.wrench(s, k * rov.options().step_s, contacts);
    rov.advance(s, push + contact, rov.options().step_s);
  }
  EXPECT_FALSE(contacts.empty());
  EXPECT_NEAR(s.velocity[1], 0.0, 1e-3);  // at rest
  double deepest = 0;
  for (const Contact& c : contacts) deepest = std::max(deepest, c.penetration_m);
  EXPECT_GT(deepest, 0.0);
  EXPECT_LT(deepest, 20.0 / WallContactOptions{}.stiffness_n_m);  // several points share the load
}

TEST(WallContact, ADentInTheCrownIsAContactAtItsStation) {
  DentOptions dent;
  dent.station_m = 5.0;
  dent.depth_m = 0.12;  // the crown comes down to 0.11 m from the axis; the hull top is 0.127 m up
  dent.clock_h = 12.0;
  const PipeModel pipe = round_pipe({dent});
  const WallContact wall(pipe);
  std::vector<Contact> contacts;
  EXPECT_EQ(wall.wrench(at(2.0, 0.0, 0.0), 0.0, contacts), Vector6d::Zero());  // before the dent
  const Vector6d under = wall.wrench(at(5.0, 0.0, 0.0), 0.0, contacts);
  EXPECT_GT(under[2], 0.0);  // pushed down, away from the crown
  ASSERT_FALSE(contacts.empty());
  for (const Contact& c : contacts) {
    EXPECT_NEAR(c.station_m, 5.0, 0.5 * WallContactOptions{}.hull_size_m.x() + 1e-9);
    EXPECT_GT(c.point_pipe_m.z(), 0.0);  // the top of the hull
  }
}

}  // namespace
}  // namespace pipescan::sim
