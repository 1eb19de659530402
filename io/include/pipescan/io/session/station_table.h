#pragma once
// A station table: CSV rows of (time, distance along the pipe), from an odometer, a tether payout
// counter or the simulator's truth_pings.csv. The header names the columns (order free, extra
// columns ignored); '#' lines are comments; CRLF accepted. Strict: every time and distance a
// finite number, times strictly increasing; an error names the file, line and column.
#include <filesystem>
#include <initializer_list>
#include <vector>

#include "pipescan/core/inspect/station_source.h"
#include "pipescan/io/io_error.h"

namespace pipescan::io {

// time_columns / distance_columns: the accepted header names, first match wins.
Result<std::vector<core::DistanceSample>> read_station_table(
    const std::filesystem::path& file, std::initializer_list<const char*> time_columns,
    std::initializer_list<const char*> distance_columns);

}  // namespace pipescan::io
