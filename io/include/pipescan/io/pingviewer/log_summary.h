#pragma once
// What a Ping Viewer log holds, read in one streaming pass: header, message counts, duration,
// Ping360 scan geometry and settings (each as a histogram: settings change mid-file in real logs),
// Ping1D readings, and every problem with its file offset. Backs `pipescan info`.
#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/pingviewer/log_header.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::io::pingviewer {

struct LogSummaryOptions {
  double speed_of_sound_m_s = 1500.0;  // for the implied Ping360 range; not in the log
  std::size_t max_problems = 1000;     // problems kept in full (all are counted)
};

struct LogSummary {
  std::filesystem::path file;
  LogHeader header;
  std::optional<LogStartTime> start_time;  // from the file name
  LogReaderStats stats;
  std::vector<IoError> problems;           // first max_problems
  std::uint64_t problems_total = 0;
  double duration_s = 0.0;                 // last record time - first record time
  std::optional<ping::DeviceInformation> device;

  // Ping360 device_data / auto_device_data that are valid profiles.
  std::uint64_t ping360_profiles = 0;
  std::uint64_t ping360_bad_profiles = 0;  // number_of_samples disagrees with data, or no data
  std::optional<int> angle_min_grad, angle_max_grad;
  int distinct_angles = 0;                        // of the 400 head positions
  // Coverage: the visited angles seen as a circle; the largest gap between neighbours decides.
  // A full turn has no gap wider than the typical step; otherwise the sector runs clockwise (in
  // device angle) from sector_start_grad to sector_end_grad, wrapping through 0 if need be.
  bool full_turn = false;
  std::optional<int> sector_start_grad, sector_end_grad;
  std::optional<int> typical_step_grad;           // most common non-zero step
  std::map<int, std::uint64_t> angle_steps_grad;  // signed step between successive pings, wrapped to [-200, 200)
  std::map<int, std::uint64_t> samples;           // number_of_samples
  std::map<int, std::uint64_t> sample_period_ticks;
  std::map<int, std::uint64_t> frequency_khz;
  std::map<int, std::uint64_t> gain_setting;
  std::map<int, std::uint64_t> transmit_duration_us;
  std::map<int, std::uint64_t> range_mm;          // implied range at speed_of_sound_m_s, rounded to mm

  // Ping1D distance readings (distance, distance_simple, profile).
  std::uint64_t ping1d_readings = 0;
  std::optional<double> ping1d_distance_min_m, ping1d_distance_max_m;
  double ping1d_confidence_mean_pct = 0.0;
  std::optional<double> ping1d_speed_of_sound_m_s;  // last speed_of_sound message
};

// Reads the whole file. Fails only when the file cannot be opened or is not a Ping Viewer log;
// damage inside a readable log is in problems.
Result<LogSummary> summarize_log(const std::filesystem::path& file, const LogSummaryOptions& options = {});

}  // namespace pipescan::io::pingviewer
