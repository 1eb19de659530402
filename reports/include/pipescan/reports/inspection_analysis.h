#pragma once
// One inspection, end to end, as the report needs it: the pipeline's one pass (pipeline/inspection_run.h)
// collected into an InspectionResult for the file writers, figures and PDF: a record per ping, the
// sections, the defects, the waterfall image and a few raw sweeps. Bad input (damaged logs, gaps,
// missing telemetry) is reported in the result's warnings and the run goes on.
#include <cstddef>
#include <functional>

#include "pipescan/io/io_error.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/pipeline/inspection_options.h"
#include "pipescan/reports/inspection_result.h"

namespace pipescan::reports {

// The figures' raw data: the waterfall image (and the first pass over the Ping360 log that sizes it)
// and the kept sweeps. `inspect`, which draws nothing, turns it off; result.waterfall and
// result.sweeps are then empty.
struct FigureDataOptions {
  bool enabled = true;
  std::size_t max_sweeps_kept = 6;  // raw sweeps kept for polar images (spread along the pipe)
};

// Called now and then with the fraction of the time span reached; false stops the analysis, which
// then fails with "cancelled" (a viewer's cancel).
using AnalysisProgress = std::function<bool(double)>;
io::Result<InspectionResult> analyse_inspection(const io::Session& session,
                                                const pipeline::InspectionOptions& options,
                                                const FigureDataOptions& figures = {},
                                                const AnalysisProgress& progress = {});

}  // namespace pipescan::reports
