#pragma once
// What a .tlog holds, read in one streaming pass: message counts by id and name, first and last
// time and duration, the (sysid, compid) pairs seen, frame versions, the vehicle's last heartbeat,
// depth range (via telemetry_units.h), STATUSTEXT lines, and every problem with its file offset.
// Backs `pipescan info` for .tlog files. Pure function of the file; thread-safe.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/mavlink/messages.h"
#include "pipescan/io/mavlink/telemetry_units.h"
#include "pipescan/io/mavlink/tlog_reader.h"

namespace pipescan::io::mavlink {

struct TlogSummaryOptions {
  TlogReaderOptions reader;
  TelemetryUnitsOptions units;        // depth source, density, surface pressure for the depth range
  std::size_t max_problems = 1000;    // problems kept in full (all are counted)
  std::size_t max_statustexts = 200;  // STATUSTEXT lines kept (all are counted)
};

struct TlogMessageCount {
  std::string name;  // "ATTITUDE", or "msgid 33" for an id pipescan does not know
  std::uint64_t count = 0;
};

struct TlogStatustext {
  double t_s = 0.0;
  std::uint8_t severity = 0;
  std::string text;
};

struct TlogSummary {
  std::filesystem::path file;
  TlogReaderStats stats;
  std::map<std::uint32_t, TlogMessageCount> messages;                      // by msgid
  std::map<std::pair<std::uint8_t, std::uint8_t>, std::uint64_t> sources;  // (sysid, compid) -> frames
  std::optional<double> first_t_s, last_t_s;  // Unix seconds of the first and last record (file order)
  double duration_s = 0.0;                    // latest - earliest (the file's order may go back)
  std::vector<IoError> problems;              // first max_problems
  std::uint64_t problems_total = 0;
  // The vehicle: last HEARTBEAT from the telemetry source (compid per units.source_compid) whose
  // autopilot is not MAV_AUTOPILOT_INVALID.
  std::optional<Heartbeat> vehicle_heartbeat;
  // Depth from units.depth_source.
  std::uint64_t depth_samples = 0;
  std::optional<double> depth_min_m, depth_max_m;
  std::optional<double> surface_pressure_pa;  // used for the depths
  std::uint64_t attitude_samples = 0;
  std::uint64_t statustexts_total = 0;
  std::vector<TlogStatustext> statustexts;  // first max_statustexts
};

// Reads the whole file. Fails only when the file cannot be opened or the options are invalid;
// damage inside is in problems.
Result<TlogSummary> summarize_tlog(const std::filesystem::path& file, const TlogSummaryOptions& options = {});

}  // namespace pipescan::io::mavlink
