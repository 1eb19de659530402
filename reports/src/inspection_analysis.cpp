#include "pipescan/reports/inspection_analysis.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <numbers>
#include <sstream>

#include "pipescan/core/centre/mounting.h"
#include "pipescan/core/centre/sweep_circle_fit.h"
#include "pipescan/core/sonar/ring_down.h"
#include "pipescan/io/config/track_options_file.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::reports {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// (t, distance) rows of a CSV with a header naming one of time_columns and one of distance_columns.
io::Result<std::vector<core::DistanceSample>> read_distance_table(
    const std::filesystem::path& file, std::initializer_list<const char*> time_columns,
    std::initializer_list<const char*> distance_columns) {
  std::ifstream in(file);
  if (!in) return tl::unexpected(io::IoError{file, 0, std::nullopt, "station table", "cannot open the file"});
  std::string line;
  std::optional<std::size_t> t_col, d_col;
  std::vector<core::DistanceSample> rows;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    if (!t_col) {
      for (std::size_t i = 0; i < cells.size(); ++i) {
        for (const char* n : time_columns)
          if (cells[i] == n) t_col = i;
        for (const char* n : distance_columns)
          if (cells[i] == n) d_col = i;
      }
      if (!t_col || !d_col) {
        return tl::unexpected(
            io::IoError{file, line_no, std::nullopt, "station table header",
                        "needs a time column (t_s or time_s) and a distance column (distance_m or y_m)"});
      }
      continue;
    }
    if (*t_col >= cells.size() || *d_col >= cells.size()) continue;
    char* end = nullptr;
    const double t = std::strtod(cells[*t_col].c_str(), &end);
    const double d = std::strtod(cells[*d_col].c_str(), &end);
    if (!rows.empty() && t <= rows.back().t_s) continue;  // repeated times: keep the first
    rows.push_back({t, d});
  }
  return rows;
}

io::Result<core::StationSource> make_station_source(const StationSpec& spec, double first_ping_t_s) {
  try {
    switch (spec.kind) {
      case core::StationSourceKind::ConstantSpeed:
        return core::StationSource::constant_speed(spec.speed_m_s, first_ping_t_s);
      case core::StationSourceKind::KnownLength:
        return core::StationSource::known_length(spec.length_m, spec.entry_time_s, spec.exit_time_s);
      case core::StationSourceKind::Odometer: {
        auto t = read_distance_table(spec.table, {"t_s", "time_s"}, {"distance_m", "payout_m"});
        if (!t) return tl::unexpected(t.error());
        return core::StationSource::odometer(std::move(*t));
      }
      case core::StationSourceKind::Truth: {
        auto t = read_distance_table(spec.table, {"time_s", "t_s"}, {"y_m", "station_m"});
        if (!t) return tl::unexpected(t.error());
        return core::StationSource::truth(std::move(*t));
      }
    }
  } catch (const std::invalid_argument& e) {
    return tl::unexpected(io::IoError{spec.table, 0, std::nullopt, "station", e.what()});
  }
  return tl::unexpected(io::IoError{{}, 0, std::nullopt, "station", "unknown station source"});
}

// Keeps a few whole sweeps' raw profiles, spread along the traversal: the first complete turn, then
// one every `every` turns, at most `max` in all (later ones replace every other one kept).
class SweepKeeper {
 public:
  SweepKeeper(std::size_t max) : max_(max) {}
  void add(const core::SonarProfile& p, double beam_width_rad, const std::optional<double>& range_m,
           double station_m, const Eigen::Vector2d& centre) {
    const double a = p.angle_rad;
    if (last_angle_) {
      double step = std::remainder(a - *last_angle_, kTwoPi);
      turned_ += std::abs(step);
    }
    last_angle_ = a;
    if (current_.profiles.empty()) {
      current_.t_start_s = p.t_s;
      current_.station_m = station_m;
    }
    // Only the sweeps that will be kept (every every_-th turn) copy their profiles.
    if (turns_ % every_ == 0) {
      SweepSnapshot::Profile q;
      q.angle_rad = static_cast<float>(a);
      q.width_rad = static_cast<float>(beam_width_rad);
      q.range_step_m = static_cast<float>(p.range_step_m());
      q.range_m = range_m ? static_cast<float>(*range_m) : NAN;
      q.intensity.assign(p.intensity.begin(), p.intensity.end());
      current_.profiles.push_back(std::move(q));
    }
    current_.t_end_s = p.t_s;
    current_.centre_body_m = centre;
    if (turned_ + 1e-9 >= kTwoPi) {
      ++turns_;
      if ((turns_ - 1) % every_ == 0) {
        kept_.push_back(std::move(current_));
        if (kept_.size() > max_) {  // thin: keep every other one, double the spacing
          std::vector<SweepSnapshot> thinned;
          for (std::size_t k = 0; k < kept_.size(); k += 2) thinned.push_back(std::move(kept_[k]));
          kept_ = std::move(thinned);
          every_ *= 2;
        }
      }
      current_ = {};
      turned_ = 0.0;
    }
  }
  std::vector<SweepSnapshot> take() { return std::move(kept_); }

 private:
  std::size_t max_;
  std::size_t every_ = 1, turns_ = 0;
  double turned_ = 0.0;
  std::optional<double> last_angle_;
  SweepSnapshot current_;
  std::vector<SweepSnapshot> kept_;
};

constexpr std::size_t kMaxListedWarnings = 200;  // see add_warning in analyse_inspection

// Max-pooled intensity grid over time and range for the waterfall figure.
void add_to_waterfall(Waterfall& w, const core::SonarProfile& p) {
  const double span = w.t1_s - w.t0_s;
  if (span <= 0 || p.intensity.empty()) return;
  const int col = std::clamp(static_cast<int>((p.t_s - w.t0_s) / span * Waterfall::kTimeBins), 0,
                             Waterfall::kTimeBins - 1);
  const double step = p.range_step_m();
  const double rows_per_sample = step / w.max_range_m * Waterfall::kRangeBins;
  for (std::size_t i = 0; i < p.intensity.size(); ++i) {
    const int row = static_cast<int>(rows_per_sample * static_cast<double>(i));
    if (row >= Waterfall::kRangeBins) break;
    float& cell =
        w.cells[static_cast<std::size_t>(row) * Waterfall::kTimeBins + static_cast<std::size_t>(col)];
    const float v = p.intensity[i];
    if (!(cell >= v)) cell = v;
  }
}

}  // namespace

void apply_session(const io::Session& session, InspectionOptions& o, bool radius_given) {
  o.timeline.logs.clear();
  if (session.ping360) o.timeline.logs.push_back(*session.ping360);
  if (session.ping1d) o.timeline.logs.push_back(*session.ping1d);
  if (session.telemetry && !o.timeline.telemetry) o.timeline.telemetry = *session.telemetry;
  if (!radius_given && session.metadata.nominal_diameter_m)
    o.radius_m = *session.metadata.nominal_diameter_m / 2.0;
  if (session.metadata.speed_of_sound_m_s)
    o.timeline.speed_of_sound_m_s = *session.metadata.speed_of_sound_m_s;
}

io::Result<InspectionResult> analyse_inspection(const io::Session& session, InspectionOptions o,
                                                const std::function<void(double)>& progress) {
  InspectionResult result;
  result.session = session;
  result.radius_m = o.radius_m;
  result.speed_of_sound_m_s = o.timeline.speed_of_sound_m_s;
  result.estimator = o.estimator;
  result.detector = std::string(core::to_string(o.ranges.detector));

  auto setup = set_up_timeline(o.timeline);
  if (!setup) return tl::unexpected(setup.error());
  for (const auto& n : setup->notes) result.warnings.push_back(n);
  const double r = o.radius_m;
  o.tracker.estimator =
      o.estimator == "paper" ? core::paper_estimator_options(r) : core::ours_tracking_options(r);
  // Depth in the pose leaves only the pipe's own slope as vertical drift (as `track` does).
  if (setup->telemetry) o.tracker.estimator.circle_fit.vertical_drift_prior_sd_m_s = 0.01;
  if (o.config) {
    const auto errors = io::read_track_estimator_options(*o.config, o.tracker.estimator);
    if (!errors.empty())
      return tl::unexpected(io::IoError{o.config->file(), 0, std::nullopt, "config", errors.front()});
  }
  const double diameter = 2.0 * r;
  o.fit.nominal_diameter_m = diameter;
  o.base.nominal_diameter_m = diameter;
  o.base.bins = o.fit.bins;
  result.section_bins = o.fit.bins;
  result.section_profiles = SectionProfiles(o.fit.bins);

  io::timeline::TimelineOptions timeline_options;
  timeline_options.speed_of_sound_m_s = o.timeline.speed_of_sound_m_s;
  timeline_options.telemetry_units = o.timeline.telemetry_units;
  timeline_options.nav = o.timeline.nav;
  auto timeline = io::timeline::Timeline::open(setup->sonar, setup->telemetry, timeline_options);
  if (!timeline) return tl::unexpected(timeline.error());

  // The waterfall's grid (and the progress fraction) need the time span and the range before the
  // pass: a quick first look.
  if (o.figure_data || progress) {
    std::optional<double> first, last;
    double max_range = 0.0;
    auto reader = io::pingviewer::LogReader::open(setup->sonar.front().file);
    if (reader) {
      while (auto item = (*reader)->next()) {
        if (!*item) continue;
        if (const auto* m = std::get_if<io::ping::Ping360DeviceData>(&(*item)->message)) {
          if (!first) first = (*item)->t_s;
          last = (*item)->t_s;
          max_range = std::max(max_range, m->number_of_samples * m->sample_period * 25e-9 *
                                              timeline_options.speed_of_sound_m_s / 2);
        }
      }
    }
    const double offset = setup->sonar.front().offset_s;
    result.waterfall.t0_s = first.value_or(0.0) + offset;
    result.waterfall.t1_s = std::max(last.value_or(1.0) + offset, result.waterfall.t0_s + 1e-3);
    // The wall of a pipe of this radius is at most a diameter away: show a little beyond it.
    result.waterfall.max_range_m = std::clamp(max_range, 0.1, std::max(0.1, 2.5 * diameter));
  }

  core::RangeExtractor extractor(o.ranges);
  core::CentreTracker tracker(o.tracker);
  core::SectionBuilder builder(o.sections);
  core::SectionFitter fitter(o.fit);
  core::BaseDiameterTracker base(o.base);
  core::DefectDetector detector(o.defects);
  SweepKeeper sweeps(o.max_sweeps_kept);
  std::optional<core::StationSource> stations;
  std::optional<double> last_angle;
  const double duration = std::max(result.waterfall.t1_s - result.waterfall.t0_s, 1e-3);
  std::size_t events = 0;
  std::size_t pings_wall_hidden = 0;  // Ping360 pings whose ring-down reaches the radius

  // Parse problems and tracker episodes, in time order; a long log with a flickering sensor could
  // give thousands: the first kMaxListedWarnings are kept, the rest counted in a last line.
  std::size_t unlisted_warnings = 0;
  auto add_warning = [&](std::string w) {
    if (result.warnings.size() < kMaxListedWarnings)
      result.warnings.push_back(std::move(w));
    else
      ++unlisted_warnings;
  };
  auto add_defects = [&](std::span<const core::Defect> closed) {
    for (const auto& d : closed) result.defects.push_back(d);
  };

  while (auto item = (*timeline)->next()) {
    if (!*item) {
      result.parse_problems++;
      add_warning(io::to_string(item->error()));
      continue;
    }
    const io::timeline::TimelineEvent& e = **item;
    if (e.kind == io::timeline::EventKind::Ping1d) {
      tracker.add_ping1d(e.t_s, e.ping1d->distance_m, e.ping1d->confidence_pct);
      continue;
    }
    if (progress && (++events % 256) == 0)
      progress(std::clamp((e.t_s - result.waterfall.t0_s) / duration, 0.0, 1.0));
    if (!stations) {
      auto s = make_station_source(o.station, e.t_s);
      if (!s) return tl::unexpected(s.error());
      stations = std::move(*s);
      result.station_source = stations->description();
    }
    const core::RangeEstimate range = extractor.process(e.profile);
    const std::size_t ring_down_end =
        core::ring_down_end_sample(e.profile.intensity, o.ranges.first_return.ring_down_level);
    if (e.profile.sample_range_m(static_cast<double>(ring_down_end)) >= o.radius_m) ++pings_wall_hidden;
    core::TrackNav nav;
    nav.depth_m = e.nav.depth_m;
    if (e.nav.attitude) nav.roll_rad = e.nav.attitude->roll_rad;
    nav.held = e.nav.depth_status == io::timeline::SampleStatus::Held ||
               e.nav.attitude_status == io::timeline::SampleStatus::Held;
    const core::TrackRow row = tracker.add_ping360(e.t_s, e.profile.angle_rad, range.filtered_range_m, nav);
    for (const auto& w : row.warnings) add_warning(w);
    const core::Station station = stations->at(e.t_s);
    const core::CentreEstimate& est = row.output.estimate;
    const double beam_clock =
        core::ping360_beam_clock_angle_rad(o.tracker.mounting.ping360, e.profile.angle_rad);
    const auto wall = range.filtered_range_m
                          ? core::ping360_wall_point(o.tracker.mounting.ping360, e.profile.angle_rad,
                                                     *range.filtered_range_m)
                          : std::nullopt;
    const double roll = nav.roll_rad.value_or(0.0);

    PingRecord rec;
    rec.t_s = e.t_s;
    rec.angle_rad = static_cast<float>(e.profile.angle_rad);
    rec.beam_clock_rad = static_cast<float>(beam_clock);
    if (range.filtered_range_m) rec.range_m = static_cast<float>(*range.filtered_range_m);
    rec.confidence = static_cast<float>(range.detection.confidence);
    if (range.detection.bin) {
      const auto bin = static_cast<std::size_t>(
          std::clamp(*range.detection.bin, 0.0, static_cast<double>(e.profile.intensity.size() - 1)));
      rec.intensity = e.profile.intensity.empty() ? 0.0f : e.profile.intensity[bin];
    }
    rec.station_m = static_cast<float>(station.station_m);
    rec.roll_rad = static_cast<float>(roll);
    rec.track_flags = row.flags;
    rec.w_x = static_cast<float>(row.weights.x());
    rec.w_z = static_cast<float>(row.weights.y());
    std::optional<Eigen::Vector2d> centre;
    if (est.initialised) {
      centre = est.centre_body_m;
      rec.e_x_m = static_cast<float>(est.centre_body_m.x());
      rec.e_z_m = static_cast<float>(est.centre_body_m.y());
      rec.var_x_m2 = static_cast<float>(est.covariance_m2(0, 0));
      rec.var_z_m2 = static_cast<float>(est.covariance_m2(1, 1));
      if (wall) {
        const Eigen::Vector2d level = core::body_to_level(*wall - *centre, roll);
        rec.pipe_x_m = static_cast<float>(level.x());
        rec.pipe_z_m = static_cast<float>(level.y());
      }
    }
    result.pings.push_back(rec);
    if (o.figure_data) {
      add_to_waterfall(result.waterfall, e.profile);
      const double step =
          last_angle ? std::abs(std::remainder(e.profile.angle_rad - *last_angle, kTwoPi)) : 0.0;
      last_angle = e.profile.angle_rad;
      sweeps.add(e.profile, step > 0 ? step : kTwoPi / 400.0, range.filtered_range_m, station.station_m,
                 centre.value_or(Eigen::Vector2d::Zero()));
    }

    core::SectionPing sp;
    sp.t_s = e.t_s;
    sp.station_m = station.station_m;
    sp.beam_clock_body_rad = beam_clock;
    sp.wall_body_m = wall;
    sp.centre_body_m = centre;
    sp.roll_rad = roll;
    if (builder.add(sp)) {
      SectionRecord s;
      s.fit = fitter.fit(builder.section(), base.current());
      base.add(s.fit);
      add_defects(detector.update(s.fit, &s.verdict));
      result.section_profiles.take(s.fit);  // to the spool: only the summary stays in memory
      result.sections.push_back(std::move(s));
    }
  }
  add_defects(detector.finish());
  const std::size_t ping360_pings = result.pings.size();  // one record per Ping360 ping
  if (ping360_pings > 0 && static_cast<double>(pings_wall_hidden) >=
                               o.hidden_wall_warning_fraction * static_cast<double>(ping360_pings)) {
    std::ostringstream w;
    w << "Ping360: in " << pings_wall_hidden << " of " << ping360_pings << " pings ("
      << std::lround(100.0 * static_cast<double>(pings_wall_hidden) / static_cast<double>(ping360_pings))
      << " %) the transducer's saturated ring-down (>= " << o.ranges.first_return.ring_down_level
      << " counts) reaches the pipe radius (" << o.radius_m
      << " m) or beyond: a wall nearer is hidden in it and no range there is the wall's (a high gain in "
         "a small pipe: record at a lower gain)";
    result.warnings.push_back(w.str());
  }
  for (auto& line : tracker.short_episodes()) result.warnings.push_back(std::move(line));
  if (unlisted_warnings > 0)
    result.warnings.push_back(std::to_string(unlisted_warnings) + " further warnings not listed (the first " +
                              std::to_string(kMaxListedWarnings) + " are)");
  result.base = base.current();
  result.sweeps = sweeps.take();
  for (auto& sweep : result.sweeps) {
    // The section whose window ends nearest the sweep's end shows its fitted shape on the fan.
    double best = INFINITY;
    for (std::size_t k = 0; k < result.sections.size(); ++k) {
      const double d = std::abs(result.sections[k].fit.t_end_s - sweep.t_end_s);
      if (d < best && result.sections[k].fit.fitted) {
        best = d;
        sweep.section = k;
      }
    }
  }
  if (progress) progress(1.0);
  return result;
}

}  // namespace pipescan::reports
