#pragma once
// Ground-truth wall ranges for Ping360 profiles: the file the labeling tool writes and
// `pipescan evaluate` reads. CSV with a header row naming the columns (order free, extra columns
// ignored, '#' lines are comments):
//   log,ping_index,time_s,angle_grad,range_m,labeler
// ping_index counts the log's usable Ping360 profiles from 0 in file order; an empty range_m means the
// labeler saw no wall echo in that profile. Errors name the file, line and column.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"

namespace pipescan::io {

inline constexpr double kMaxLabelRange_m = 100.0;  // twice the Ping360's 50 m reach: no wall lies beyond

struct RangeLabel {
  std::string log;                 // file name of the log the ping belongs to
  std::size_t ping_index = 0;      // index among the log's usable Ping360 profiles
  double time_s = 0.0;             // elapsed time of the ping in the log
  double angle_grad = 0.0;         // head angle, device gradians
  std::optional<double> range_m;   // wall range; nullopt = no wall visible
  std::string labeler;             // who or what labelled it ("alice", "simulator")
};

Result<std::vector<RangeLabel>> read_range_labels(const std::filesystem::path& file);
Result<void> write_range_labels(const std::filesystem::path& file, const std::vector<RangeLabel>& labels);

}  // namespace pipescan::io
