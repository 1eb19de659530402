#include "pipescan/pipeline/inspection_options.h"

#include "pipescan/io/config/track_options_file.h"

namespace pipescan::pipeline {
namespace {

// With depth in the section pose the fit's vertical drift is only the pipe's own slope: 1 cm/s is a
// 3 % grade at 0.3 m/s (docs/centre-estimation.md, "Tracking on logs").
constexpr double kDepthKnownVerticalDriftSd_m_s = 0.01;

}  // namespace

void apply_session(const io::Session& session, InspectionOptions& o) {
  o.timeline.logs.clear();
  if (session.ping360) o.timeline.logs.push_back(*session.ping360);
  if (session.ping1d) o.timeline.logs.push_back(*session.ping1d);
  if (session.telemetry && !o.timeline.telemetry) o.timeline.telemetry = *session.telemetry;
  if (!o.given.radius_m && session.metadata.nominal_diameter_m)
    o.radius_m = *session.metadata.nominal_diameter_m / 2.0;
  if (!o.given.speed_of_sound_m_s && session.metadata.speed_of_sound_m_s)
    o.timeline.speed_of_sound_m_s = *session.metadata.speed_of_sound_m_s;
  if (!o.timeline.start_time_unix_s && !o.timeline.telemetry_offset_s && session.metadata.start_unix_s)
    o.timeline.start_time_unix_s = session.metadata.start_unix_s;
  if (!o.given.station && session.station_table) {  // what the session knows beats a constant speed
    o.station.kind = core::StationSourceKind::Odometer;
    o.station.table = *session.station_table;
    o.station.note = session.station_note;
  }
}

io::Result<ResolvedOptions> resolve(const InspectionOptions& o, const TelemetryFacts& telemetry) {
  const bool depth_known = telemetry.depth_known;
  ResolvedOptions r{o.ranges, o.tracker, o.centre_smoothing, o.sections, o.fit, o.base, o.defects};
  r.tracker.estimator = o.estimator == core::CentreMethod::TwoPointFilter
                            ? core::paper_estimator_options(o.radius_m)
                            : core::ours_tracking_options(o.radius_m);
  if (depth_known)
    r.tracker.estimator.circle_fit.vertical_drift_prior_sd_m_s = kDepthKnownVerticalDriftSd_m_s;
  if (o.config) {
    const auto errors = io::read_track_estimator_options(*o.config, r.tracker.estimator);
    if (!errors.empty()) return tl::unexpected(io::located_message(errors.front()));
  }
  const double diameter_m = 2.0 * o.radius_m;
  r.fit.nominal_diameter_m = diameter_m;
  r.base.nominal_diameter_m = diameter_m;
  r.base.bins = r.fit.bins;
  if (telemetry.wander_period_s && r.centre_smoothing.wander_period_from_depth)
    r.centre_smoothing.wander_period_s = *telemetry.wander_period_s;
  r.base.sections_per_window = std::max(1.0, r.sections.window_rad / r.sections.stride_rad);
  return r;
}

}  // namespace pipescan::pipeline
