#pragma once
// The tables a pipeline config (--config of ranges, evaluate, track, inspect, report) may hold. A
// table that is none of them is most likely misspelt ([track.estimator.circle_fit] for
// [track.circle_fit]): read as absent, it would silently keep the defaults. Top-level keys (the root
// table) are unknown too: every setting belongs to a stage.
#include <string>
#include <vector>

#include "pipescan/io/config/config_file.h"

namespace pipescan::io {

// "file:line: [name]: unknown table (known: ...)" for each table with keys that no reader reads.
std::vector<std::string> unknown_pipeline_tables(const ConfigFile& file);

}  // namespace pipescan::io
