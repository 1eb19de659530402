#include "pipescan/core/centre/centre_tracker.h"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/centre/beam_covariance.h"
#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;

const CentreTrackerOptions& checked(const CentreTrackerOptions& options) {
  const auto errors = validate(options);
  detail::throw_if_invalid(errors);
  return options;
}

constexpr std::pair<TrackFlag, const char*> kFlagNames[] = {
    {TrackFlag::Uninitialised, "uninitialised"},
    {TrackFlag::Predicted, "predicted"},
    {TrackFlag::Stale, "stale"},
    {TrackFlag::Gap, "gap"},
    {TrackFlag::NoRange, "no_range"},
    {TrackFlag::NoTelemetry, "no_telemetry"},
    {TrackFlag::NavHeld, "nav_held"},
    {TrackFlag::Ping1dZeroConfidence, "ping1d_zero_confidence"},
    {TrackFlag::Ping1dStale, "ping1d_stale"},
    {TrackFlag::RadiusContradicted, "radius_contradicted"},
};

std::string at_time(double t_s) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "t = %.3f s: ", t_s);
  return buffer;
}

}  // namespace

CentreEstimatorOptions ours_tracking_options(double radius_m) {
  CentreEstimatorOptions o = ours_estimator_options(radius_m);
  // Measured on the simulator's logs (docs/centre-estimation.md, "Tracking on logs"): with a Ping1D
  // every ping adds two points, so 120 keeps about 1.5 sweeps of the Ping360; 6 s caps the window
  // without one (a linear drift does not hold much longer: the vehicle's sway has 4-20 s periods).
  o.circle_fit.window_points = 120;
  o.circle_fit.estimate_drift = true;
  o.circle_fit.max_age_s = 6.0;
  // Each Ping360 point also updates the filter on its own (point_update_sd_m): the filter, not the
  // fit's window, then sets how fast the centre may move, so its process noise drops to a sway of
  // about 1.7 cm/sqrt(s) (0.0003 m^2/s). Measured over the 11 evaluation logs: 0.0154 -> 0.0119 m
  // with a Ping1D, 0.0145 -> 0.0122 m without (docs/centre-estimation.md).
  o.point_update_sd_m = 0.02;
  o.filter.process_noise = 0.0003;
  // With the points in the filter, the robust fit only re-anchors it: refitting every 4, 6 or 8 pings
  // gives the same overall RMSE (0.0119 / 0.0119 / 0.0120 m), the deformed pipes 0.2 / 0.5 mm worse
  // at 6 / 8 (docs/centre-estimation.md). Every 6th: the sweep fit, the largest part of the
  // analysis, runs a third less often than at every 4th.
  o.fit_every_updates = 6;
  // The single points are fused against the window's own radius once it differs from the nominal
  // by over 2 %: 11 logs 0.0119 / 0.0122 -> 0.0114 / 0.0121 m (with / without the Ping1D), and with
  // the radius configured 8 % too large 0.0267 -> 0.0133 m (docs/centre-estimation.md).
  o.point_update_window_radius_fraction = 0.02;
  return o;
}

std::vector<std::string> validate(const CentreTrackerOptions& options) {
  std::vector<std::string> errors;
  for (const auto& e : validate(options.estimator)) errors.push_back("CentreTrackerOptions::estimator: " + e);
  for (const auto& e : validate(options.mounting)) errors.push_back("CentreTrackerOptions::mounting: " + e);
  if (!(std::isfinite(options.gap_s) && options.gap_s > 0.0))
    add_error(errors, "CentreTrackerOptions", "gap_s", options.gap_s, "must be > 0");
  if (!(std::isfinite(options.ping1d_max_age_s) && options.ping1d_max_age_s > 0.0))
    add_error(errors, "CentreTrackerOptions", "ping1d_max_age_s", options.ping1d_max_age_s, "must be > 0");
  if (options.ping1d_min_confidence_pct < 0 || options.ping1d_min_confidence_pct > 100)
    add_error(errors, "CentreTrackerOptions", "ping1d_min_confidence_pct", options.ping1d_min_confidence_pct,
              "must be in [0, 100]");
  if (!(options.radius_tolerance_fraction > 0.0 && options.radius_tolerance_fraction < 1.0))
    add_error(errors, "CentreTrackerOptions", "radius_tolerance_fraction", options.radius_tolerance_fraction,
              "must be in (0, 1)");
  if (!(std::isfinite(options.stale_after_s) && options.stale_after_s > 0.0))
    add_error(errors, "CentreTrackerOptions", "stale_after_s", options.stale_after_s, "must be > 0");
  if (!(std::isfinite(options.episode_min_s) && options.episode_min_s >= 0.0))
    add_error(errors, "CentreTrackerOptions", "episode_min_s", options.episode_min_s, "must be >= 0");
  return errors;
}

std::string to_string(std::uint32_t flags) {
  std::string out;
  for (const auto& [flag, name] : kFlagNames) {
    if ((flags & bit(flag)) == 0) continue;
    if (!out.empty()) out += '|';
    out += name;
  }
  return out;
}

CentreTracker::CentreTracker(const CentreTrackerOptions& options)
    : options_(checked(options)), estimator_([&] {
        CentreEstimatorOptions e = options.estimator;
        if (e.method == CentreMethod::SweepCircleFit)
          e.radius_check_fraction = options.radius_tolerance_fraction;
        return e;
      }()) {}

CentreTrackerState CentreTracker::state() const {
  return {estimator_.state(), last_ping_t_s_, last_fused_t_s_, ping1d_,     good_ping1d_,
          last_depth_m_,      first_depth_m_, last_roll_rad_,  last_flags_, episodes_};
}

void CentreTracker::restore(const CentreTrackerState& s) {
  estimator_.restore(s.estimator);
  last_ping_t_s_ = s.last_ping_t_s;
  last_fused_t_s_ = s.last_fused_t_s;
  ping1d_ = s.ping1d;
  good_ping1d_ = s.good_ping1d;
  last_depth_m_ = s.last_depth_m;
  first_depth_m_ = s.first_depth_m;
  last_roll_rad_ = s.last_roll_rad;
  last_flags_ = s.last_flags;
  episodes_ = s.episodes;
}

void CentreTracker::reset() {
  estimator_.reset();
  last_ping_t_s_.reset();
  last_fused_t_s_.reset();
  ping1d_.reset();
  good_ping1d_.reset();
  last_depth_m_.reset();
  first_depth_m_.reset();
  last_roll_rad_ = 0.0;
  last_flags_ = 0;
  episodes_ = {};
}

void CentreTracker::add_ping1d(double t_s, double distance_m, int confidence_pct) {
  if (!std::isfinite(t_s) || !std::isfinite(distance_m)) return;
  ping1d_ = Ping1d{t_s, distance_m, confidence_pct, false};
  if (confidence_pct >= options_.ping1d_min_confidence_pct && confidence_pct > 0 && distance_m > 0.0)
    good_ping1d_ = ping1d_;
}

void CentreTracker::warn(std::vector<std::string>& warnings, double t_s, std::string_view text,
                         std::string_view more) const {
  if (!options_.text_warnings) return;
  std::string line = at_time(t_s);
  line.append(text).append(more);
  warnings.push_back(std::move(line));
}

void CentreTracker::episode(std::uint32_t flags, TrackFlag flag, double t_s, const char* start,
                            const char* end, std::vector<std::string>& warnings) {
  const bool now = (flags & bit(flag)) != 0;
  const bool before = (last_flags_ & bit(flag)) != 0;
  if (now && !before) warn(warnings, t_s, start);
  if (!now && before && end != nullptr) warn(warnings, t_s, end);
}

namespace {

struct EpisodeText {
  const char* start;
  const char* end;
};
// Indexed by CentreTracker's EpisodeKind.
constexpr std::array<EpisodeText, 3> kEpisodeTexts = {{
    {"depth or attitude missing: no motion compensation", "telemetry back"},
    {"Ping1D confidence below the minimum: its last good reading used while recent",
     "Ping1D confidence back"},
    {"no recent Ping1D reading: Ping1D not used", "Ping1D readings back"},
}};

}  // namespace

void CentreTracker::sensor_episode(EpisodeKind kind, bool now, double t_s,
                                   std::vector<std::string>& warnings) {
  Episode& e = episodes_[kind];
  const EpisodeText& text = kEpisodeTexts[kind];
  char buffer[64];
  if (now) {
    if (!e.start_s) e.start_s = t_s;
    e.last_t_s = t_s;
    if (!e.warned && t_s - *e.start_s >= options_.episode_min_s) {
      e.warned = true;
      warn(warnings, *e.start_s, text.start);
    }
    return;
  }
  if (!e.start_s) return;
  const double lasted_s = t_s - *e.start_s;
  if (e.warned) {
    std::snprintf(buffer, sizeof buffer, " after %.1f s", lasted_s);
    warn(warnings, t_s, text.end, buffer);
  } else {
    ++e.short_count;
    e.short_total_s += lasted_s;
  }
  e.start_s.reset();
  e.warned = false;
}

std::vector<std::string> CentreTracker::short_episodes() const {
  std::vector<std::string> lines;
  for (int k = 0; k < kEpisodeKinds; ++k) {
    const Episode& e = episodes_[static_cast<std::size_t>(k)];
    std::size_t count = e.short_count;
    double total_s = e.short_total_s;
    if (e.start_s && !e.warned) {  // still running at the end, and short
      ++count;
      total_s += e.last_t_s - *e.start_s;
    }
    if (count == 0) continue;
    char buffer[128];
    std::snprintf(buffer, sizeof buffer,
                  ": %zu episodes shorter than %.1f s (%.1f s in all), not listed one by one", count,
                  options_.episode_min_s, total_s);
    lines.push_back(std::string(kEpisodeTexts[static_cast<std::size_t>(k)].start) + buffer);
  }
  return lines;
}

TrackRow CentreTracker::add_ping360(double t_s, double head_angle_rad, const std::optional<double>& range_m,
                                    const TrackNav& nav) {
  TrackRow row;
  row.t_s = t_s;
  std::uint32_t flags = 0;
  double dt_s = 0.0;
  if (last_ping_t_s_) {
    dt_s = std::max(0.0, t_s - *last_ping_t_s_);
    if (dt_s > options_.gap_s) {
      flags |= bit(TrackFlag::Gap);
      estimator_.forget_points();
      char buffer[96];
      std::snprintf(buffer, sizeof buffer, "no Ping360 ping for %.2f s: fit restarted, last centre held",
                    dt_s);
      warn(row.warnings, t_s, buffer);
    }
  }
  last_ping_t_s_ = t_s;

  // Pose: depth and roll from telemetry; a drop-out holds the last values so the pose never jumps.
  if (nav.depth_m) {
    last_depth_m_ = nav.depth_m;
    if (!first_depth_m_) first_depth_m_ = nav.depth_m;
  }
  if (nav.roll_rad) last_roll_rad_ = *nav.roll_rad;
  if (!nav.depth_m || !nav.roll_rad) flags |= bit(TrackFlag::NoTelemetry);
  if (nav.held) flags |= bit(TrackFlag::NavHeld);
  SectionPose pose;
  pose.position_m = Eigen::Vector2d(0.0, last_depth_m_ ? *first_depth_m_ - *last_depth_m_ : 0.0);
  pose.roll_rad = last_roll_rad_;

  CentreEstimatorInput input;
  input.pose = pose;
  if (range_m) {
    input.sweep_wall_body_m = ping360_wall_point(options_.mounting.ping360, head_angle_rad, *range_m);
  } else {
    flags |= bit(TrackFlag::NoRange);
  }
  if (ping1d_) {
    if (ping1d_->confidence_pct < options_.ping1d_min_confidence_pct || ping1d_->confidence_pct == 0)
      flags |= bit(TrackFlag::Ping1dZeroConfidence);
    if (good_ping1d_ && t_s - good_ping1d_->t_s <= options_.ping1d_max_age_s) {
      input.down_wall_body_m = ping1d_wall_point(options_.mounting.ping1d, good_ping1d_->distance_m);
      input.down_is_new = !good_ping1d_->used;
      good_ping1d_->used = true;
    } else {
      flags |= bit(TrackFlag::Ping1dStale);  // readings come, but none usable within ping1d_max_age_s
    }
  }

  row.output = estimator_.update(input, dt_s);
  const CentreEstimate& e = row.output.estimate;
  // A skipped refit (fit_every_updates) is the schedule, not a missing measurement.
  const bool fused = e.update == CentreUpdate::Fused || e.update == CentreUpdate::Initialised ||
                     e.update == CentreUpdate::Reacquired || row.output.fit_skipped;
  if (fused) last_fused_t_s_ = t_s;
  if (!e.initialised) flags |= bit(TrackFlag::Uninitialised);
  if (e.initialised && !fused) flags |= bit(TrackFlag::Predicted);
  if (e.initialised && (!last_fused_t_s_ || t_s - *last_fused_t_s_ > options_.stale_after_s))
    flags |= bit(TrackFlag::Stale);
  if (row.output.radius_contradicted) flags |= bit(TrackFlag::RadiusContradicted);
  row.weights = Eigen::Vector2d(confidence_weight(row.output.control_variance_m2.x()),
                                confidence_weight(row.output.control_variance_m2.y()));

  sensor_episode(kNoTelemetry, (flags & bit(TrackFlag::NoTelemetry)) != 0, t_s, row.warnings);
  sensor_episode(kPing1dLowConfidence, (flags & bit(TrackFlag::Ping1dZeroConfidence)) != 0, t_s,
                 row.warnings);
  sensor_episode(kPing1dStale, (flags & bit(TrackFlag::Ping1dStale)) != 0, t_s, row.warnings);
  if ((flags & bit(TrackFlag::RadiusContradicted)) && !(last_flags_ & bit(TrackFlag::RadiusContradicted))) {
    char buffer[160];
    std::snprintf(
        buffer, sizeof buffer,
        "the wall points contradict the radius (median distance %.3f m, radius %.3f m): last centre "
        "held",
        row.output.circle_fit.median_distance_m, options_.estimator.two_point.radius_m);
    warn(row.warnings, t_s, buffer);
  }
  if (!(flags & bit(TrackFlag::RadiusContradicted)) && (last_flags_ & bit(TrackFlag::RadiusContradicted)))
    warn(row.warnings, t_s, "the wall points fit the radius again");
  episode(flags, TrackFlag::Stale, t_s, "no centre measurement for a while: estimate held, variance growing",
          "tracking again", row.warnings);
  row.flags = flags;
  last_flags_ = flags;
  return row;
}

}  // namespace pipescan::core
