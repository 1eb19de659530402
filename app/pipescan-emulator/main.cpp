// pipescan-emulator: a BlueROV2 Heavy with a Ping360 and a Ping1D in a simulated pipe, on BlueOS's
// UDP ports (MAVLink 14550, Ping360 9092, Ping1D 9090), recording its run and truth as a session.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <ctime>
#include <iostream>
#include <string>

#include "cli_main.h"
#include "pipescan/io/mavlink/messages.h"
#include "pipescan/sim/emulator/emulator.h"
#include "pipescan/sim/emulator/emulator_runner.h"
#include "pipescan/sim/emulator/world_config.h"

namespace {

namespace sim = pipescan::sim;
constexpr int kUsageError = pipescan::app::kExitUsage, kFailure = pipescan::app::kExitFailure;
std::atomic<bool> g_stop{false};

extern "C" void on_signal(int) { g_stop.store(true); }

struct Args {
  std::string world, record;
  bool no_record = false, realtime = false, quiet = false, ping360_serial = false, ping1d_serial = false,
       discovery = false;
  unsigned serial_baud = 0;
  double speed = 1.0, duration_s = -1.0;
  int seed = -1;
  std::vector<std::string> faults;
  std::string bind, push;
  int mavlink_port = -1, ping360_port = -1, ping1d_port = -1;
};

std::string default_record_folder() {
  const std::time_t now = std::time(nullptr);
  char text[64];
  std::strftime(text, sizeof text, "pipescan-emulator-%Y%m%d-%H%M%S", std::localtime(&now));
  return text;
}

void print_status(const sim::Emulator& e) {
  const auto& s = e.stats();
  std::cerr << "t " << e.t_s() << " s  station " << e.world().station_m() << " m  "
            << (e.autopilot().armed() ? "armed" : "disarmed") << " mode " << e.autopilot().mode()
            << "  pings " << s.ping360_pings << "  readings " << s.ping1d_readings << "  mavlink in/out "
            << s.mavlink_in << "/" << s.mavlink_out << "  contacts " << s.contacts;
  // A replugged pty comes back at another path: say where it is now.
  if (e.options().ports.ping360_pty)
    std::cerr << "  Ping360 " << e.ping360_serial_path().value_or("unplugged");
  if (e.options().ports.ping1d_pty) std::cerr << "  Ping1D " << e.ping1d_serial_path().value_or("unplugged");
  std::cerr << "\n";
}

// "MAVLink on udp 127.0.0.1:14550, Ping360 on serial /dev/pts/3, ...": what to point pipescan-live at.
std::string ports_line(const sim::Emulator& e) {
  namespace io = pipescan::io;
  const std::string baud = std::to_string(e.options().ports.serial_baud);
  auto where = [&](const std::optional<std::string>& pty, const io::UdpEndpoint& udp) {
    return pty ? "serial " + *pty + " at " + baud + " baud" : "udp " + io::to_string(udp);
  };
  std::string line = "MAVLink on udp " + io::to_string(e.mavlink_endpoint()) + ", Ping360 on " +
                     where(e.ping360_serial_path(), e.ping360_endpoint()) + ", Ping1D on " +
                     where(e.ping1d_serial_path(), e.ping1d_endpoint());
  if (const auto d = e.discovery_endpoint()) line += ", Ethernet discovery on udp " + io::to_string(*d);
  return line;
}

int apply(const Args& a, sim::EmulatorOptions& o) {
  if (a.seed >= 0) o.seed = a.seed;
  if (a.duration_s >= 0.0) o.duration_s = a.duration_s;
  if (!a.bind.empty()) o.ports.bind_address = a.bind;
  if (!a.push.empty()) o.ports.mavlink_push = a.push;
  if (a.mavlink_port >= 0) o.ports.mavlink = static_cast<std::uint16_t>(a.mavlink_port);
  if (a.ping360_port >= 0) o.ports.ping360 = static_cast<std::uint16_t>(a.ping360_port);
  if (a.ping1d_port >= 0) o.ports.ping1d = static_cast<std::uint16_t>(a.ping1d_port);
  o.ports.ping360_pty = o.ports.ping360_pty || a.ping360_serial;
  o.ports.ping1d_pty = o.ports.ping1d_pty || a.ping1d_serial;
  o.ports.ping360_discovery = o.ports.ping360_discovery || a.discovery;
  if (a.serial_baud > 0) o.ports.serial_baud = a.serial_baud;
  for (const std::string& spec : a.faults) {
    auto f = sim::parse_fault(spec);
    if (!f) {
      std::cerr << "pipescan-emulator: " << f.error().what << "\n";
      return kUsageError;
    }
    o.faults.push_back(*f);
  }
  return 0;
}

int run(const Args& a) {
  sim::EmulatorOptions options;
  if (!a.world.empty()) {
    auto loaded = sim::load_emulator_options(a.world);
    if (!loaded) {
      std::cerr << "pipescan-emulator: " << pipescan::io::to_string(loaded.error()) << "\n";
      return kFailure;
    }
    options = *loaded;
  }
  if (const int rc = apply(a, options); rc != 0) return rc;
  if (const auto errors = sim::validate(options); !errors.empty()) {
    for (const auto& e : errors) std::cerr << "pipescan-emulator: " << e << "\n";
    return kUsageError;
  }
  std::unique_ptr<sim::EmulatorRecorder> recorder;
  const std::string folder = a.record.empty() ? default_record_folder() : a.record;
  if (!a.no_record) {
    const sim::PipeModel pipe(options.pipe);
    const double start_unix_s =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    auto r = sim::EmulatorRecorder::create(folder, options, pipe, start_unix_s);
    if (!r) {
      std::cerr << "pipescan-emulator: " << pipescan::io::to_string(r.error()) << "\n";
      return kFailure;
    }
    recorder = std::move(*r);
  }
  auto emulator = sim::Emulator::create(options, recorder.get());
  if (!emulator) {
    std::cerr << "pipescan-emulator: " << pipescan::io::to_string(emulator.error()) << "\n";
    return kFailure;
  }
  std::cerr << "pipescan-emulator: " << ports_line(**emulator) << "; speed x" << a.speed
            << (a.no_record ? "" : "; recording into " + folder) << "\n";
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  sim::RunnerOptions pace;
  pace.speed = a.realtime ? 1.0 : a.speed;
  pace.status_interval_s = a.quiet ? 0.0 : 2.0;
  sim::run_paced(**emulator, pace, g_stop, print_status);
  print_status(**emulator);
  if (recorder) {
    if (auto ok = recorder->close(); !ok) {
      std::cerr << "pipescan-emulator: recording failed: " << pipescan::io::to_string(ok.error()) << "\n";
      return kFailure;
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "pipescan-emulator: a BlueROV2 Heavy, its Ping360 and its Ping1D in a simulated pipe, on loopback UDP"};
  Args a;
  app.add_option("world", a.world,
                 "World TOML (a pipescan simulate config plus [emulator.*]); none: a straight pipe")
      ->check(CLI::ExistingFile);
  auto* realtime = app.add_flag("--realtime", a.realtime, "Run at real time (the default)");
  app.add_option("--speed", a.speed, "Simulated seconds per wall second")
      ->check(CLI::Range(0.01, 100.0))
      ->excludes(realtime);
  app.add_option("--seed", a.seed, "Seed of the run (overrides the world's)")->check(CLI::NonNegativeNumber);
  app.add_option("--duration", a.duration_s, "Stop after this many simulated seconds (0 = until Ctrl-C)")
      ->check(CLI::Range(0.0, 1e6));
  app.add_option("--record", a.record, "Session folder to record into (default pipescan-emulator-DATE-TIME)");
  app.add_flag("--no-record", a.no_record, "Record nothing");
  app.add_option("--fault", a.faults, "Inject a fault: KIND:TARGET[,key=value...] (docs/emulator.md)");
  app.add_option("--bind", a.bind, "Address to bind (default 127.0.0.1)");
  app.add_option("--mavlink-port", a.mavlink_port, "MAVLink UDP port (default 14550; 0 = any)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--ping360-port", a.ping360_port, "Ping360 UDP port (default 9092)")
      ->check(CLI::Range(0, 65535));
  app.add_option("--ping1d-port", a.ping1d_port, "Ping1D UDP port (default 9090)")
      ->check(CLI::Range(0, 65535));
  app.add_flag(
      "--ping360-serial", a.ping360_serial,
      "Serve the Ping360 on a pseudo-terminal (a USB-serial device) instead of UDP; prints its path");
  app.add_flag("--ping1d-serial", a.ping1d_serial, "Serve the Ping1D on a pseudo-terminal instead of UDP");
  app.add_option("--serial-baud", a.serial_baud, "The serial lines' rate (default 115200)")
      ->check(CLI::Range(1200U, 3000000U));
  app.add_flag("--discovery", a.discovery,
               "Answer Ping360 Ethernet discovery on UDP 30303 of the bind address");
  app.add_option("--push", a.push, "Also push MAVLink to HOST:PORT (BlueOS's client link)");
  app.add_flag("--quiet", a.quiet, "No status lines");
  return pipescan::app::cli_main(app, argc, argv, "pipescan-emulator", [&] { return run(a); });
}
