#pragma once
// pipescan-live's config (TOML, docs/live.md): [live] (pipe radius, command rate, mode, RC overrides),
// [live.links], [live.control], [live.sticks], [live.watchdog], [live.ping360], [live.ping1d],
// [live.ping360_discovery], and the estimator's [ranges...] and [track...] tables as `track` reads
// them. Keys are the Options field names; every problem comes back at once, naming file, line, key.
#include <filesystem>
#include <string>
#include <vector>

#include "pipescan/io/config/config_file.h"
#include "pipescan/pipeline/live_loop.h"

namespace pipescan::pipeline {

std::vector<std::string> read_live_options(const io::ConfigFile& config, LiveOptions& options);
io::Result<LiveOptions> load_live_options(const std::filesystem::path& file);

}  // namespace pipescan::pipeline
