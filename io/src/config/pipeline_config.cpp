#include "pipescan/io/config/pipeline_config.h"

#include <algorithm>
#include <string_view>
#include <utility>

#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/centre_smoother.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/io/config/options_reader.h"
#include "pipescan/io/config/range_options_file.h"
#include "pipescan/io/config/track_options_file.h"

namespace pipescan::io {
namespace {

// Every table the readers read, from the options' field lists: [ranges...], [track...] and the
// [inspect...] tables (test PipelineTables.*).
std::vector<std::string> known_tables() {
  std::vector<std::string> tables;
  auto add = [&tables](const char* table, auto options) { collect_tables(table, options, tables); };
  add("ranges", core::RangeExtractorOptions{});
  add("track", core::CentreTrackerOptions{});
  add("inspect.centre_smoothing", core::CentreSmootherOptions{});
  add("inspect.sections", core::SectionBuilderOptions{});
  add("inspect.section_fit", core::SectionFitOptions{});
  add("inspect.base_diameter", core::BaseDiameterOptions{});
  add("inspect.defects", core::DefectDetectorOptions{});
  return tables;
}

}  // namespace

std::vector<std::string> unknown_pipeline_tables(const ConfigFile& file,
                                                 std::span<const std::string_view> also_known) {
  std::vector<std::string> tables = known_tables();
  tables.insert(tables.end(), also_known.begin(), also_known.end());
  return file.unknown_tables(tables);
}

namespace {
std::vector<std::string> read_ranges(const ConfigFile& file, core::RangeExtractorOptions& ranges,
                                     std::span<const std::string_view> also_known) {
  auto errors = unknown_pipeline_tables(file, also_known);
  for (auto& e : read_range_options(file, ranges)) errors.push_back(std::move(e));
  return errors;
}
}  // namespace

std::vector<std::string> read_pipeline_options(const ConfigFile& file, core::RangeExtractorOptions& ranges) {
  return read_ranges(file, ranges, {});
}

std::vector<std::string> read_pipeline_options(const ConfigFile& file, core::RangeExtractorOptions& ranges,
                                               core::CentreTrackerOptions& tracker,
                                               timeline::NavInterpolatorOptions& nav,
                                               std::span<const std::string_view> also_known) {
  auto errors = read_ranges(file, ranges, also_known);
  for (auto& e : read_track_options(file, tracker, nav)) errors.push_back(std::move(e));
  return errors;
}

}  // namespace pipescan::io
