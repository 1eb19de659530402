#pragma once
// An emulator world from TOML: the simulator's sections ([sim], [sim.pipe] and its deformations,
// [sim.ping360], [sim.ping1d], [sim.nav]: any `pipescan simulate` config is a world) plus
// [emulator] (duration_s), [emulator.vehicle], [emulator.current], [emulator.tether],
// [emulator.autopilot], [emulator.ping360], [emulator.ports] and [[emulator.fault]]. Keys are the
// Options field names; every problem comes back at once, naming file, line and key.
#include <filesystem>

#include "pipescan/io/config/config_file.h"
#include "pipescan/io/io_error.h"
#include "pipescan/sim/emulator/emulator_options.h"

namespace pipescan::sim {

std::vector<std::string> read_emulator_options(const io::ConfigFile& config, EmulatorOptions& options);
// The [emulator...] tables a world adds to a simulate config (`pipescan simulate` accepts a world).
const std::vector<std::string>& emulator_tables();
io::Result<EmulatorOptions> load_emulator_options(const std::filesystem::path& file);

}  // namespace pipescan::sim
