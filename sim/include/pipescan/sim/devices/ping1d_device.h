#pragma once
// The Ping1D as a device on the wire (live-control.md §2.11): it measures at its ping interval while
// pinging is enabled; a request (general_request, or the legacy empty message of the wanted id) for
// any get message 1200-1215, the profile, device_information or protocol_version is answered with the
// latest measurement and settings; set_* are applied and acked; continuous_start streams a message
// after every measurement until continuous_stop. Pure: messages and times in, frames out.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/sim/devices/device_reply.h"
#include "pipescan/sim/ping1d_model.h"

namespace pipescan::sim {

struct Ping1dDeviceOptions {
  Ping1dOptions acoustic;  // the echo model, the mounting and the boot settings
  double response_s = 0.001;
  io::ping::DeviceInformation identity{1, 1, 3, 29, 0, 0};
};
std::vector<std::string> validate(const Ping1dDeviceOptions& options);  // empty = valid

// A measurement as the emulator's truth records it.
struct Ping1dReading {
  double t_s = 0.0;
  io::ping::Ping1dDistance reading;
  Ping1dTruth truth;
  VehiclePose pose;
};

class Ping1dDevice {
 public:
  Ping1dDevice(const Ping1dDeviceOptions& options, double speed_of_sound_m_s, std::uint64_t seed);
  void receive(const io::ping::Message& message, double t_s);
  // True for the ids a request may ask for: an empty message of such an id is a (legacy) request.
  static bool answers(std::uint16_t id);
  double next_event_s() const;
  // Measures when due and answers what was asked, at `pose`.
  void advance(double t_s, const PipeModel& pipe, const VehiclePose& pose, std::vector<DeviceReply>& out,
               std::vector<Ping1dReading>& readings);
  void set_frozen(bool frozen) { frozen_ = frozen; }

 private:
  void measure(double t_s, const PipeModel& pipe, const VehiclePose& pose,
               std::vector<Ping1dReading>& readings);
  void answer(std::uint16_t id, double t_s, std::vector<DeviceReply>& out);
  bool answer_setting(std::uint16_t id, double t_s, std::vector<DeviceReply>& out);
  void rebuild_model();
  void ack(std::uint16_t id, double t_s);

  Ping1dDeviceOptions options_;
  double speed_of_sound_m_s_;
  std::uint64_t seed_, model_builds_ = 0;
  std::optional<Ping1dModel> model_;
  bool ping_enabled_ = true;
  std::uint8_t device_id_ = 1, mode_auto_ = 1;
  double interval_s_ = 0.0, next_measure_s_ = 0.0;
  std::optional<std::uint16_t> continuous_id_;
  struct Request {
    std::uint16_t id;
    double t_s;
  };
  std::vector<Request> requests_;
  std::vector<DeviceReply> immediate_;
  io::ping::Ping1dDistance latest_;
  bool measured_ = false, frozen_ = false;
  std::vector<std::uint8_t> profile_, scratch_;
};

}  // namespace pipescan::sim
