#pragma once
// Writes one simulated run as a dataset folder: ping360.bin and ping1d.bin (Ping Viewer v1 logs,
// replayable in Ping Viewer and readable by io::pingviewer::LogReader), telemetry.tlog (the nav
// samples as ArduSub's SCALED_PRESSURE2 / ATTITUDE / RAW_IMU at the nav rate, Unix-stamped from
// kRecordingStartUnix_s), the ground truth as CSV (truth_pings.csv, truth_ping1d.csv,
// truth_nav.csv, defects.csv), defects.json and scenario.json (the options used, plus the recording
// start). Same options -> byte-identical files. Columns: docs/simulator.md.
// Invalid options throw std::invalid_argument; a file that cannot be written is an IoError.
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/pingviewer/log_header.h"
#include "pipescan/sim/simulation.h"

namespace pipescan::sim {

// The recording's start on the Unix clock: Ping Viewer logs count seconds from it, telemetry.tlog is
// stamped with it plus the event time. Fixed (not the wall clock) so reruns are byte-identical; the
// logs are named ping360.bin / ping1d.bin, so this (also in scenario.json, "recording") is the only
// place that says when they started. 2024-06-01T12:00:00Z.
inline constexpr double kRecordingStartUnix_s = 1717243200.0;
inline constexpr const char* kRecordingStartUtc = "2024-06-01T12:00:00Z";

struct DatasetSummary {
  std::size_t ping360_pings = 0;
  std::size_t ping1d_readings = 0;
  std::size_t nav_samples = 0;
  std::vector<std::filesystem::path> files;  // everything written, in writing order
};

// Creates out_dir if needed and (over)writes the dataset files in it.
io::Result<DatasetSummary> write_dataset(const SimulationOptions& options,
                                         const std::filesystem::path& out_dir);

// The Ping Viewer log header the simulator writes (fixed strings, so files are reproducible).
io::pingviewer::LogHeader simulator_log_header(io::pingviewer::SensorType sensor);

}  // namespace pipescan::sim
