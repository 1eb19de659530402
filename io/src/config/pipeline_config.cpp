#include "pipescan/io/config/pipeline_config.h"

#include <algorithm>
#include <string_view>
#include <utility>

#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/io/config/options_reader.h"
#include "pipescan/io/config/range_options_file.h"
#include "pipescan/io/config/track_options_file.h"

namespace pipescan::io {
namespace {

// Every table the readers read, from the options' field lists: [ranges...], [track...] and the four
// [inspect...] tables (test PipelineTables.*).
std::vector<std::string> known_tables() {
  std::vector<std::string> tables;
  core::RangeExtractorOptions ranges;
  collect_tables("ranges", ranges, tables);
  core::CentreTrackerOptions tracker;
  collect_tables("track", tracker, tables);
  core::SectionBuilderOptions sections;
  collect_tables("inspect.sections", sections, tables);
  core::SectionFitOptions fit;
  collect_tables("inspect.section_fit", fit, tables);
  core::BaseDiameterOptions base;
  collect_tables("inspect.base_diameter", base, tables);
  core::DefectDetectorOptions defects;
  collect_tables("inspect.defects", defects, tables);
  return tables;
}

}  // namespace

std::vector<std::string> unknown_pipeline_tables(const ConfigFile& file) {
  std::vector<std::string> errors;
  const std::vector<std::string> tables = known_tables();
  for (const auto& t : file.tables_with_keys()) {
    if (std::find(tables.begin(), tables.end(), t.name) != tables.end()) continue;
    std::string known;
    for (const auto& k : tables) known += (known.empty() ? "" : ", ") + k;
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
