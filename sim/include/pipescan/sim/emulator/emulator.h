#pragma once
// pipescan-emulator's core: a BlueROV2 Heavy in a simulated pipe behind BlueOS's three UDP ports.
// MAVLink 2 as ArduSub (sysid 1, compid 1) on one; the Ping360 and the Ping1D as serial-to-UDP
// bridges on the others, each answering its last sender. The caller owns time: receive(t) takes
// what has arrived as of simulated t, advance_to(t) runs the world and sends what is due, so tests
// drive it faster than real time and the app paces it to the wall clock. docs/emulator.md.
#include <array>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/transport/udp_socket.h"
#include "pipescan/sim/emulator/emulator_options.h"
#include "pipescan/sim/emulator/emulator_recorder.h"

namespace pipescan::sim {

struct EmulatorStats {
  std::uint64_t mavlink_in = 0, mavlink_out = 0, ping360_in = 0, ping360_pings = 0, ping1d_in = 0,
                ping1d_readings = 0, datagrams_dropped_in = 0, send_failures = 0;
  std::uint64_t serial_writes = 0;  // chunks written to the ptys (the host reads them a little later)
  std::size_t contacts = 0;
};

class Emulator {
 public:
  // Binds the ports (an error names the address); recorder may be null. Throws std::invalid_argument
  // on invalid options.
  static io::Result<std::unique_ptr<Emulator>> create(const EmulatorOptions& options,
                                                      EmulatorRecorder* recorder = nullptr);
  ~Emulator();
  // Takes every datagram waiting on the ports as arrived at t_s.
  void receive(double t_s);
  // Physics steps up to t_s, then every datagram due by t_s is sent.
  void advance_to(double t_s);
  // When advance_to next has something to do: a physics step or a datagram.
  double next_event_s() const;
  double t_s() const;
  // The ports' descriptors (-1: none), for waiting on them; asked anew each wait (a replugged pty).
  std::array<int, 4> fds();
  io::UdpEndpoint mavlink_endpoint() const;
  io::UdpEndpoint ping360_endpoint() const;  // 0.0.0.0:0 for a sonar on a pty
  io::UdpEndpoint ping1d_endpoint() const;
  std::optional<std::string> ping360_serial_path() const;  // the pty's slave, when on one
  std::optional<std::string> ping1d_serial_path() const;
  std::optional<io::UdpEndpoint> discovery_endpoint() const;  // when it answers Ethernet discovery

  const VehicleWorld& world() const;
  const ArduSubModel& autopilot() const;
  const PipeModel& pipe() const;
  const EmulatorStats& stats() const;
  const EmulatorOptions& options() const;

 private:
  struct Impl;
  explicit Emulator(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipescan::sim
