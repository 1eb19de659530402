#pragma once
// Puts one inspection's recordings on one clock (the first Ping360 log's) before a Timeline streams
// them: sorts the logs by sensor (Ping Viewer header; a headerless log is a Ping360's), takes the
// Ping1D logs' offsets from an option or the file names, and the telemetry's from an option, a start
// time, or automatic alignment (depth + Ping1D range most nearly constant, else equal spans aligned
// at their starts; docs/telemetry.md). Every decision is reported in `notes`, so the outputs can say
// how the clocks were joined. Shared by every front end (pipeline/inspection_run.h).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/timeline/timeline.h"

namespace pipescan::pipeline {

struct TimelineInputs {
  std::vector<std::filesystem::path> logs;      // Ping Viewer logs, any sensor
  std::optional<std::filesystem::path> ping1d;  // one more Ping1D log
  std::optional<std::filesystem::path> telemetry;
  std::optional<double> telemetry_offset_s;    // explicit: added to the tlog's Unix times
  std::optional<double> start_time_unix_s;     // explicit: the Ping360 log's start as Unix time
  std::optional<double> ping1d_time_offset_s;  // explicit: added to the Ping1D logs' times
  double speed_of_sound_m_s = io::ping::kDefaultSpeedOfSound_m_s;
  io::mavlink::TelemetryUnitsOptions telemetry_units;
  io::timeline::NavInterpolatorOptions nav;  // telemetry interpolation ([track] in the config)
};

struct TimelineSetup {
  std::vector<io::timeline::SonarLogInput> sonar;  // Ping360 logs first, then the Ping1D logs
  std::size_t ping360_logs = 0;
  std::optional<io::timeline::TelemetryInput> telemetry;
  std::vector<std::string> notes;         // how each offset was found, and warnings
  std::optional<double> wander_period_s;  // the vehicle's, from the telemetry's depth (none: too few swings)
};

// Fails when a log cannot be read, no Ping360 log is among the inputs, or telemetry is given but no
// offset can be found.
io::Result<TimelineSetup> set_up_timeline(const TimelineInputs& inputs);

// "1700000000.5" or "2023-11-14T22:13:20.5" (UTC) -> Unix seconds.
std::optional<double> parse_start_time(const std::string& text);

}  // namespace pipescan::pipeline
