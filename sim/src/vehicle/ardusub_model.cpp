#include "pipescan/sim/vehicle/ardusub_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::sim {
namespace {

namespace mav = io::mavlink;

constexpr std::uint8_t kThisSystem = 1;
constexpr std::uint16_t kRcNeutral_us = 1500, kRcMin_us = 1100, kRcMax_us = 1900;
constexpr double kRcHalfRange_us = 400.0;
constexpr double kStickFull = 1000.0, kThrottleNeutral = 500.0;
constexpr double kStickScale_us = 0.4, kThrottleScale_us = 0.8;  // ArduSub's joystick.cpp
constexpr std::size_t kRcPitch = 0, kRcRoll = 1, kRcThrottle = 2, kRcYaw = 3, kRcForward = 4, kRcLateral = 5;
constexpr std::uint16_t kRcIgnore = UINT16_MAX;
constexpr double kDepthLeash_m = 0.5;  // how far a climb-rate target may run ahead of the vehicle

std::uint16_t rc_of(double offset_us) {
  return static_cast<std::uint16_t>(
      std::lround(std::clamp(kRcNeutral_us + offset_us, double{kRcMin_us}, double{kRcMax_us})));
}
double axis_of(std::uint16_t rc_us) { return (rc_us - double{kRcNeutral_us}) / kRcHalfRange_us; }
double wrap_pi(double a) { return std::remainder(a, 2.0 * std::numbers::pi); }

mav::Message ack(std::uint16_t command, std::uint8_t result) {
  mav::CommandAck a;
  a.command = command;
  a.result = result;
  return a;
}

mav::Message text(std::uint8_t severity, std::string_view s) {
  mav::Statustext t;
  t.severity = severity;
  t.set_text(s);
  return t;
}

// A message for this system: addressed to it, or broadcast (0), which ArduPilot's routing takes too.
bool for_us(std::uint8_t target_system) { return target_system == kThisSystem || target_system == 0; }

// The modes the emulator flies; those that need a position (no DVL in a pipe) are refused.
bool flyable(std::uint32_t mode) {
  return mode == mav::sub_mode::kManual || mode == mav::sub_mode::kStabilize ||
         mode == mav::sub_mode::kAltHold;
}

}  // namespace

std::vector<std::string> validate(const ArduSubOptions& o) {
  core::detail::OptionsCheck check("ArduSubOptions");
  check.rule("pilot_gain", o.pilot_gain, o.pilot_gain >= 0.25 && o.pilot_gain <= 1.0,
             "in [0.25, 1] (JS_GAIN_MIN/MAX)");
  check.rule("throttle_gain", o.throttle_gain, o.throttle_gain > 0.0 && o.throttle_gain <= 4.0, "in (0, 4]");
  check.rule("pilot_timeout_s", o.pilot_timeout_s,
             o.pilot_timeout_s > 0.0 && std::isfinite(o.pilot_timeout_s), "> 0");
  check.rule("gcs_timeout_s", o.gcs_timeout_s, o.gcs_timeout_s > 0.0 && std::isfinite(o.gcs_timeout_s),
             "> 0");
  check.rule("climb_rate_max_m_s", o.climb_rate_max_m_s,
             o.climb_rate_max_m_s > 0.0 && o.climb_rate_max_m_s <= 5.0, "in (0, 5]");
  check.rule("throttle_deadzone", o.throttle_deadzone,
             o.throttle_deadzone >= 0.0 && o.throttle_deadzone < 0.5, "in [0, 0.5)");
  for (const auto& [name, v] :
       {std::pair{"attitude_kp", o.attitude_kp}, std::pair{"attitude_kd", o.attitude_kd},
        std::pair{"heading_kp", o.heading_kp}, std::pair{"heading_kd", o.heading_kd},
        std::pair{"heading_ki", o.heading_ki}, std::pair{"heading_integral_max", o.heading_integral_max},
        std::pair{"depth_kp", o.depth_kp}, std::pair{"depth_kd", o.depth_kd},
        std::pair{"depth_ki", o.depth_ki}, std::pair{"depth_integral_max", o.depth_integral_max}})
    check.rule(name, v, std::isfinite(v) && v >= 0.0, ">= 0");
  return check.messages();
}

ArduSubModel::ArduSubModel(const ArduSubOptions& options) : options_(options) {
  if (const auto errors = validate(options); !errors.empty()) throw std::invalid_argument(errors.front());
  rc_us_.fill(kRcNeutral_us);
}

mav::Heartbeat ArduSubModel::heartbeat() const {
  mav::Heartbeat h;
  h.type = mav::mav_type::kSubmarine;
  h.autopilot = mav::mav_autopilot::kArdupilotmega;
  h.custom_mode = mode_;
  h.base_mode = mav::mav_mode_flag::kCustomModeEnabled | mav::mav_mode_flag::kStabilizeEnabled |
                mav::mav_mode_flag::kManualInputEnabled | (armed_ ? mav::mav_mode_flag::kSafetyArmed : 0);
  h.system_status = armed_ ? mav::mav_state::kActive : mav::mav_state::kStandby;
  return h;
}

std::vector<mav::Message> ArduSubModel::handle(const mav::Message& message, const MavSender& from,
                                               double t_s) {
  const bool from_gcs = from.sysid == options_.sysid_mygcs;
  if (const auto* h = std::get_if<mav::Heartbeat>(&message)) {
    if (from_gcs && h->type == mav::mav_type::kGcs) {
      last_gcs_s_ = t_s;
      gcs_seen_ = true;
    }
  } else if (const auto* c = std::get_if<mav::CommandLong>(&message)) {
    if (c->target_system == kThisSystem) return command(*c, t_s);
  } else if (const auto* s = std::get_if<mav::SetMode>(&message)) {
    if (s->target_system != kThisSystem) return {};
    if (!(s->base_mode & mav::mav_mode_flag::kCustomModeEnabled))
      return {ack(mav::msgid::kSetMode, mav::mav_result::kUnsupported)};
    return set_mode(s->custom_mode, mav::msgid::kSetMode);  // ArduPilot acks SET_MODE as command 11
  } else if (const auto* m = std::get_if<mav::ManualControl>(&message)) {
    if (from_gcs && m->target == kThisSystem) manual_control(*m, t_s);  // others are dropped in silence
  } else if (const auto* p = std::get_if<mav::ParamRequestRead>(&message)) {
    if (for_us(p->target_system)) return parameter(mav::param_name(p->param_id), p->param_index);
  } else if (const auto* l = std::get_if<mav::ParamRequestList>(&message)) {
    if (for_us(l->target_system)) return all_parameters();
  } else if (const auto* ps = std::get_if<mav::ParamSet>(&message)) {
    if (for_us(ps->target_system)) return set_parameter(*ps);
  } else if (const auto* o = std::get_if<mav::RcChannelsOverride>(&message)) {
    if (!from_gcs || o->target_system != kThisSystem) return {};
    const std::array<std::uint16_t, 8> in{o->chan1_raw, o->chan2_raw, o->chan3_raw, o->chan4_raw,
                                          o->chan5_raw, o->chan6_raw, o->chan7_raw, o->chan8_raw};
    for (std::size_t k = 0; k < in.size(); ++k) {
      if (in[k] == kRcIgnore) continue;
      rc_us_[k] = in[k] == 0 ? kRcNeutral_us : std::clamp(in[k], kRcMin_us, kRcMax_us);  // 0 = release
    }
    last_pilot_s_ = t_s;
  }
  return {};
}

// The few parameters a ground station checks before driving.
std::array<ArduSubModel::Param, ArduSubModel::kParams> ArduSubModel::params() {
  constexpr std::uint8_t kInt16 = 4, kInt8 = 2, kReal32 = 9;
  constexpr double kCmPerM = 100.0;
  return {{
      {"SYSID_MYGCS", static_cast<float>(options_.sysid_mygcs), kInt16},
      {"SYSID_THISMAV", static_cast<float>(kThisSystem), kInt16},
      {"FRAME_CONFIG", 2.0F, kInt8},  // vectored 6DOF: the Heavy
      {"JS_GAIN_DEFAULT", static_cast<float>(options_.pilot_gain), kReal32, &options_.pilot_gain},
      {"JS_THR_GAIN", static_cast<float>(options_.throttle_gain), kReal32, &options_.throttle_gain},
      {"FS_PILOT_TIMEOUT", static_cast<float>(options_.pilot_timeout_s), kReal32, &options_.pilot_timeout_s},
      {"PILOT_SPEED_UP", static_cast<float>(options_.climb_rate_max_m_s * kCmPerM), kInt16,
       &options_.climb_rate_max_m_s, kCmPerM},
  }};
}

mav::Message ArduSubModel::param_value(const Param& p, std::size_t index) const {
  return mav::ParamValue{p.value, static_cast<std::uint16_t>(kParams), static_cast<std::uint16_t>(index),
                         mav::to_param_id(p.name), p.type};
}

std::vector<mav::Message> ArduSubModel::parameter(std::string_view name, int index) {
  const auto table = params();
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (index == static_cast<int>(i) || (index < 0 && name == table[i].name))
      return {param_value(table[i], i)};
  }
  return {};  // ArduPilot does not answer for a name it does not have
}

std::vector<mav::Message> ArduSubModel::all_parameters() {
  std::vector<mav::Message> out;
  const auto table = params();
  for (std::size_t i = 0; i < table.size(); ++i) out.push_back(param_value(table[i], i));
  return out;
}

// ArduPilot stores a known parameter and sends what it now holds with index -1 (65535); a value the
// options refuse keeps the old one. An unknown name is ignored in silence.
std::vector<mav::Message> ArduSubModel::set_parameter(const mav::ParamSet& set) {
  constexpr std::uint16_t kNoIndex = UINT16_MAX;
  constexpr std::uint8_t kReal32 = 9;
  constexpr double kInt16Max = 32767.0;
  const std::string_view name = mav::param_name(set.param_id);
  for (const Param& p : params()) {
    if (name != p.name) continue;
    // An integer parameter stores the value rounded into its range, as AP_Param's set_float does.
    const double value = p.type == kReal32
                             ? set.param_value
                             : std::clamp(std::round(double{set.param_value}), -kInt16Max, kInt16Max);
    if (name == "SYSID_MYGCS") {  // the ground station a vehicle takes sticks from
      if (value >= 1.0 && value <= 255.0) options_.sysid_mygcs = static_cast<std::uint8_t>(value);
    } else if (p.option) {
      const double before = *p.option;
      *p.option = value / p.scale;
      if (!validate(options_).empty()) *p.option = before;
    }
    for (Param& now : params())
      if (name == now.name) return {param_value(now, kNoIndex)};
  }
  return {};
}

std::vector<mav::Message> ArduSubModel::command(const mav::CommandLong& c, double t_s) {
  if (c.command == mav::mav_cmd::kComponentArmDisarm) {
    const bool on = c.param1 == 1.0F;
    arm(on);
    if (on) last_pilot_s_ = std::max(last_pilot_s_, t_s);  // the pilot-input clock starts at arming
    return {ack(c.command, mav::mav_result::kAccepted)};
  }
  if (c.command == mav::mav_cmd::kDoSetMode) {
    if (!(static_cast<int>(c.param1) & mav::mav_mode_flag::kCustomModeEnabled))
      return {ack(c.command, mav::mav_result::kUnsupported)};
    return set_mode(static_cast<std::uint32_t>(c.param2), c.command);
  }
  return {ack(c.command, mav::mav_result::kUnsupported)};
}

std::vector<mav::Message> ArduSubModel::set_mode(std::uint32_t mode, std::uint16_t acked_command) {
  if (!flyable(mode))
    return {ack(acked_command, mav::mav_result::kDenied),
            text(mav::mav_severity::kWarning, "Mode change failed: requires position")};
  if (mode != mode_) targets_set_ = false;  // the new mode takes the heading and depth it finds
  mode_ = mode;
  return {ack(acked_command, mav::mav_result::kAccepted)};
}

void ArduSubModel::manual_control(const mav::ManualControl& m, double t_s) {
  const double gain = options_.pilot_gain;
  rc_us_[kRcForward] = rc_of(kStickScale_us * gain * std::clamp<double>(m.x, -kStickFull, kStickFull));
  rc_us_[kRcLateral] = rc_of(kStickScale_us * gain * std::clamp<double>(m.y, -kStickFull, kStickFull));
  rc_us_[kRcYaw] = rc_of(kStickScale_us * gain * std::clamp<double>(m.r, -kStickFull, kStickFull));
  rc_us_[kRcThrottle] = rc_of(kThrottleScale_us * gain * options_.throttle_gain *
                              (std::clamp<double>(m.z, 0.0, kStickFull) - kThrottleNeutral));
  rc_us_[kRcPitch] = rc_us_[kRcRoll] = kRcNeutral_us;
  last_pilot_s_ = t_s;
}

void ArduSubModel::arm(bool on) {
  armed_ = on;
  targets_set_ = false;
  depth_integral_ = 0.0;
  heading_integral_ = 0.0;
}

MotorAxes ArduSubModel::step(double t_s, double dt_s, const VehicleSense& sense,
                             std::vector<mav::Message>& notices) {
  if (armed_ && t_s - last_pilot_s_ > options_.pilot_timeout_s) {
    arm(false);
    notices.push_back(text(mav::mav_severity::kCritical, "Lost manual control"));
  }
  if (armed_ && gcs_seen_ && t_s - last_gcs_s_ > options_.gcs_timeout_s) {
    arm(false);
    notices.push_back(text(mav::mav_severity::kCritical, "Lost GCS heartbeat"));
  }
  if (!armed_) return {};
  if (!targets_set_) {
    target_heading_rad_ = sense.yaw_rad;
    target_depth_m_ = sense.depth_m;
    targets_set_ = true;
  }
  if (mode_ == mav::sub_mode::kManual) {
    return {axis_of(rc_us_[kRcRoll]),     axis_of(rc_us_[kRcPitch]),   axis_of(rc_us_[kRcYaw]),
            axis_of(rc_us_[kRcThrottle]), axis_of(rc_us_[kRcForward]), axis_of(rc_us_[kRcLateral])};
  }
  return stabilised(sense, dt_s, mode_ == mav::sub_mode::kAltHold);
}

// STABILIZE: level roll and pitch, the heading held while the yaw stick is centred. ALT_HOLD adds
// depth: the throttle stick beyond its dead zone asks a climb rate, centred it holds the depth.
MotorAxes ArduSubModel::stabilised(const VehicleSense& s, double dt_s, bool hold_depth) {
  const ArduSubOptions& o = options_;
  MotorAxes a;
  a.roll = std::clamp(-o.attitude_kp * s.roll_rad - o.attitude_kd * s.roll_rate_rad_s, -1.0, 1.0);
  a.pitch = std::clamp(-o.attitude_kp * s.pitch_rad - o.attitude_kd * s.pitch_rate_rad_s, -1.0, 1.0);
  a.forward = axis_of(rc_us_[kRcForward]);
  a.lateral = axis_of(rc_us_[kRcLateral]);
  const double yaw_stick = axis_of(rc_us_[kRcYaw]);
  if (std::abs(yaw_stick) > 0.0) {
    a.yaw = yaw_stick;
    target_heading_rad_ = s.yaw_rad;
    heading_integral_ = 0.0;
  } else {
    const double error_rad = wrap_pi(target_heading_rad_ - s.yaw_rad);
    heading_integral_ = std::clamp(heading_integral_ + o.heading_ki * error_rad * dt_s,
                                   -o.heading_integral_max, o.heading_integral_max);
    a.yaw =
        std::clamp(o.heading_kp * error_rad - o.heading_kd * s.yaw_rate_rad_s + heading_integral_, -1.0, 1.0);
  }
  const double throttle = axis_of(rc_us_[kRcThrottle]);
  if (!hold_depth) {
    a.climb = throttle;
    return a;
  }
  if (std::abs(throttle) > o.throttle_deadzone) {  // the target moves at the asked rate, on a leash
    target_depth_m_ -= throttle * o.climb_rate_max_m_s * dt_s;
    target_depth_m_ = std::clamp(target_depth_m_, s.depth_m - kDepthLeash_m, s.depth_m + kDepthLeash_m);
  }
  const double error_m = s.depth_m - target_depth_m_;  // deeper than asked: climb
  depth_integral_ =
      std::clamp(depth_integral_ + o.depth_ki * error_m * dt_s, -o.depth_integral_max, o.depth_integral_max);
  a.climb = std::clamp(o.depth_kp * error_m + o.depth_kd * s.depth_rate_m_s + depth_integral_, -1.0, 1.0);
  return a;
}

}  // namespace pipescan::sim
