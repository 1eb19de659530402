#pragma once
// Simulator options from the project's TOML config and back to JSON. Sections: [sim] (seed,
// duration_s, speed_of_sound_m_s), [sim.pipe], [sim.trajectory], [sim.ping360], [sim.ping1d],
// [sim.nav]; deformations as arrays of tables [[sim.pipe.dent]], [[sim.pipe.constriction]],
// [[sim.pipe.ellipse]], [[sim.pipe.corrugation]], [[sim.pipe.bend]]. Keys are the Options field
// names (simulation.h and the headers it includes). Absent keys keep their defaults; an array of
// tables, when present, replaces the default list. Every problem comes back at once.
#include <filesystem>
#include <string>
#include <vector>

#include "pipescan/io/config/config_file.h"
#include "pipescan/io/io_error.h"
#include "pipescan/sim/simulation.h"

namespace pipescan::sim {

// Reads the sim sections of config into options; returns the problems ("file:line: key: rule"
// for wrong types and unknown keys and tables, "file: [section] Struct::field = v: rule" for broken
// rules). also_known: the tables a caller reads from the same file (a world's [emulator.*]).
std::vector<std::string> read_simulation_options(const io::ConfigFile& config, SimulationOptions& options,
                                                 const std::vector<std::string>& also_known = {});

// Loads a file; the IoError's `what` lists every problem, one per line.
io::Result<SimulationOptions> load_simulation_options(const std::filesystem::path& file);

// The options as pretty JSON with the same keys and nesting as the TOML (scenario.json), plus a
// "derived" object (the Ping360 settings actually used). Deterministic text.
std::string to_json(const SimulationOptions& options);

}  // namespace pipescan::sim
