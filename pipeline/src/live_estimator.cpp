#include "pipescan/pipeline/live_estimator.h"

#include <cmath>

#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_writer.h"

namespace pipescan::pipeline {

io::Result<LiveEstimator> LiveEstimator::create(InspectionOptions options) {
  options.track_only = true;
  options.timeline.nav.causal = true;     // what `track` replays with [track] causal = true
  options.tracker.text_warnings = false;  // no allocation per ping; the recording keeps the flags
  auto pipeline = InspectionPipeline::create(options, TelemetryFacts{true, std::nullopt});
  if (!pipeline) return tl::unexpected(pipeline.error());
  return LiveEstimator(std::move(*pipeline), options.timeline.speed_of_sound_m_s, options.timeline.nav);
}

LiveEstimator::LiveEstimator(InspectionPipeline pipeline, double speed_of_sound_m_s,
                             const io::timeline::NavInterpolatorOptions& nav)
    : pipeline_(std::move(pipeline)), speed_of_sound_m_s_(speed_of_sound_m_s), nav_(nav) {}

const PingOutput* LiveEstimator::add_ping360(double t_s, const io::ping::Ping360DeviceData& data) {
  if (io::ping::ping360_profile_problem(data.angle, data.number_of_samples, data.data.size())) return nullptr;
  return add_profile(log_time_s(t_s), io::ping::to_sonar_profile(data, log_time_s(t_s), speed_of_sound_m_s_));
}

const PingOutput* LiveEstimator::add_ping360(double t_s, const io::ping::Ping360AutoDeviceData& data) {
  if (io::ping::ping360_profile_problem(data.angle, data.number_of_samples, data.data.size())) return nullptr;
  return add_profile(log_time_s(t_s), io::ping::to_sonar_profile(data, log_time_s(t_s), speed_of_sound_m_s_));
}

// The time a Ping Viewer log keeps (whole milliseconds), so that a replay of the recording sees the same.
double LiveEstimator::log_time_s(double t_s) { return io::pingviewer::kept_elapsed_s(t_s); }

const PingOutput* LiveEstimator::add_profile(double t_s, const core::SonarProfile& profile) {
  event_.kind = io::timeline::EventKind::Ping360;
  event_.t_s = event_.source_t_s = t_s;
  event_.profile = profile;
  event_.ping1d.reset();
  event_.nav = nav_.at(t_s);
  const PingOutput* out = pipeline_.add(event_);
  if (out) last_ = *out;
  return out;
}

void LiveEstimator::add_ping1d(double t_s_in, double distance_m, int confidence_pct) {
  const double t_s = log_time_s(t_s_in);
  event_.kind = io::timeline::EventKind::Ping1d;
  event_.t_s = event_.source_t_s = t_s;
  event_.source = 1;
  event_.ping1d = io::timeline::Ping1dReading{distance_m, confidence_pct};
  event_.nav = nav_.at(t_s);
  pipeline_.add(event_);
  event_.source = 0;
}

void LiveEstimator::add_depth(double t_s, double depth_m) { nav_.push_depth(t_s, depth_m); }

void LiveEstimator::add_attitude(double t_s, double roll_rad, double pitch_rad, double yaw_rad) {
  nav_.push_attitude(t_s, {roll_rad, pitch_rad, yaw_rad});
}

}  // namespace pipescan::pipeline
