#pragma once
// Reads core::RangeExtractorOptions from the project config (TOML): [ranges] holds detector
// ("first_return", "paper", "cwt", "threshold", "strongest"), mapping ("published", "edge_centre") and
// filter_enabled; [ranges.first_return], [ranges.paper], [ranges.cwt], [ranges.threshold],
// [ranges.strongest] and [ranges.filter] hold the fields of the matching Options struct, keys =
// field names. Absent keys
// keep their defaults. Returns every problem ("file:line: section.key ...", unknown keys, and each
// validate() message with its section); empty = options filled and valid. Not thread-safe.
#include <string>
#include <vector>

#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/config/config_file.h"

namespace pipescan::io {

std::vector<std::string> read_range_options(const ConfigFile& file, core::RangeExtractorOptions& options);

}  // namespace pipescan::io
