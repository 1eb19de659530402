#pragma once
// Runs a batch of inspections (batch.h) on a pool of threads: per input, the session's values on top
// of the command line's options, the up-to-date check against the stamp (every resolved option and
// every input file's identity), the analysis, the report and the stamp written last. One input's
// failure is its index entry's; the others go on. Headless (a QGuiApplication must exist).
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "pipescan/pipeline/inspection_options.h"
#include "pipescan/reports/batch.h"

namespace pipescan::reports {

struct BatchRunOptions {
  std::filesystem::path out;               // one folder per inspection under it
  int jobs = 1;                            // inspections in parallel, >= 1
  bool force = false;                      // redo up-to-date inspections
  std::string version;                     // pipescan's, in every stamp
  pipeline::InspectionOptions inspection;  // the command line's; a session's go under what it gave
};

// The stamp of one inspection: the version, the identity (name, size, modification time) of every
// file it reads (logs, session.toml, telemetry, station table, config) and every option as
// pipeline::options_json gives it.
std::string inspection_stamp(const BatchInput& input, const pipeline::InspectionOptions& options,
                             const std::string& version);

// One entry per input, in input order; done(entry) is called as each ends (serialised).
std::vector<IndexEntry> run_batch(const std::vector<BatchInput>& inputs, const BatchRunOptions& options,
                                  const std::function<void(const IndexEntry&)>& done = {});

}  // namespace pipescan::reports
