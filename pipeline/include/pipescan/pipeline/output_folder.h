#pragma once
// Outputs never overwrite inputs: an inspection's output folder may not be a session folder (one
// holding session.toml) nor the folder of any file the inspection reads (logs, telemetry, station
// table, config). Checked before anything is written.
#include <filesystem>

#include "pipescan/io/io_error.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/pipeline/inspection_options.h"

namespace pipescan::pipeline {

io::Result<void> check_output_folder(const std::filesystem::path& out, const io::Session& session,
                                     const InspectionOptions& options);

}  // namespace pipescan::pipeline
