#include "pipescan/io/config/pipeline_config.h"

#include <algorithm>
#include <array>
#include <string_view>
#include <utility>

#include "pipescan/io/config/range_options_file.h"
#include "pipescan/io/config/track_options_file.h"

namespace pipescan::io {
namespace {

// The sections read by read_range_options (range_options_file.cpp), read_track_options
// (track_options_file.cpp) and read_inspect_options (inspect_options_file.cpp); a reader that adds a
// table adds it here (test PipelineTables.*).
constexpr std::array<std::string_view, 16> kTables = {"ranges",
                                                      "ranges.paper",
                                                      "ranges.cwt",
                                                      "ranges.threshold",
                                                      "ranges.strongest",
                                                      "ranges.first_return",
                                                      "ranges.filter",
                                                      "track",
                                                      "track.ping360",
                                                      "track.ping1d",
                                                      "track.circle_fit",
                                                      "track.estimator",
                                                      "inspect.sections",
                                                      "inspect.section_fit",
                                                      "inspect.base_diameter",
                                                      "inspect.defects"};

}  // namespace

std::vector<std::string> unknown_pipeline_tables(const ConfigFile& file) {
  std::vector<std::string> errors;
  for (const auto& t : file.tables_with_keys()) {
    if (std::find(kTables.begin(), kTables.end(), t.name) != kTables.end()) continue;
    std::string known;
    for (const auto k : kTables) known += (known.empty() ? "" : ", ") + std::string(k);
    errors.push_back(file.file().string() + ":" + std::to_string(t.line) + ": [" +
                     (t.name.empty() ? std::string("top level") : t.name) +
                     "]: unknown table (known: " + known + ")");
  }
  return errors;
}

std::vector<std::string> read_pipeline_options(const ConfigFile& file, core::RangeExtractorOptions& ranges) {
  auto errors = unknown_pipeline_tables(file);
  for (auto& e : read_range_options(file, ranges)) errors.push_back(std::move(e));
  return errors;
}

std::vector<std::string> read_pipeline_options(const ConfigFile& file, core::RangeExtractorOptions& ranges,
                                               core::CentreTrackerOptions& tracker,
                                               timeline::NavInterpolatorOptions& nav) {
  auto errors = read_pipeline_options(file, ranges);
  for (auto& e : read_track_options(file, tracker, nav)) errors.push_back(std::move(e));
  return errors;
}

}  // namespace pipescan::io
