#include "pipescan/pipeline/inspection_run.h"

namespace pipescan::pipeline {

io::Result<void> run_inspection(const InspectionOptions& options, PipelineObserver& observer) {
  auto setup = set_up_timeline(options.timeline);
  if (!setup) return tl::unexpected(setup.error());
  if (options.estimator == core::CentreMethod::TwoPointFilter && setup->sonar.size() == setup->ping360_logs)
    return tl::unexpected(io::file_error(setup->sonar.front().file, "--estimator",
                                         "the two-point filter needs a Ping1D log (--ping1d, or one in the "
                                         "session); without one it gives no centre"));
  auto pipeline = InspectionPipeline::create(options, {setup->telemetry.has_value(), setup->wander_period_s});
  if (!pipeline) return tl::unexpected(pipeline.error());

  io::timeline::TimelineOptions timeline_options;
  timeline_options.speed_of_sound_m_s = options.timeline.speed_of_sound_m_s;
  timeline_options.telemetry_units = options.timeline.telemetry_units;
  timeline_options.nav = options.timeline.nav;
  auto timeline = io::timeline::Timeline::open(setup->sonar, setup->telemetry, timeline_options);
  if (!timeline) return tl::unexpected(timeline.error());

  observer.on_start(*setup, *pipeline);
  while (auto item = (*timeline)->next()) {
    if (!observer.keep_going())
      return tl::unexpected(io::file_error(setup->sonar.front().file, "analysis", "cancelled"));
    if (!*item) {
      observer.on_problem(item->error());
      continue;
    }
    if (PingOutput* ping = pipeline->add(**item)) observer.on_ping(*ping, *pipeline);
  }
  PipelineTotals totals = pipeline->finish();
  if (totals.ping360 == 0)  // a log of damage or of another sensor's messages: nothing was inspected
    return tl::unexpected(
        io::file_error(setup->sonar.front().file, "ping360", "no usable Ping360 ping in the log"));
  observer.on_finish(totals, (*timeline)->stats());
  return {};
}

}  // namespace pipescan::pipeline
