#pragma once
// ArduSub as the emulator plays it (live-control.md §2.1-2.4, §2.9): identity and HEARTBEAT, arming
// and modes with their COMMAND_ACKs, MANUAL_CONTROL and RC overrides taken only from SYSID_MYGCS,
// the pilot-input and GCS failsafes, and per control step the six motor axes the mode makes of the
// sticks and the vehicle's attitude and depth. Pure: messages and the caller's time in, replies out.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/io/mavlink/messages.h"
#include "pipescan/sim/vehicle/heavy_frame.h"

namespace pipescan::sim {

struct ArduSubOptions {
  std::uint8_t sysid_mygcs = 255;    // SYSID_MYGCS: the only sender whose sticks drive
  double pilot_gain = 0.5;           // JS_GAIN_DEFAULT
  double throttle_gain = 1.0;        // JS_THR_GAIN
  double pilot_timeout_s = 3.0;      // FS_PILOT_TIMEOUT (FS_PILOT_INPUT = disarm)
  double gcs_timeout_s = 5.0;        // FS_GCS_TIMEOUT (FS_GCS_ENABLE = disarm)
  double climb_rate_max_m_s = 0.5;   // PILOT_SPEED_UP/DN: full throttle stick in depth hold
  double throttle_deadzone = 0.025;  // THR_DZ as a fraction of the stick's half range
  // The emulator's stand-in for ArduSub's attitude and depth controllers (axis units per rad, per
  // rad/s, per m, per m/s): PD loops strong enough to hold a Heavy level and on depth.
  double attitude_kp = 2.0, attitude_kd = 0.3;
  double heading_kp = 3.0, heading_kd = 0.5, heading_ki = 1.0, heading_integral_max = 0.15;
  double depth_kp = 8.0, depth_kd = 4.0, depth_ki = 2.0, depth_integral_max = 0.3;
};
std::vector<std::string> validate(const ArduSubOptions& options);  // empty = valid

// What the autopilot senses of the vehicle (its AHRS and water baro).
struct VehicleSense {
  double roll_rad = 0, pitch_rad = 0, yaw_rad = 0;
  double roll_rate_rad_s = 0, pitch_rate_rad_s = 0, yaw_rate_rad_s = 0;
  double depth_m = 0, depth_rate_m_s = 0;  // positive down
};

struct MavSender {
  std::uint8_t sysid = 0, compid = 0;
};

class ArduSubModel {
 public:
  explicit ArduSubModel(const ArduSubOptions& options = {});  // throws std::invalid_argument
  // One message from a sender at t_s; the replies (COMMAND_ACK, STATUSTEXT) to send back.
  std::vector<io::mavlink::Message> handle(const io::mavlink::Message& message, const MavSender& from,
                                           double t_s);
  // One control step: failsafes first (their STATUSTEXTs appended to `notices`), then the axes.
  MotorAxes step(double t_s, double dt_s, const VehicleSense& sense,
                 std::vector<io::mavlink::Message>& notices);

  io::mavlink::Heartbeat heartbeat() const;
  bool armed() const { return armed_; }
  std::uint32_t mode() const { return mode_; }
  const std::array<std::uint16_t, 8>& rc_us() const { return rc_us_; }  // RC1 pitch .. RC6 lateral

 private:
  std::vector<io::mavlink::Message> command(const io::mavlink::CommandLong& c, double t_s);
  // A parameter as ArduSub names it, and the option it writes (none: read-only here).
  struct Param {
    const char* name;
    float value;
    std::uint8_t type;  // MAV_PARAM_TYPE
    double* option = nullptr;
    double scale = 1.0;  // option = value / scale
  };
  static constexpr std::size_t kParams = 7;
  std::array<Param, kParams> params();
  io::mavlink::Message param_value(const Param& p, std::size_t index) const;
  std::vector<io::mavlink::Message> parameter(std::string_view name, int index);
  std::vector<io::mavlink::Message> all_parameters();
  std::vector<io::mavlink::Message> set_parameter(const io::mavlink::ParamSet& set);
  std::vector<io::mavlink::Message> set_mode(std::uint32_t mode, std::uint16_t acked_command);
  void manual_control(const io::mavlink::ManualControl& m, double t_s);
  void arm(bool on);
  MotorAxes stabilised(const VehicleSense& sense, double dt_s, bool hold_depth);

  ArduSubOptions options_;
  bool armed_ = false;
  std::uint32_t mode_ = io::mavlink::sub_mode::kManual;  // joystick init boots into MANUAL
  std::array<std::uint16_t, 8> rc_us_{};
  double last_pilot_s_ = 0.0, last_gcs_s_ = 0.0;
  bool gcs_seen_ = false;  // the GCS failsafe runs once a GCS has been heard
  double target_heading_rad_ = 0.0, target_depth_m_ = 0.0, depth_integral_ = 0.0, heading_integral_ = 0.0;
  bool targets_set_ = false;
};

}  // namespace pipescan::sim
