#pragma once
// Every option of one inspection as JSON, from the options' field lists: the inputs (radius,
// estimator, station source, clocks, files) and the options each stage was built with, by their
// config keys. Written into summary.json, so a report records the exact parameters it was made
// with, and into the report's up-to-date stamp, so any change of option redoes it.
#include <nlohmann/json.hpp>

#include "pipescan/pipeline/inspection_options.h"

namespace pipescan::pipeline {

// "inputs" and, when the options resolve, "stages" (ranges, track, inspect); else "error".
nlohmann::json options_json(const InspectionOptions& options);
// The same with the stages as a pipeline was built with them (InspectionPipeline::options()).
nlohmann::json options_json(const InspectionOptions& options, const ResolvedOptions& resolved);

}  // namespace pipescan::pipeline
