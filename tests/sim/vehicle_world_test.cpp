// The Heavy flown through ArduSub's model in the world: full surge against the public figures,
// buoyancy drift with the thrusters off, a yaw step settling under stabilisation, the current
// carrying a drifting vehicle, the tether pulling back, a failed thruster showing in the wrench.
#include "pipescan/sim/vehicle/vehicle_world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "pipescan/sim/vehicle/ardusub_model.h"

namespace pipescan::sim {
namespace {

namespace mav = io::mavlink;
const MavSender kGcs{255, 190};

PipeOptions wide_pipe() {
  PipeOptions p;
  p.radius_m = 3.0;  // no wall in reach: the body's own dynamics
  p.length_m = 200.0;
  return p;
}

struct Flight {
  PipeModel pipe;
  VehicleWorld world;
  ArduSubModel sub;
  mav::ManualControl sticks;

  explicit Flight(const VehicleWorldOptions& w = {}, const ArduSubOptions& a = {},
                  const PipeOptions& p = wide_pipe())
      : pipe(p), world(pipe, w, 1), sub(a) {
    sticks.z = 500;
    sticks.target = 1;
  }
  void mode(std::uint32_t m) {
    mav::SetMode s;
    s.target_system = 1;
    s.base_mode = mav::mav_mode_flag::kCustomModeEnabled;
    s.custom_mode = m;
    sub.handle(s, kGcs, world.t_s());
  }
  void arm() {
    mav::CommandLong c;
    c.command = mav::mav_cmd::kComponentArmDisarm;
    c.target_system = 1;
    c.param1 = 1.0F;
    sub.handle(c, kGcs, world.t_s());
  }
  void fly(double seconds) {
    std::vector<mav::Message> notices;
    const double end = world.t_s() + seconds;
    while (world.t_s() < end - 1e-9) {
      sub.handle(sticks, kGcs, world.t_s());
      const RovState& s = world.state();
      const VehicleSense sense{s.pose[3],     s.pose[4],     s.pose[5], s.velocity[3],
                               s.velocity[4], s.velocity[5], s.pose[2], -world.pose().velocity_world_m_s.z()};
      world.step(mix_heavy_pwm_us(sub.step(world.t_s(), world.step_s(), sense, notices)));
    }
  }
  double forward_speed() const { return world.state().velocity[0]; }
};

VehicleWorldOptions untethered() {
  VehicleWorldOptions o;
  o.tether.enabled = false;
  return o;
}

TEST(VehicleWorld, FullSurgeReachesThePublicSpeeds) {
  Flight pilot(untethered());
  pilot.mode(mav::sub_mode::kAltHold);
  pilot.arm();
  pilot.sticks.x = 1000;
  pilot.fly(20.0);
  EXPECT_NEAR(pilot.forward_speed(), 1.0, 0.15);  // full stick at the default pilot gain: about 1 m/s

  ArduSubOptions full_gain;
  full_gain.pilot_gain = 1.0;  // JS_GAIN_MAX: full thrust
  Flight racer(untethered(), full_gain);
  racer.mode(mav::sub_mode::kAltHold);
  racer.arm();
  racer.sticks.x = 1000;
  racer.fly(20.0);
  EXPECT_NEAR(racer.forward_speed(), 1.5, 0.225);  // the ~1.5 m/s people report at full thrust
}

TEST(VehicleWorld, WithTheThrustersOffItSinksAtItsBuoyancyDriftAndStaysLevel) {
  Flight f(untethered());
  f.fly(15.0);  // disarmed
  const double sink_m_s = f.world.state().pose[2] / 15.0;
  EXPECT_NEAR(f.world.state().velocity[2], 0.131, 0.005);  // 2 N heavy against the heave damping
  EXPECT_GT(sink_m_s, 0.1);
  EXPECT_NEAR(f.world.state().pose[3], 0.0, 1e-6);
  EXPECT_NEAR(f.world.state().pose[4], 0.0, 1e-6);
}

TEST(VehicleWorld, AYawStepTurnsAtTheStickRateAndSettlesOnTheNewHeading) {
  Flight f(untethered());
  f.mode(mav::sub_mode::kAltHold);
  f.arm();
  f.fly(2.0);
  f.sticks.r = 500;
  f.fly(3.0);
  const double rate = f.world.state().velocity[5];
  EXPECT_GT(rate, 0.3);  // turning right
  f.sticks.r = 0;
  f.fly(0.5);
  const double released = f.world.state().pose[5];
  f.fly(2.0);
  const double settled = f.world.state().pose[5];
  f.fly(5.0);
  EXPECT_NEAR(settled, released, 0.15);                 // a brief overshoot at most
  EXPECT_NEAR(f.world.state().pose[5], settled, 0.02);  // then held
  EXPECT_NEAR(f.world.state().velocity[5], 0.0, 0.01);
}

TEST(VehicleWorld, TheCurrentCarriesADriftingVehicleAndTheTetherPullsBack) {
  VehicleWorldOptions o = untethered();
  o.current.along_pipe_m_s = 0.2;
  o.body.buoyancy_n = o.body.weight_n;  // trimmed neutral
  Flight drift(o);
  drift.fly(30.0);
  EXPECT_NEAR(drift.world.pose().velocity_world_m_s.y(), 0.2, 0.01);

  o.tether.enabled = true;
  o.tether.entry_station_m = -50.0;  // 50 m of tether already out
  Flight tethered(o);
  tethered.fly(30.0);
  EXPECT_LT(tethered.world.pose().velocity_world_m_s.y(), 0.19);
  EXPECT_GT(tethered.world.pose().velocity_world_m_s.y(), 0.0);
}

TEST(VehicleWorld, ACrossFlowPushesADriftingVehicleToStarboardAgainstTheWall) {
  VehicleWorldOptions o = untethered();
  o.current.cross_m_s = 0.05;
  o.body.buoyancy_n = o.body.weight_n;
  PipeOptions narrow;  // the 46 cm pipe
  Flight f(o, {}, narrow);
  const double x0 = f.world.pose().position_world_m.x();
  f.fly(1.0);
  EXPECT_GT(f.world.pose().velocity_world_m_s.x(), 0.005) << "drifting to starboard";
  f.fly(20.0);
  EXPECT_GT(f.world.pose().position_world_m.x() - x0, 0.015) << "as far as the wall lets it";
  EXPECT_FALSE(f.world.contacts().empty());
  EXPECT_NEAR(f.world.pose().velocity_world_m_s.x(), 0.0, 0.01) << "held by the wall";
}

TEST(VehicleWorld, AFailedThrusterGivesNoThrust) {
  Flight f(untethered());
  f.mode(mav::sub_mode::kManual);
  f.arm();
  f.world.set_thruster_efficiency(0, 0.0);
  f.sticks.x = 1000;
  f.fly(1.0);
  EXPECT_EQ(f.world.thrust_n()[0], 0.0);
  EXPECT_NE(f.world.thrust_n()[2], 0.0);
  EXPECT_GT(std::abs(f.world.state().velocity[5]), 0.01);  // the lost moment turns it
}

}  // namespace
}  // namespace pipescan::sim
