// Telemetry to SI: depth from pressure against hand-computed values, attitude and IMU units, source
// filtering, surface pressure from the first sample, options validation.
#include "pipescan/io/mavlink/telemetry_units.h"

#include <gtest/gtest.h>

#include <stdexcept>

namespace pipescan::io::mavlink {
namespace {

FrameView from(std::uint8_t sysid, std::uint8_t compid) {
  FrameView f;
  f.sysid = sysid;
  f.compid = compid;
  f.crc_checked = true;
  return f;
}
const FrameView kAutopilot = from(1, 1);

ScaledPressure2 pressure2(float press_abs_hpa, std::uint32_t t_ms = 0) {
  ScaledPressure2 m;
  m.time_boot_ms = t_ms;
  m.press_abs = press_abs_hpa;
  m.temperature = 1850;
  return m;
}

TEST(TelemetryUnits, DepthFromPressureMatchesHandComputedValues) {
  // 10 000 Pa over one atmosphere: 10000 / (997 * 9.80665) = 1.022784566677962 m (fresh water).
  EXPECT_NEAR(depth_from_pressure_m(111325.0, 101325.0, 997.0, 9.80665), 1.022784566677962, 1e-12);
  // ArduSub's own rule, 9800 Pa/m: 10000 / 9800 = 1.0204081632653061 m.
  EXPECT_NEAR(depth_from_pressure_m(111325.0, 101325.0, 9800.0 / 9.80665, 9.80665), 1.0204081632653061,
              1e-12);
  // Sea water, 1025 kg/m^3: 0.9948450858321252 m.
  EXPECT_NEAR(depth_from_pressure_m(111325.0, 101325.0, 1025.0, 9.80665), 0.9948450858321252, 1e-12);
  // Above the surface reads negative.
  EXPECT_LT(depth_from_pressure_m(101000.0, 101325.0, 997.0, 9.80665), 0.0);
}

TEST(TelemetryUnits, UnitConversions) {
  EXPECT_DOUBLE_EQ(hpa_to_pa(1013.25), 101325.0);
  EXPECT_DOUBLE_EQ(mrad_s_to_rad_s(250.0), 0.25);
  EXPECT_DOUBLE_EQ(milli_g_to_m_s2(-1000.0), -9.80665);
  EXPECT_DOUBLE_EQ(cdeg_c_to_deg_c(1850.0), 18.5);
}

TEST(TelemetryUnits, ScaledPressure2GivesDepthWithTheDefaults) {
  TelemetryConverter c;
  // The §1.9 vector's value: 1113.25 hPa (exact in float) = 111325 Pa.
  const auto s = c.convert(kAutopilot, pressure2(1113.25F, 123456), 1700000000.5);
  ASSERT_TRUE(s);
  EXPECT_DOUBLE_EQ(s->t_s, 1700000000.5);
  EXPECT_EQ(s->msgid, msgid::kScaledPressure2);
  EXPECT_NEAR(*s->depth_m, 1.022784566677962, 1e-9);
  EXPECT_DOUBLE_EQ(*s->pressure_pa, 111325.0);
  EXPECT_DOUBLE_EQ(*s->temperature_deg_c, 18.5);
  EXPECT_DOUBLE_EQ(*s->time_boot_s, 123.456);
  EXPECT_FALSE(s->attitude);
}

TEST(TelemetryUnits, OtherPressureInstancesAreNotTheDepthSensor) {
  TelemetryConverter c;
  ScaledPressure enclosure;
  enclosure.press_abs = 1013.0F;
  EXPECT_FALSE(c.convert(kAutopilot, enclosure, 0.0));
  TelemetryUnitsOptions sitl;
  sitl.depth_source = DepthSource::ScaledPressure;
  TelemetryConverter c0(sitl);
  EXPECT_TRUE(c0.convert(kAutopilot, enclosure, 0.0));
  EXPECT_FALSE(c0.convert(kAutopilot, pressure2(1100.0F), 0.0));
}

TEST(TelemetryUnits, SurfacePressureFromTheFirstSample) {
  TelemetryUnitsOptions o;
  o.surface_pressure_from_first_sample = true;
  TelemetryConverter c(o);
  EXPECT_FALSE(c.surface_pressure_pa());
  const auto first = c.convert(kAutopilot, pressure2(1013.0F), 0.0);
  ASSERT_TRUE(first);
  EXPECT_DOUBLE_EQ(*first->depth_m, 0.0);
  EXPECT_DOUBLE_EQ(*c.surface_pressure_pa(), 101300.0);
  // 5000 Pa more: 5000 / (997 * 9.80665) = 0.511392283338981 m.
  EXPECT_NEAR(*c.convert(kAutopilot, pressure2(1063.0F), 1.0)->depth_m, 0.511392283338981, 1e-9);
  c.reset();
  EXPECT_FALSE(c.surface_pressure_pa());
}

TEST(TelemetryUnits, VfrHudAltIsMinusDepthWhenChosen) {
  TelemetryUnitsOptions o;
  o.depth_source = DepthSource::VfrHudAlt;
  TelemetryConverter c(o);
  VfrHud hud;
  hud.alt = -1.234F;
  EXPECT_NEAR(*c.convert(kAutopilot, hud, 0.0)->depth_m, 1.234, 1e-6);
  EXPECT_FALSE(TelemetryConverter{}.convert(kAutopilot, hud, 0.0));
}

TEST(TelemetryUnits, AttitudeInRadiansAndRadiansPerSecond) {
  TelemetryConverter c;
  Attitude a;
  a.time_boot_ms = 2000;
  a.roll = 0.01F;
  a.pitch = -0.02F;
  a.yaw = 1.5708F;
  a.rollspeed = 0.5F;
  a.yawspeed = -0.25F;
  const auto s = c.convert(kAutopilot, a, 3.0);
  ASSERT_TRUE(s && s->attitude);
  EXPECT_DOUBLE_EQ(s->attitude->roll_rad, static_cast<double>(0.01F));
  EXPECT_DOUBLE_EQ(s->attitude->pitch_rad, static_cast<double>(-0.02F));
  EXPECT_DOUBLE_EQ(s->attitude->yaw_rad, static_cast<double>(1.5708F));
  EXPECT_DOUBLE_EQ(s->attitude->rollspeed_rad_s, 0.5);
  EXPECT_DOUBLE_EQ(s->attitude->yawspeed_rad_s, -0.25);
  EXPECT_DOUBLE_EQ(*s->time_boot_s, 2.0);
  const core::NavSample nav = to_nav_sample(*s);
  EXPECT_DOUBLE_EQ(nav.t_s, 3.0);
  EXPECT_FALSE(nav.depth_m);
  ASSERT_TRUE(nav.attitude_rpy_rad && nav.rates_body_rad_s);
  EXPECT_DOUBLE_EQ((*nav.attitude_rpy_rad)[2], static_cast<double>(1.5708F));
  EXPECT_DOUBLE_EQ((*nav.rates_body_rad_s)[0], 0.5);
}

TEST(TelemetryUnits, ImuRatesFromMilliradiansAndAccelFromMilliG) {
  TelemetryConverter c;
  RawImu raw;
  raw.xgyro = 100;  // mrad/s
  raw.ygyro = -50;
  raw.zgyro = 1;
  raw.zacc = -1000;  // mG: level and at rest
  raw.temperature = 2512;
  const auto s = c.convert(kAutopilot, raw, 0.0);
  ASSERT_TRUE(s && s->gyro_body_rad_s && s->accel_body_m_s2);
  EXPECT_DOUBLE_EQ((*s->gyro_body_rad_s)[0], 0.1);
  EXPECT_DOUBLE_EQ((*s->gyro_body_rad_s)[1], -0.05);
  EXPECT_DOUBLE_EQ((*s->gyro_body_rad_s)[2], 0.001);
  EXPECT_DOUBLE_EQ((*s->accel_body_m_s2)[2], -9.80665);
  EXPECT_EQ(*s->imu_instance, 0);
  EXPECT_DOUBLE_EQ(*s->temperature_deg_c, 25.12);
  // The core view takes the gyro as body rates when there is no ATTITUDE.
  EXPECT_DOUBLE_EQ((*to_nav_sample(*s).rates_body_rad_s)[0], 0.1);

  ScaledImu2 imu2;
  imu2.time_boot_ms = 500;
  imu2.zgyro = 2000;
  const auto s2 = c.convert(kAutopilot, imu2, 0.0);
  ASSERT_TRUE(s2);
  EXPECT_DOUBLE_EQ((*s2->gyro_body_rad_s)[2], 2.0);
  EXPECT_EQ(*s2->imu_instance, 1);
  EXPECT_FALSE(s2->temperature_deg_c);  // 0 = unknown

  TelemetryUnitsOptions raw_counts;
  raw_counts.raw_imu_is_scaled = false;
  EXPECT_FALSE(TelemetryConverter(raw_counts).convert(kAutopilot, raw, 0.0));
}

TEST(TelemetryUnits, OnlyTheConfiguredSourceCounts) {
  TelemetryConverter c;
  EXPECT_FALSE(c.convert(from(1, 191), Attitude{}, 0.0));  // a BlueOS service, not the autopilot
  EXPECT_TRUE(c.convert(from(7, 1), Attitude{}, 0.0));     // any sysid by default
  TelemetryUnitsOptions o;
  o.source_sysid = 1;
  o.source_compid.reset();
  TelemetryConverter c1(o);
  EXPECT_FALSE(c1.convert(from(7, 1), Attitude{}, 0.0));
  EXPECT_TRUE(c1.convert(from(1, 191), Attitude{}, 0.0));
  EXPECT_FALSE(c.convert(kAutopilot, Heartbeat{}, 0.0));  // carries no telemetry
}

TEST(TelemetryUnits, ValidateNamesEachBrokenField) {
  EXPECT_TRUE(validate(TelemetryUnitsOptions{}).empty());
  TelemetryUnitsOptions o;
  o.fluid_density_kg_m3 = 0.0;
  o.gravity_m_s2 = 98.0;
  o.surface_pressure_pa = 1013.25;  // hPa by mistake
  const auto problems = validate(o);
  ASSERT_EQ(problems.size(), 3U);
  EXPECT_NE(problems[0].find("TelemetryUnitsOptions::fluid_density_kg_m3 = 0"), std::string::npos)
      << problems[0];
  EXPECT_NE(problems[2].find("surface_pressure_pa"), std::string::npos);
  EXPECT_THROW(TelemetryConverter{o}, std::invalid_argument);
}

TEST(TelemetryUnits, DepthSourceNamesRoundTrip) {
  for (const DepthSource s : {DepthSource::ScaledPressure, DepthSource::ScaledPressure2,
                              DepthSource::ScaledPressure3, DepthSource::VfrHudAlt}) {
    EXPECT_EQ(parse_depth_source(to_string(s)), s);
  }
  EXPECT_FALSE(parse_depth_source("bar30"));
}

}  // namespace
}  // namespace pipescan::io::mavlink
