#include "pipescan/pipeline/inspection_pipeline.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/centre/mounting.h"
#include "pipescan/core/nav/level_acceleration.h"
#include "pipescan/core/sonar/ring_down.h"
#include "pipescan/io/session/station_table.h"

namespace pipescan::pipeline {
namespace {

// The table-driven and known-length sources need no ping; constant speed starts at the first ping.
io::Result<std::optional<core::StationSource>> stations_before_first_ping(const StationSpec& spec) {
  try {
    switch (spec.kind) {
      case core::StationSourceKind::ConstantSpeed:
        (void)core::StationSource::constant_speed(spec.speed_m_s, 0.0);  // validates the speed
        return std::optional<core::StationSource>();
      case core::StationSourceKind::KnownLength:
        return core::StationSource::known_length(spec.length_m, spec.entry_time_s, spec.exit_time_s);
      case core::StationSourceKind::Odometer: {
        auto t = io::read_station_table(spec.table, {"t_s", "time_s"},
                                        {"distance_m", "payout_m", "station_m", "y_m"});
        if (!t) return tl::unexpected(t.error());
        return core::StationSource::odometer(std::move(*t));
      }
      case core::StationSourceKind::Truth: {
        auto t = io::read_station_table(spec.table, {"time_s", "t_s"}, {"y_m", "station_m"});
        if (!t) return tl::unexpected(t.error());
        return core::StationSource::truth(std::move(*t));
      }
    }
  } catch (const std::invalid_argument& e) {
    return tl::unexpected(io::file_error(spec.table, "station", e.what()));
  }
  return tl::unexpected(io::IoError{{}, 0, std::nullopt, "station", "unknown station source"});
}

core::TrackNav track_nav(const io::timeline::NavAtTime& nav) {
  core::TrackNav t;
  t.depth_m = nav.depth_m;
  if (nav.attitude) t.roll_rad = nav.attitude->roll_rad;
  t.held = nav.depth_status == io::timeline::SampleStatus::Held ||
           nav.attitude_status == io::timeline::SampleStatus::Held;
  return t;
}

}  // namespace

io::Result<InspectionPipeline> InspectionPipeline::create(const InspectionOptions& options,
                                                          const TelemetryFacts& telemetry) {
  auto resolved = resolve(options, telemetry);
  if (!resolved) return tl::unexpected(resolved.error());
  std::optional<core::StationSource> stations;
  if (!options.track_only) {
    auto s = stations_before_first_ping(options.station);
    if (!s) return tl::unexpected(s.error());
    stations = std::move(*s);
  }
  try {
    return InspectionPipeline(options, std::move(*resolved), std::move(stations));
  } catch (const std::invalid_argument& e) {
    return tl::unexpected(io::IoError{{}, 0, std::nullopt, "options", e.what()});
  }
}

InspectionPipeline::InspectionPipeline(const InspectionOptions& o, ResolvedOptions r,
                                       std::optional<core::StationSource> table_stations)
    : radius_m_(o.radius_m),
      hidden_wall_warning_fraction_(o.hidden_wall_warning_fraction),
      track_range_(o.track_range),
      track_only_(o.track_only),
      station_spec_(o.station),
      resolved_(std::move(r)),
      extractor_(resolved_.ranges),
      tracker_(resolved_.tracker),
      smoother_(resolved_.centre_smoothing),
      builder_(resolved_.sections),
      fitter_(resolved_.fit),
      base_(resolved_.base),
      detector_(resolved_.defects),
      stations_(std::move(table_stations)) {}

PingOutput* InspectionPipeline::add(const io::timeline::TimelineEvent& e) {
  if (e.kind == io::timeline::EventKind::Ping1d) {
    tracker_.add_ping1d(e.t_s, e.ping1d->distance_m, e.ping1d->confidence_pct);
    return nullptr;
  }
  add_ping360(e);
  return &out_;
}

void InspectionPipeline::add_ping360(const io::timeline::TimelineEvent& e) {
  if (!first_ping_t_s_) first_ping_t_s_ = e.t_s;
  ++ping360_;
  nav_sources_.depth += e.nav.depth_m.has_value();
  nav_sources_.attitude += e.nav.attitude.has_value();
  nav_sources_.imu += e.nav.accel_mean_frd_m_s2.has_value() && e.nav.attitude.has_value();
  out_.t_s = e.t_s;
  out_.profile = &e.profile;
  out_.range = extractor_.process(e.profile);
  const std::size_t ring_down_end =
      core::ring_down_end_sample(e.profile.intensity, resolved_.ranges.first_return.ring_down_level);
  out_.wall_hidden = e.profile.sample_range_m(static_cast<double>(ring_down_end)) >= radius_m_;
  pings_wall_hidden_ += out_.wall_hidden;
  out_.nav = track_nav(e.nav);
  out_.track_range_m =
      track_range_ == TrackRange::Raw ? out_.range.detection.range_m : out_.range.filtered_range_m;
  out_.track = tracker_.add_ping360(e.t_s, e.profile.angle_rad, out_.track_range_m, out_.nav);

  const auto& mounting = resolved_.tracker.mounting.ping360;
  out_.beam_clock_rad = core::ping360_beam_clock_angle_rad(mounting, e.profile.angle_rad);
  out_.wall_body_m = out_.track_range_m
                         ? core::ping360_wall_point(mounting, e.profile.angle_rad, *out_.track_range_m)
                         : std::nullopt;
  const core::CentreEstimate& est = out_.track.output.estimate;
  out_.wall_pipe_m.reset();
  if (est.initialised && out_.wall_body_m)
    out_.wall_pipe_m =
        core::body_to_level(*out_.wall_body_m - est.centre_body_m, out_.nav.roll_rad.value_or(0.0));
  out_.sections.clear();
  out_.closed_defects.clear();
  if (!track_only_) add_to_sections(e);
}

void InspectionPipeline::add_to_sections(const io::timeline::TimelineEvent& e) {
  out_.station = stations_at_first_ping(e.t_s).at(e.t_s);
  const core::CentreEstimate& est = out_.track.output.estimate;
  core::SectionPing sp;
  sp.t_s = e.t_s;
  sp.station_m = out_.station.station_m;
  sp.beam_clock_body_rad = out_.beam_clock_rad;
  sp.wall_body_m = out_.wall_body_m;
  if (est.initialised) sp.centre_body_m = est.centre_body_m;
  sp.roll_rad = out_.nav.roll_rad.value_or(0.0);
  sp.depth_m = out_.nav.depth_m;
  if (e.nav.accel_mean_frd_m_s2 && e.nav.attitude) {
    const auto& f = *e.nav.accel_mean_frd_m_s2;
    sp.accel_level_m_s2 =
        core::level_acceleration({f[0], f[1], f[2]}, e.nav.attitude->roll_rad, e.nav.attitude->pitch_rad);
  }
  build_sections(smoother_.add(sp), out_.sections, out_.closed_defects);
}

void InspectionPipeline::build_sections(std::size_t ready, std::vector<SectionOutput>& sections,
                                        std::vector<core::Defect>& defects) {
  for (std::size_t k = 0; k < ready; ++k) {
    if (!builder_.add(smoother_.ready(k))) continue;
    SectionOutput& s = sections.emplace_back();
    s.fit = fitter_.fit(builder_.section(), base_.current());
    base_.add(s.fit);
    for (const auto& d : detector_.update(s.fit, &s.verdict)) defects.push_back(d);
    ++sections_closed_;
  }
}

const core::StationSource& InspectionPipeline::stations_at_first_ping(double t_s) {
  if (!stations_) stations_ = core::StationSource::constant_speed(station_spec_.speed_m_s, t_s);
  return *stations_;
}

std::string InspectionPipeline::station_description() const {
  if (!stations_) return {};
  const std::string table =
      station_spec_.table.empty() ? "" : " from " + station_spec_.table.filename().string();
  return stations_->description() + table +
         (station_spec_.note.empty() ? "" : " (" + station_spec_.note + ")");
}

PipelineTotals InspectionPipeline::finish() {
  PipelineTotals t;
  if (!track_only_) {
    build_sections(smoother_.finish(), t.sections, t.closed_defects);
    for (const auto& d : detector_.finish()) t.closed_defects.push_back(d);
  }
  t.ping360 = ping360_;
  t.nav_sources = nav_sources_;
  t.pings_wall_hidden = pings_wall_hidden_;
  t.sections_closed = sections_closed_;
  if (ping360_ > 0 && static_cast<double>(pings_wall_hidden_) >=
                          hidden_wall_warning_fraction_ * static_cast<double>(ping360_)) {
    t.warnings.push_back(hidden_wall_warning());
  }
  for (auto& line : tracker_.short_episodes()) t.warnings.push_back(std::move(line));
  t.base = base_.current();
  return t;
}

std::string InspectionPipeline::hidden_wall_warning() const {
  std::ostringstream w;
  w << "Ping360: in " << pings_wall_hidden_ << " of " << ping360_ << " pings ("
    << std::lround(100.0 * static_cast<double>(pings_wall_hidden_) / static_cast<double>(ping360_))
    << " %) the transducer's saturated ring-down (>= " << resolved_.ranges.first_return.ring_down_level
    << " counts) reaches the pipe radius (" << radius_m_
    << " m) or beyond: a wall nearer is hidden in it and no range there is the wall's (a high gain in "
       "a small pipe: record at a lower gain)";
  return w.str();
}

PipelineSnapshot InspectionPipeline::snapshot() const {
  PipelineSnapshot s;
  s.ranges = extractor_.state();
  s.tracker = tracker_.state();
  s.centres = smoother_.state();
  s.sections = builder_.state();
  s.base = base_.state();
  s.defects = detector_.state();
  s.first_ping_t_s = first_ping_t_s_;
  s.ping360 = ping360_;
  s.nav_sources = nav_sources_;
  s.pings_wall_hidden = pings_wall_hidden_;
  s.sections_closed = sections_closed_;
  return s;
}

void InspectionPipeline::restore(const PipelineSnapshot& s) {
  extractor_.restore(s.ranges);
  tracker_.restore(s.tracker);
  smoother_.restore(s.centres);
  builder_.restore(s.sections);
  base_.restore(s.base);
  detector_.restore(s.defects);
  first_ping_t_s_ = s.first_ping_t_s;
  ping360_ = s.ping360;
  nav_sources_ = s.nav_sources;
  pings_wall_hidden_ = s.pings_wall_hidden;
  sections_closed_ = s.sections_closed;
  if (station_spec_.kind == core::StationSourceKind::ConstantSpeed) {
    stations_.reset();
    if (first_ping_t_s_ && !track_only_) stations_at_first_ping(*first_ping_t_s_);
  }
}

}  // namespace pipescan::pipeline
