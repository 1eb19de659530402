// ArduSub as the emulator plays it: identity, arming and modes with their acks (SET_MODE acked as
// command 11), sticks only from SYSID_MYGCS ("arms but does not move" with another sysid), the
// joystick's gain, both failsafes, and a closed loop through mixing, T200s and the 6-DOF body where
// depth hold holds a Heavy that is 2 N heavy and stabilise rights a roll.
#include "pipescan/sim/vehicle/ardusub_model.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "pipescan/sim/vehicle/rov_dynamics.h"
#include "pipescan/sim/vehicle/t200_thruster.h"

namespace pipescan::sim {
namespace {

namespace mav = io::mavlink;
const MavSender kGcs{255, 190};

mav::CommandLong arm_command(bool on) {
  mav::CommandLong c;
  c.command = mav::mav_cmd::kComponentArmDisarm;
  c.target_system = 1;
  c.param1 = on ? 1.0F : 0.0F;
  return c;
}

mav::ManualControl sticks(std::int16_t x, std::int16_t z = 500) {
  mav::ManualControl m;
  m.x = x;
  m.z = z;
  m.target = 1;
  return m;
}

template <class T>
const T* reply(const std::vector<mav::Message>& replies) {
  for (const auto& r : replies)
    if (const auto* t = std::get_if<T>(&r)) return t;
  return nullptr;
}

TEST(ArduSubModel, BootsDisarmedInManualAndHeartbeatsAsArduSub) {
  const ArduSubModel sub;
  const mav::Heartbeat h = sub.heartbeat();
  EXPECT_EQ(h.type, mav::mav_type::kSubmarine);
  EXPECT_EQ(h.autopilot, mav::mav_autopilot::kArdupilotmega);
  EXPECT_EQ(h.custom_mode, mav::sub_mode::kManual);
  EXPECT_EQ(h.system_status, mav::mav_state::kStandby);
  EXPECT_EQ(h.base_mode & mav::mav_mode_flag::kSafetyArmed, 0);
  EXPECT_NE(h.base_mode & mav::mav_mode_flag::kCustomModeEnabled, 0);
}

TEST(ArduSubModel, ArmsAndChangesModeWithTheAcksArduPilotSends) {
  ArduSubModel sub;
  const auto armed = sub.handle(arm_command(true), {7, 1}, 0.0);  // COMMAND_LONG is not sysid-filtered
  ASSERT_TRUE(reply<mav::CommandAck>(armed));
  EXPECT_EQ(reply<mav::CommandAck>(armed)->command, mav::mav_cmd::kComponentArmDisarm);
  EXPECT_EQ(reply<mav::CommandAck>(armed)->result, mav::mav_result::kAccepted);
  EXPECT_TRUE(sub.armed());
  EXPECT_EQ(sub.heartbeat().system_status, mav::mav_state::kActive);
  mav::SetMode alt_hold;
  alt_hold.target_system = 1;
  alt_hold.base_mode = mav::mav_mode_flag::kCustomModeEnabled;
  alt_hold.custom_mode = mav::sub_mode::kAltHold;
  const auto changed = sub.handle(alt_hold, kGcs, 0.1);
  ASSERT_TRUE(reply<mav::CommandAck>(changed));
  EXPECT_EQ(reply<mav::CommandAck>(changed)->command, mav::msgid::kSetMode);  // the quirk: 11
  EXPECT_EQ(sub.mode(), mav::sub_mode::kAltHold);
  mav::CommandLong guided;
  guided.command = mav::mav_cmd::kDoSetMode;
  guided.target_system = 1;
  guided.param1 = mav::mav_mode_flag::kCustomModeEnabled;
  guided.param2 = static_cast<float>(mav::sub_mode::kGuided);
  const auto refused = sub.handle(guided, kGcs, 0.2);
  EXPECT_EQ(reply<mav::CommandAck>(refused)->result, mav::mav_result::kDenied);
  ASSERT_TRUE(reply<mav::Statustext>(refused));
  EXPECT_EQ(sub.mode(), mav::sub_mode::kAltHold);
}

TEST(ArduSubModel, OnlySysidMygcsDrivesAndTheGainScalesTheSticks) {
  ArduSubModel sub;
  sub.handle(arm_command(true), kGcs, 0.0);
  sub.handle(sticks(1000), {245, 190}, 0.1);  // another sysid: dropped in silence
  EXPECT_EQ(sub.rc_us()[4], 1500);
  sub.handle(sticks(1000), kGcs, 0.2);
  EXPECT_EQ(sub.rc_us()[4], 1700);  // 1500 + 0.4 * 0.5 * 1000
  std::vector<mav::Message> notices;
  const MotorAxes axes = sub.step(0.25, 0.05, {}, notices);
  EXPECT_DOUBLE_EQ(axes.forward, 0.5);
  EXPECT_DOUBLE_EQ(axes.climb, 0.0);  // z = 500 is neutral
}

TEST(ArduSubModel, PilotInputAndGcsFailsafesDisarm) {
  ArduSubModel sub;
  sub.handle(arm_command(true), kGcs, 0.0);
  std::vector<mav::Message> notices;
  for (double t = 0.0; t < 2.9; t += 0.1) {
    sub.handle(sticks(0), kGcs, t);
    sub.step(t, 0.1, {}, notices);
  }
  EXPECT_TRUE(sub.armed());
  sub.step(2.9 + 3.05, 0.1, {}, notices);  // 3 s with no pilot input
  EXPECT_FALSE(sub.armed());
  ASSERT_TRUE(reply<mav::Statustext>(notices));
  EXPECT_EQ(reply<mav::Statustext>(notices)->text_view(), "Lost manual control");

  ArduSubModel gcs;
  mav::Heartbeat beat;
  beat.type = mav::mav_type::kGcs;
  gcs.handle(beat, kGcs, 0.0);
  gcs.handle(arm_command(true), kGcs, 0.0);
  notices.clear();
  for (double t = 0.0; t < 5.5; t += 0.1) {
    gcs.handle(sticks(0), kGcs, t);  // sticks keep coming, the heartbeat stopped at 0
    gcs.step(t, 0.1, {}, notices);
  }
  EXPECT_FALSE(gcs.armed());
  EXPECT_EQ(reply<mav::Statustext>(notices)->text_view(), "Lost GCS heartbeat");
}

// The whole vehicle side: autopilot axes -> mixing -> T200 lag -> wrench -> 6-DOF body.
struct ClosedLoop {
  ArduSubModel sub;
  RovDynamics rov;
  std::vector<T200Thruster> motors = std::vector<T200Thruster>(kHeavyMotors, T200Thruster(T200Options{}));
  RovState state;

  void run(double seconds, const mav::ManualControl& pilot) {
    const double dt = rov.options().step_s;
    std::vector<mav::Message> notices;
    for (double t = 0.0; t < seconds; t += dt) {
      sub.handle(pilot, kGcs, t);
      const VehicleSense sense{state.pose[3],     state.pose[4],     state.pose[5], state.velocity[3],
                               state.velocity[4], state.velocity[5], state.pose[2], vertical_speed()};
      const auto pwm = mix_heavy_pwm_us(sub.step(t, dt, sense, notices));
      std::array<double, kHeavyMotors> thrust{};
      for (int m = 0; m < kHeavyMotors; ++m) thrust[m] = motors[m].step(pwm[m], dt);
      rov.advance(state, heavy_wrench(thrust), dt);
    }
  }
  double vertical_speed() const {
    return (rotation_world_body(state.pose[3], state.pose[4], state.pose[5]) * state.velocity.head<3>()).z();
  }
};

TEST(ArduSubModel, DepthHoldHoldsAHeavyVehicleAndStabiliseRightsARoll) {
  ClosedLoop loop;
  mav::SetMode alt_hold;
  alt_hold.target_system = 1;
  alt_hold.base_mode = mav::mav_mode_flag::kCustomModeEnabled;
  alt_hold.custom_mode = mav::sub_mode::kAltHold;
  loop.sub.handle(alt_hold, kGcs, 0.0);
  loop.sub.handle(arm_command(true), kGcs, 0.0);
  loop.state.pose[2] = 1.0;   // 1 m deep
  loop.state.pose[3] = 0.25;  // rolled 14 deg
  loop.run(20.0, sticks(0));
  EXPECT_NEAR(loop.state.pose[2], 1.0, 0.05);  // unheld, it would have sunk 3 m
  EXPECT_NEAR(loop.state.pose[3], 0.0, 0.02);
  EXPECT_TRUE(loop.sub.armed());
  // Full throttle stick climbs at about the asked rate (0.5 m/s, gain 0.5: 0.25 m/s).
  const double before = loop.state.pose[2];
  loop.run(4.0, sticks(0, 1000));
  EXPECT_NEAR(before - loop.state.pose[2], 4.0 * 0.25, 0.3);
}

}  // namespace
}  // namespace pipescan::sim
