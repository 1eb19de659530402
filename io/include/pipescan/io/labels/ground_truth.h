#pragma once
// Ground truth for a Ping360 log's wall ranges, by ping index: a labels CSV (range_labels.h) or the
// simulator's truth_pings.csv (docs/simulator.md), told apart by the header (`wall_range_m` and
// `index`). In the simulator's truth a dropout ping (no echo rendered) has no wall. Errors name the
// file and line.
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "pipescan/io/io_error.h"

namespace pipescan::io {

struct TruthPing {
  std::optional<double> range_m;  // nullopt = no wall visible
  double time_s = 0.0;
  double angle_grad = 0.0;
};

struct GroundTruth {
  std::string kind;  // "simulator truth" or "labels"
  std::map<std::size_t, TruthPing> pings;
  std::size_t other_logs = 0;  // labels naming another log (ignored)
  std::size_t duplicates = 0;  // pings labelled twice (the last label kept)
};

// log_name: the file name of the log scored; labels naming another log are left out.
Result<GroundTruth> read_ground_truth(const std::filesystem::path& file, const std::string& log_name);

}  // namespace pipescan::io
