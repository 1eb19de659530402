#pragma once
// The faults an emulator run injects, from the command line ("KIND:TARGET[,key=value...]") or a
// world's [[emulator.fault]] tables: a sensor that goes silent, freezes, goes blind (the Ping360
// hears no echo) or is unplugged (a serial
// one's pty goes away and comes back at another path), datagrams lost, delayed with jitter or
// corrupted on a link, a thruster that fails, a current surge. Each holds over
// [start_s, start_s + duration_s). Pure; queries are functions of time.
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "pipescan/io/io_error.h"

namespace pipescan::sim {

enum class FaultKind { Dropout, Frozen, Blind, Unplug, Loss, Delay, Corrupt, Thruster, Surge };
enum class FaultTarget { Ping360, Ping1d, Mavlink, Thruster, Current };
std::string to_string(FaultKind kind);
std::string to_string(FaultTarget target);

struct Fault {
  FaultKind kind = FaultKind::Dropout;
  FaultTarget target = FaultTarget::Ping360;
  int motor = 0;  // Thruster: 1..8, ArduSub's motor numbers
  double start_s = 0.0;
  double duration_s = std::numeric_limits<double>::infinity();
  double probability = 0.0;                // Loss: per datagram; Corrupt: per byte
  double delay_ms = 0.0, jitter_ms = 0.0;  // Delay
  double efficiency = 0.0;                 // Thruster: share of its thrust left
  double speed_m_s = 0.3;                  // Surge: added along the pipe
  double ramp_s = 1.0;                     // Surge
  bool active(double t_s) const { return t_s >= start_s && t_s - start_s < duration_s; }
};
std::vector<std::string> validate(const Fault& fault);  // empty = valid

// "dropout:ping360,start=10,duration=2", "blind:ping360,start=10", "unplug:ping360,start=10,duration=2",
// "loss:mavlink,probability=0.2", "delay:ping1d,delay_ms=80, jitter_ms=20",
// "corrupt:ping360,probability=0.001", "frozen:ping1d,start=5", "thruster:3,start=10, efficiency=0",
// "surge:current,start=20,duration=5,speed=0.4". Errors name the key.
io::Result<Fault> parse_fault(std::string_view spec);
// The same from its parts (a world's [[emulator.fault]] table): the keys as in a spec. Returns what is
// wrong, or an empty string when `fault` is set and valid.
std::string make_fault(std::string_view kind, std::string_view target,
                       const std::vector<std::pair<std::string, double>>& settings, Fault& fault);

// The faults of a link or sensor in force at a time.
struct LinkFaults {
  double loss_probability = 0.0, corrupt_probability = 0.0, delay_s = 0.0, jitter_s = 0.0;
};
LinkFaults link_faults(const std::vector<Fault>& faults, FaultTarget link, double t_s);
bool sensor_silent(const std::vector<Fault>& faults, FaultTarget sensor, double t_s);  // dropout, unplug
bool sensor_unplugged(const std::vector<Fault>& faults, FaultTarget sensor, double t_s);
bool sensor_frozen(const std::vector<Fault>& faults, FaultTarget sensor, double t_s);
bool sensor_blind(const std::vector<Fault>& faults, FaultTarget sensor, double t_s);

}  // namespace pipescan::sim
