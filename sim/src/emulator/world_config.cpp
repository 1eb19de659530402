#include "pipescan/sim/emulator/world_config.h"

#include <algorithm>
#include <optional>

#include "pipescan/sim/simulation_config.h"

namespace pipescan::sim {
namespace {

template <class V>
void visit(V&& v, VehicleWorldOptions& o) {
  v("start_station_m", o.start_station_m);
  v("start_offset_x_m", o.start_offset_x_m);
  v("start_offset_z_m", o.start_offset_z_m);
  v("start_yaw_rad", o.start_yaw_rad);
}

template <class V>
void visit(V&& v, WaterCurrentOptions& o) {
  v("along_pipe_m_s", o.along_pipe_m_s);
  v("gust_m_s", o.gust_m_s);
  v("cross_m_s", o.cross_m_s);
  v("gust_min_period_s", o.gust_min_period_s);
  v("gust_max_period_s", o.gust_max_period_s);
  v("gust_components", o.gust_components);
}

template <class V>
void visit(V&& v, TetherOptions& o) {
  v("enabled", o.enabled);
  v("entry_station_m", o.entry_station_m);
  v("diameter_m", o.diameter_m);
  v("skin_friction_coefficient", o.skin_friction_coefficient);
  v("wet_weight_n_m", o.wet_weight_n_m);
  v("floor_friction", o.floor_friction);
}

template <class V>
void visit(V&& v, ArduSubOptions& o) {
  int sysid = o.sysid_mygcs;
  v("sysid_mygcs", sysid);
  o.sysid_mygcs = static_cast<std::uint8_t>(std::clamp(sysid, 1, 255));
  v("pilot_gain", o.pilot_gain);
  v("throttle_gain", o.throttle_gain);
  v("pilot_timeout_s", o.pilot_timeout_s);
  v("gcs_timeout_s", o.gcs_timeout_s);
  v("climb_rate_max_m_s", o.climb_rate_max_m_s);
}

template <class V>
void visit(V&& v, Ping360DeviceOptions& o) {
  v("motor_s_per_grad", o.motor_s_per_grad);
  v("overhead_s", o.overhead_s);
  v("response_s", o.response_s);
}

template <class V>
void visit(V&& v, EmulatorPorts& o) {
  int mavlink = o.mavlink, ping360 = o.ping360, ping1d = o.ping1d;
  v("bind_address", o.bind_address);
  v("mavlink", mavlink);
  v("ping360", ping360);
  v("ping1d", ping1d);
  v("mavlink_push", o.mavlink_push);
  int discovery = o.discovery, baud = static_cast<int>(o.serial_baud);
  v("ping360_pty", o.ping360_pty);
  v("ping1d_pty", o.ping1d_pty);
  v("serial_baud", baud);
  v("ping360_discovery", o.ping360_discovery);
  v("discovery", discovery);
  o.discovery = static_cast<std::uint16_t>(std::clamp(discovery, 0, 65535));
  o.serial_baud = static_cast<unsigned>(std::max(0, baud));
  o.mavlink = static_cast<std::uint16_t>(std::clamp(mavlink, 0, 65535));
  o.ping360 = static_cast<std::uint16_t>(std::clamp(ping360, 0, 65535));
  o.ping1d = static_cast<std::uint16_t>(std::clamp(ping1d, 0, 65535));
}

template <class T>
void read_into(const io::ConfigFile& config, const std::string& name, T& options,
               std::vector<std::string>& errors) {
  io::ConfigSection section = config.section(name);
  visit([&](const char* key, auto& field) { section.read(key, field); }, options);
  section.append_errors_to(errors);
}

void read_faults(const io::ConfigFile& config, std::vector<Fault>& faults, std::vector<std::string>& errors) {
  for (std::size_t i = 0; config.has_section("emulator.fault[" + std::to_string(i) + "]"); ++i) {
    io::ConfigSection s = config.section("emulator.fault[" + std::to_string(i) + "]");
    std::string kind, target;
    s.read("kind", kind);
    s.read("target", target);
    std::vector<std::pair<std::string, double>> settings;
    const std::pair<const char*, const char*> keys[] = {
        {"start_s", "start"},     {"duration_s", "duration"}, {"probability", "probability"},
        {"delay_ms", "delay_ms"}, {"jitter_ms", "jitter_ms"}, {"efficiency", "efficiency"},
        {"speed_m_s", "speed"},   {"ramp_s", "ramp"}};
    for (const auto& [key, spec_key] : keys) {
      std::optional<double> v;
      s.read(key, v);
      if (v) settings.emplace_back(spec_key, *v);
    }
    Fault fault;
    if (const std::string problem = make_fault(kind, target, settings, fault); !problem.empty())
      s.add_errors({"emulator.fault: " + problem});
    else
      faults.push_back(fault);
    s.append_errors_to(errors);
  }
}

}  // namespace

const std::vector<std::string>& emulator_tables() {
  static const std::vector<std::string> tables = {"emulator",        "emulator.vehicle",   "emulator.current",
                                                  "emulator.tether", "emulator.autopilot", "emulator.ping360",
                                                  "emulator.ports"};
  return tables;
}

std::vector<std::string> read_emulator_options(const io::ConfigFile& config, EmulatorOptions& o) {
  SimulationOptions sim;
  sim.seed = o.seed;
  sim.speed_of_sound_m_s = o.speed_of_sound_m_s;
  sim.pipe = o.pipe;
  sim.nav = o.nav;
  sim.ping360 = o.ping360.acoustic;
  sim.ping1d = o.ping1d.acoustic;
  std::vector<std::string> errors = read_simulation_options(config, sim, emulator_tables());
  o.seed = sim.seed;
  o.speed_of_sound_m_s = sim.speed_of_sound_m_s;
  o.pipe = sim.pipe;
  o.nav = sim.nav;
  o.ping360.acoustic = sim.ping360;
  o.ping1d.acoustic = sim.ping1d;
  {
    io::ConfigSection top = config.section("emulator");
    top.read("duration_s", o.duration_s);
    top.accept("fault");  // [[emulator.fault]], read by read_faults
    top.append_errors_to(errors);
  }
  read_into(config, "emulator.vehicle", o.vehicle, errors);
  read_into(config, "emulator.current", o.vehicle.current, errors);
  read_into(config, "emulator.tether", o.vehicle.tether, errors);
  read_into(config, "emulator.autopilot", o.autopilot, errors);
  read_into(config, "emulator.ping360", o.ping360, errors);
  read_into(config, "emulator.ports", o.ports, errors);
  read_faults(config, o.faults, errors);
  if (errors.empty())
    for (const std::string& e : validate(o)) errors.push_back(config.file().string() + ": " + e);
  return errors;
}

io::Result<EmulatorOptions> load_emulator_options(const std::filesystem::path& file) {
  auto config = io::ConfigFile::load(file);
  if (!config) return tl::unexpected(config.error());
  EmulatorOptions options;
  const std::vector<std::string> errors = read_emulator_options(*config, options);
  if (errors.empty()) return options;
  io::IoError error;
  error.file = file;
  error.offset = io::kWholeFile;
  error.field = "emulator";
  for (std::size_t i = 0; i < errors.size(); ++i) error.what += (i ? "\n" : "") + errors[i];
  return tl::unexpected(error);
}

}  // namespace pipescan::sim
