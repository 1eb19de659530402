#pragma once
// The Ping360 as a device on the wire (live-control.md §2.11): `transducer` requests answered with
// `device_data` after the head's move, the listening time and the device's overhead; `auto_transmit`
// sweeps streaming `auto_device_data` until `motor_off`; `general_request` for device_information,
// protocol_version and the last device_data; nack for the rest. Profiles come from the acoustic
// model at the vehicle's pose when the ping is transmitted. Pure: messages and times in, frames out.
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/sim/devices/device_reply.h"
#include "pipescan/sim/ping360_model.h"
#include "pipescan/sim/random.h"

namespace pipescan::sim {

struct Ping360DeviceOptions {
  // The acoustic model and the mounting; its device settings are replaced by what the host sends.
  Ping360Options acoustic;
  // Per-ping timing, calibrated on public measurements (docs/emulator.md, "Ping360 timing").
  double motor_s_per_grad = 0.0059;  // head motion: about 2.4 s for a turn
  double overhead_s = 0.034;         // processing and sending a profile, beyond moving and listening
  double response_s = 0.001;         // answering a request that needs no ping
  // Firmware 3.3.1 or later streams auto_transmit; 3.1 (Ping Viewer's "legacy") does not.
  io::ping::DeviceInformation identity{2, 67, 3, 3, 1, 0};  // revision 67, as real Ping360s report
  std::size_t max_queued_requests = 8;  // transducer requests waiting behind a ping in progress
};
std::vector<std::string> validate(const Ping360DeviceOptions& options);  // empty = valid

// A completed ping as the emulator's truth records it.
struct Ping360Ping {
  double transmit_s = 0.0;
  double sent_s = 0.0;  // its profile's last byte leaves the device
  int angle_grad = 0;
  Ping360Truth truth;
  VehiclePose pose;
};

class Ping360Device {
 public:
  Ping360Device(const Ping360DeviceOptions& options, double speed_of_sound_m_s, std::uint64_t seed);
  // A message from the host, arrived at t_s.
  void receive(const io::ping::Message& message, double t_s);
  // True for the ids a request may ask for: an empty message of such an id is a (legacy) request.
  static bool answers(std::uint16_t id);
  // The next time advance() has something to do, or +infinity.
  double next_event_s() const;
  // Does what is due by t_s: pings transmitted at or before it are rendered at `pose`.
  void advance(double t_s, const PipeModel& pipe, const VehiclePose& pose, std::vector<DeviceReply>& out,
               std::vector<Ping360Ping>& pings);
  // A frozen device repeats its last profile (a stuck acquisition).
  void set_frozen(bool frozen) { frozen_ = frozen; }
  // A blind one hears no echo (a fouled window, air on the face): its profiles are low noise only.
  void set_blind(bool blind) { blind_ = blind; }
  bool auto_transmitting() const { return auto_.has_value(); }

 private:
  struct Settings {
    std::uint8_t gain = 0;
    std::uint16_t transmit_duration_us = 32, sample_period_ticks = 80, frequency_khz = 740, samples = 1024;
    bool operator==(const Settings&) const = default;
  };
  // The next ping: transmitted at transmit_s, its profile sent at done_s.
  struct PendingPing {
    Settings settings;
    int angle_grad = 0;
    bool transmit = true;
    double transmit_s = 0.0, done_s = 0.0;
  };
  void start_next(double t_s);
  void schedule(const Settings& s, int angle_grad, bool transmit, double start_s);
  void complete(const PipeModel& pipe, const VehiclePose& pose, std::vector<DeviceReply>& out,
                std::vector<Ping360Ping>& pings);
  void stop_all();
  void reply(double t_s, const io::ping::Message& message, std::vector<DeviceReply>& out) const;
  int next_auto_angle();
  void answer_request(std::uint16_t id, double t_s);
  void use_settings(const Settings& s);

  Ping360DeviceOptions options_;
  double speed_of_sound_m_s_;
  std::uint64_t seed_;
  std::uint64_t model_builds_ = 0;
  std::optional<Ping360Model> model_;
  Settings model_settings_;
  int head_angle_grad_ = 0;
  std::deque<io::ping::Ping360Transducer> queue_;
  std::optional<PendingPing> pending_;
  std::optional<io::ping::Ping360AutoTransmit> auto_;
  int auto_direction_ = 1;
  bool auto_first_ = true;  // the sweep's first ping is at its start angle
  bool blind_ = false;
  Rng blind_noise_;
  double busy_until_s_ = 0.0;          // the last ping's profile leaves the device then
  std::vector<std::uint8_t> data_;     // the last profile sent
  std::vector<std::uint8_t> scratch_;  // a frozen device renders here and sends data_
  // The last profile of each kind, its samples kept apart (its data span left empty).
  std::optional<io::ping::Ping360DeviceData> last_;
  std::optional<io::ping::Ping360AutoDeviceData> last_auto_;
  std::vector<std::uint8_t> last_data_, last_auto_data_;
  std::vector<DeviceReply> immediate_;  // answers to requests, due at their time
  bool frozen_ = false;
};

}  // namespace pipescan::sim
