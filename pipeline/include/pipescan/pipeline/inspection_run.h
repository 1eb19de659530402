#pragma once
// The one loop over recorded files: joins the recordings' clocks (timeline_setup.h), makes the
// pipeline (inspection_pipeline.h), streams every timeline event through it and hands each output to
// an observer: the CSV of `track`, the result of `inspect` and `report`, the desktop app's model.
// Fails when a recording cannot be opened or aligned or an option is invalid; damage met on the way
// (parse problems) goes to on_problem and the run goes on; an observer may stop it (keep_going).
#include "pipescan/io/io_error.h"
#include "pipescan/io/timeline/timeline.h"
#include "pipescan/pipeline/inspection_options.h"
#include "pipescan/pipeline/inspection_pipeline.h"
#include "pipescan/pipeline/timeline_setup.h"

namespace pipescan::pipeline {

class PipelineObserver {
 public:
  virtual ~PipelineObserver() = default;
  // The clocks are joined and the pipeline made (its resolved options), before the first event.
  virtual void on_start(const TimelineSetup& /*setup*/, const InspectionPipeline& /*pipeline*/) {}
  virtual void on_problem(const io::IoError& /*problem*/) {}
  // A Ping360 ping's outputs; an observer may take the sections' fits out of it.
  virtual void on_ping(PingOutput& /*ping*/, const InspectionPipeline& /*pipeline*/) {}
  virtual void on_finish(PipelineTotals& /*totals*/, const io::timeline::TimelineStats& /*stats*/) {}
  // Asked before each event: false stops the run, which then fails with "cancelled".
  virtual bool keep_going() const { return true; }
};

io::Result<void> run_inspection(const InspectionOptions& options, PipelineObserver& observer);

}  // namespace pipescan::pipeline
