#pragma once
// Everything an emulator run is made of: the world (pipe, water, seed: the simulator's options), the
// vehicle and its autopilot, the two sonars as devices, the links and their ports, the faults.
// Ports 0 take any free port (tests). One field list per stage; each stage validates its own.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/sim/devices/ping1d_device.h"
#include "pipescan/sim/devices/ping360_device.h"
#include "pipescan/sim/emulator/fault_plan.h"
#include "pipescan/sim/emulator/link_shaper.h"
#include "pipescan/sim/nav_model.h"
#include "pipescan/sim/pipe_model.h"
#include "pipescan/sim/vehicle/ardusub_model.h"
#include "pipescan/sim/vehicle/autopilot_telemetry.h"
#include "pipescan/sim/vehicle/vehicle_world.h"

namespace pipescan::sim {

// BlueOS's defaults (live-control.md §2.8, §2.10), on loopback.
struct EmulatorPorts {
  std::string bind_address = "127.0.0.1";
  std::uint16_t mavlink = 14550;  // GCS server link: answers whoever sends to it
  std::uint16_t ping360 = 9092;
  std::uint16_t ping1d = 9090;
  std::string mavlink_push;  // optional client link, "HOST:PORT" (BlueOS pushes to 192.168.2.1:14550)
  // A sonar on a pseudo-terminal instead of its UDP bridge, as a USB-serial device: the path is printed.
  bool ping360_pty = false, ping1d_pty = false;
  unsigned serial_baud = 115200;  // the ptys' line rate: a frame takes 10 bits a byte to arrive
  // Answer Ethernet discovery ("Discovery" to this UDP port) as a Ping360 at bind_address would.
  bool ping360_discovery = false;
  std::uint16_t discovery = 30303;
};

struct EmulatorOptions {
  int seed = 1;
  double speed_of_sound_m_s = 1500.0;  // the water's
  PipeOptions pipe;
  NavOptions nav;
  VehicleWorldOptions vehicle;
  ArduSubOptions autopilot;
  TelemetryRates telemetry;
  Ping360DeviceOptions ping360;
  Ping1dDeviceOptions ping1d;
  LinkOptions sonar_link{true, 16, 512};
  EmulatorPorts ports;
  std::vector<Fault> faults;
  double duration_s = 0.0;  // 0 = until stopped
};
std::vector<std::string> validate(const EmulatorOptions& options);  // empty = valid

}  // namespace pipescan::sim
