#include "pipescan/sim/vehicle/autopilot_telemetry.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pipescan/core/options_check.h"
#include "pipescan/io/mavlink/telemetry_units.h"

namespace pipescan::sim {
namespace {

namespace mav = io::mavlink;

constexpr double kMilliGPerG = 1000.0;
constexpr double kMradPerRad = 1000.0;
constexpr double kUsPerS = 1e6;
constexpr std::int16_t kWaterTemperature_cdegC = 1850;  // 18.5 degC: a plausible Bar30 reading
constexpr double kMvPerV = 1000.0;
// SYS_STATUS sensor bits: 3D gyro, accel, absolute pressure, motor outputs.
constexpr std::uint32_t kSensorsPresent = 0x01 | 0x02 | 0x08 | 0x8000;

std::uint32_t boot_ms(double t_s) {
  return static_cast<std::uint32_t>(std::lround(std::max(0.0, t_s) * 1000.0));
}
std::int16_t to_int16(double v) {
  return static_cast<std::int16_t>(std::clamp(std::lround(v), -32768L, 32767L));
}
double interval_of(double hz) { return hz > 0.0 ? 1.0 / hz : 0.0; }

// What the emulated autopilot says of itself: ArduSub 4.1.0, official, on a Pixhawk-class board.
constexpr std::uint32_t kFirmwareMajor = 4, kFirmwareMinor = 1, kFirmwarePatch = 0, kFirmwareOfficial = 255;
// MAV_PROTOCOL_CAPABILITY as ArduSub's GCS_MAVLINK_Sub::capabilities() sets them.
constexpr std::uint64_t kMissionFloat = 1, kParamFloat = 2, kMissionInt = 4, kCommandInt = 8,
                        kSetAttitudeTarget = 64, kSetPositionTargetLocalNed = 128,
                        kSetPositionTargetGlobalInt = 256, kFlightTermination = 2048,
                        kCompassCalibration = 4096, kMavlink2 = 8192;

mav::AutopilotVersion autopilot_version() {
  mav::AutopilotVersion v;
  v.capabilities = kMissionFloat | kParamFloat | kMissionInt | kCommandInt | kSetAttitudeTarget |
                   kSetPositionTargetLocalNed | kSetPositionTargetGlobalInt | kFlightTermination |
                   kCompassCalibration | kMavlink2;
  v.flight_sw_version = kFirmwareMajor << 24 | kFirmwareMinor << 16 | kFirmwarePatch << 8 | kFirmwareOfficial;
  return v;
}

// Messages sent once on request (REQUEST_MESSAGE) that are no stream.
bool sent_on_request(std::uint32_t id) { return id == mav::msgid::kAutopilotVersion; }

}  // namespace

std::vector<std::string> validate(const TelemetryRates& r) {
  core::detail::OptionsCheck check("TelemetryRates");
  for (const auto& [name, hz] : {std::pair{"heartbeat_hz", r.heartbeat_hz},
                                 {"sys_status_hz", r.sys_status_hz},
                                 {"attitude_hz", r.attitude_hz},
                                 {"vfr_hud_hz", r.vfr_hud_hz},
                                 {"scaled_pressure2_hz", r.scaled_pressure2_hz},
                                 {"raw_imu_hz", r.raw_imu_hz}})
    check.rule(name, hz, std::isfinite(hz) && hz >= 0.0 && hz <= 400.0, "in [0, 400]");
  return check.messages();
}

TelemetryStreams::TelemetryStreams(const TelemetryRates& r) {
  core::detail::throw_if_invalid(validate(r));
  for (const auto& [id, hz] : {std::pair{mav::msgid::kHeartbeat, r.heartbeat_hz},
                               {mav::msgid::kSysStatus, r.sys_status_hz},
                               {mav::msgid::kAttitude, r.attitude_hz},
                               {mav::msgid::kVfrHud, r.vfr_hud_hz},
                               {mav::msgid::kScaledPressure2, r.scaled_pressure2_hz},
                               {mav::msgid::kRawImu, r.raw_imu_hz}})
    streams_[id] = {interval_of(hz), interval_of(hz), 0.0};
}

std::optional<mav::CommandAck> TelemetryStreams::command(const mav::CommandLong& c, double t_s) {
  mav::CommandAck ack;
  ack.command = c.command;
  const auto id = static_cast<std::uint32_t>(c.param1);
  const auto stream = streams_.find(id);
  if (c.command == mav::mav_cmd::kSetMessageInterval) {
    ack.result = mav::mav_result::kAccepted;
    if (stream == streams_.end()) {
      ack.result = mav::mav_result::kFailed;
    } else if (c.param2 == -1.0F) {
      stream->second.interval_s = 0.0;
    } else if (c.param2 == 0.0F) {
      stream->second.interval_s = stream->second.default_interval_s;
    } else if (c.param2 > 0.0F) {
      stream->second.interval_s = c.param2 / kUsPerS;
      stream->second.next_s = t_s;
    } else {
      ack.result = mav::mav_result::kDenied;
    }
    return ack;
  }
  if (c.command == mav::mav_cmd::kRequestMessage) {
    const bool known = stream != streams_.end() || sent_on_request(id);
    ack.result = known ? mav::mav_result::kAccepted : mav::mav_result::kFailed;
    if (known) once_.push_back(id);
    return ack;
  }
  if (c.command == mav::mav_cmd::kRequestAutopilotCapabilities) {  // param1 = 1: send them
    ack.result = c.param1 == 1.0F ? mav::mav_result::kAccepted : mav::mav_result::kFailed;
    if (c.param1 == 1.0F) once_.push_back(mav::msgid::kAutopilotVersion);
    return ack;
  }
  return std::nullopt;
}

void TelemetryStreams::due(double t_s, std::vector<std::uint32_t>& ids) {
  for (auto& [id, s] : streams_) {
    if (s.interval_s <= 0.0 || s.next_s > t_s) continue;
    ids.push_back(id);
    s.next_s = std::max(s.next_s + s.interval_s, t_s - s.interval_s);  // a stall never bursts
  }
  ids.insert(ids.end(), once_.begin(), once_.end());
  once_.clear();
}

std::optional<double> TelemetryStreams::interval_s(std::uint32_t msgid) const {
  const auto s = streams_.find(msgid);
  if (s == streams_.end() || s->second.interval_s <= 0.0) return std::nullopt;
  return s->second.interval_s;
}

mav::ScaledPressure2 scaled_pressure2_of(double t_s, const NavSample& s) {
  mav::ScaledPressure2 p;
  p.time_boot_ms = boot_ms(t_s);
  p.press_abs = static_cast<float>(s.pressure_pa / mav::kPaPerHpa);
  p.temperature = kWaterTemperature_cdegC;
  return p;
}

mav::Attitude attitude_of(double t_s, const NavSample& s) {
  mav::Attitude a;
  a.time_boot_ms = boot_ms(t_s);
  a.roll = static_cast<float>(s.roll_rad);
  a.pitch = static_cast<float>(s.pitch_rad);
  a.yaw = static_cast<float>(s.yaw_rad);
  a.rollspeed = static_cast<float>(s.gyro_frd_rad_s.x());
  a.pitchspeed = static_cast<float>(s.gyro_frd_rad_s.y());
  a.yawspeed = static_cast<float>(s.gyro_frd_rad_s.z());
  return a;
}

mav::RawImu raw_imu_of(double t_s, const NavSample& s) {
  mav::RawImu imu;
  imu.time_usec = static_cast<std::uint64_t>(boot_ms(t_s)) * 1000U;
  // The specific force in FRD, in ArduPilot's scaled mG (1 mG steps).
  imu.xacc = to_int16(kMilliGPerG * s.accel_frd_m_s2.x() / mav::kStandardGravity_m_s2);
  imu.yacc = to_int16(kMilliGPerG * s.accel_frd_m_s2.y() / mav::kStandardGravity_m_s2);
  imu.zacc = to_int16(kMilliGPerG * s.accel_frd_m_s2.z() / mav::kStandardGravity_m_s2);
  imu.xgyro = to_int16(kMradPerRad * s.gyro_frd_rad_s.x());
  imu.ygyro = to_int16(kMradPerRad * s.gyro_frd_rad_s.y());
  imu.zgyro = to_int16(kMradPerRad * s.gyro_frd_rad_s.z());
  return imu;
}

std::optional<mav::Message> telemetry_message(std::uint32_t msgid, const VehicleTelemetry& v) {
  switch (msgid) {
    case mav::msgid::kHeartbeat:
      return v.heartbeat;
    case mav::msgid::kAutopilotVersion:
      return autopilot_version();
    case mav::msgid::kAttitude:
      return attitude_of(v.t_s, v.nav);
    case mav::msgid::kScaledPressure2:
      return scaled_pressure2_of(v.t_s, v.nav);
    case mav::msgid::kRawImu:
      return raw_imu_of(v.t_s, v.nav);
    case mav::msgid::kVfrHud: {
      mav::VfrHud h;
      h.alt = static_cast<float>(-v.nav.depth_m);
      h.climb = static_cast<float>(v.climb_m_s);
      double heading_deg = std::fmod(v.nav.yaw_rad * 180.0 / std::numbers::pi, 360.0);
      if (heading_deg < 0.0) heading_deg += 360.0;
      h.heading = static_cast<std::int16_t>(std::lround(heading_deg) % 360);
      h.throttle = static_cast<std::uint16_t>(std::lround(std::clamp(v.throttle_percent, 0.0, 100.0)));
      return h;
    }
    case mav::msgid::kSysStatus: {
      mav::SysStatus s;
      s.onboard_control_sensors_present = s.onboard_control_sensors_enabled =
          s.onboard_control_sensors_health = kSensorsPresent;
      s.voltage_battery = static_cast<std::uint16_t>(std::lround(v.battery_v * kMvPerV));
      s.current_battery = -1;
      s.battery_remaining = -1;
      return s;
    }
    default:
      return std::nullopt;
  }
}

}  // namespace pipescan::sim
