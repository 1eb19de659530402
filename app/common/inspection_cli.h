#pragma once
// The options `inspect` and `report` share (pipe radius, sensor mounting, clocks, station source,
// config file), declared once on a CLI11 subcommand and turned into pipeline::InspectionOptions.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/pipeline/inspection_options.h"

namespace pipescan::app {

struct InspectionArgs {
  std::optional<double> radius_m;
  std::string estimator = "sweep_circle_fit";
  std::optional<double> ping360_zero;
  bool ping360_ccw = false;
  std::string ping360_offset, ping1d_offset;  // "X,Y,Z"
  std::string telemetry, ping1d, start_time;
  std::optional<double> telemetry_offset_s, ping1d_time_offset_s;
  std::optional<double> speed_of_sound_m_s;  // default io::ping::kDefaultSpeedOfSound_m_s
  std::string station;  // empty: the session's station table, else constant_speed
  double speed_m_s = 0.25;
  std::optional<double> length_m, entry_s, exit_s;
  std::string station_table;
  std::string config;
};

// "X,Y,Z" in metres (a sensor position in the body frame), or nullopt.
std::optional<Eigen::Vector3d> parse_xyz(const std::string& text);

// Declares the shared options on cli; the values land in *args. Without stations: no station, length,
// entry, exit or station-table options (`track`).
void add_inspection_options(CLI::App& cli, InspectionArgs& args, bool stations = true);

// The --estimator values: the method names and the former names "paper" and "ours".
inline const std::vector<std::string> kEstimatorNames = {"sweep_circle_fit", "two_point_filter", "ours",
                                                         "paper"};

// Options for one inspection; errors are printed as "pipescan <cmd>: ..." lines and give nullopt.
std::optional<pipeline::InspectionOptions> inspection_options(const InspectionArgs& args,
                                                              const std::string& command);

}  // namespace pipescan::app
