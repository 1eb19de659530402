#include "pipescan/core/inspect/section_builder.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/centre/sweep_circle_fit.h"  // body_to_level
#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;
constexpr double kTwoPi = 2.0 * std::numbers::pi;

double wrap_pi(double a) {
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}
}  // namespace

std::string_view to_string(SectionFlag flag) {
  switch (flag) {
    case SectionFlag::TooFewPoints:
      return "too_few_points";
    case SectionFlag::CoverageGap:
      return "coverage_gap";
    case SectionFlag::CentreTrackGap:
      return "centre_track_gap";
    case SectionFlag::TimeGap:
      return "time_gap";
    case SectionFlag::RadiusMismatch:
      return "radius_far_from_points";
    case SectionFlag::FitFailed:
      return "fit_failed";
    case SectionFlag::TooManyOutliers:
      return "too_many_outliers";
    case SectionFlag::HighResidual:
      return "residual_too_high";
  }
  return "unknown";
}

std::string reasons_string(SectionFlags flags) {
  if (flags == 0) return "ok";
  std::string out;
  for (std::uint32_t bit = 1; bit != 0 && bit <= flags; bit <<= 1) {
    if (!(flags & bit)) continue;
    if (!out.empty()) out += ';';
    out += to_string(static_cast<SectionFlag>(bit));
  }
  return out;
}

std::vector<std::string> validate(const SectionBuilderOptions& o) {
  std::vector<std::string> e;
  if (!(o.window_rad > 0.0 && o.window_rad <= 2.0 * kTwoPi))
    add_error(e, "SectionBuilderOptions", "window_rad", o.window_rad, "must be in (0, 4 pi]");
  if (!(o.stride_rad > 0.0 && o.stride_rad <= o.window_rad))
    add_error(e, "SectionBuilderOptions", "stride_rad", o.stride_rad, "must be in (0, window_rad]");
  if (!(o.min_points >= 6 && o.min_points <= SectionBuilderOptions::kMaxPings))
    add_error(e, "SectionBuilderOptions", "min_points", o.min_points, "must be in [6, kMaxPings]");
  if (!(o.min_point_fraction >= 0.0 && o.min_point_fraction <= 1.0))
    add_error(e, "SectionBuilderOptions", "min_point_fraction", o.min_point_fraction, "must be in [0, 1]");
  if (!(o.max_gap_rad > 0.0 && o.max_gap_rad <= kTwoPi))
    add_error(e, "SectionBuilderOptions", "max_gap_rad", o.max_gap_rad, "must be in (0, 2 pi]");
  if (!(o.max_gap_steps >= 1.0 && o.max_gap_steps <= 1e3))
    add_error(e, "SectionBuilderOptions", "max_gap_steps", o.max_gap_steps, "must be in [1, 1000]");
  if (!(o.max_centre_gap_fraction >= 0.0 && o.max_centre_gap_fraction <= 1.0))
    add_error(e, "SectionBuilderOptions", "max_centre_gap_fraction", o.max_centre_gap_fraction,
              "must be in [0, 1]");
  if (!(o.max_ping_gap_s > 0.0))
    add_error(e, "SectionBuilderOptions", "max_ping_gap_s", o.max_ping_gap_s, "must be > 0");
  return e;
}

double max_angular_gap_rad(const SectionPoint* points, std::size_t count, const Eigen::Vector2d& centre_m,
                           AngleOrder* scratch) {
  return max_angular_gap_rad(
      count, [&](std::size_t i) { return Eigen::Vector2d(points[i].pipe_m - centre_m); }, scratch);
}

SectionBuilder::SectionBuilder(const SectionBuilderOptions& options) : options_(options) {
  const auto errors = validate(options_);
  detail::throw_if_invalid(errors);
}

void SectionBuilder::reset() {
  state_.head = state_.count = 0;
  state_.cumulative_rad = state_.last_emit_rad = 0.0;
  state_.last_clock_rad.reset();
  state_.emitted_any = false;
  state_.next_index = 0;
  section_ = Section{};
}

bool SectionBuilder::add(const SectionPing& ping) {
  constexpr std::size_t kCap = SectionBuilderOptions::kMaxPings;
  double step = 0.0;
  if (state_.last_clock_rad) step = std::abs(wrap_pi(ping.beam_clock_body_rad - *state_.last_clock_rad));
  state_.last_clock_rad = ping.beam_clock_body_rad;
  state_.cumulative_rad += step;
  state_.ring[state_.head] = ping;
  state_.rotation[state_.head] = state_.cumulative_rad;
  state_.head = (state_.head + 1) % kCap;
  state_.count = std::min(state_.count + 1, kCap);
  // Drop pings that fell out of the window (rotation since them >= window).
  while (state_.count > 1) {
    const std::size_t oldest = (state_.head + kCap - state_.count) % kCap;
    if (state_.cumulative_rad - state_.rotation[oldest] < options_.window_rad - 1e-9) break;
    --state_.count;
  }
  const bool full = state_.cumulative_rad + step >= options_.window_rad - 1e-9 || state_.count == kCap;
  if (!full) return false;
  if (state_.emitted_any && state_.cumulative_rad - state_.last_emit_rad < options_.stride_rad - 1e-9)
    return false;
  state_.emitted_any = true;
  state_.last_emit_rad = state_.cumulative_rad;
  build();
  return true;
}

void SectionBuilder::build() {
  constexpr std::size_t kCap = SectionBuilderOptions::kMaxPings;
  Section& s = section_;
  s.index = state_.next_index++;
  s.pings = state_.count;
  s.pings_without_range = s.pings_without_centre = 0;
  s.point_count = 0;
  s.flags = 0;
  double station_sum = 0.0, ping_station_sum = 0.0;
  s.station_start_m = std::numeric_limits<double>::infinity();
  s.station_end_m = -std::numeric_limits<double>::infinity();
  std::optional<double> previous_t;
  for (std::size_t k = 0; k < state_.count; ++k) {
    const SectionPing& p = state_.ring[(state_.head + kCap - state_.count + k) % kCap];
    if (k == 0) s.t_start_s = p.t_s;
    s.t_end_s = p.t_s;
    if (previous_t && p.t_s - *previous_t > options_.max_ping_gap_s)
      s.flags |= static_cast<SectionFlags>(SectionFlag::TimeGap);
    previous_t = p.t_s;
    s.station_start_m = std::min(s.station_start_m, p.station_m);
    s.station_end_m = std::max(s.station_end_m, p.station_m);
    ping_station_sum += p.station_m;
    if (!p.centre_body_m) ++s.pings_without_centre;
    if (!p.wall_body_m) {
      ++s.pings_without_range;
      continue;
    }
    if (!p.centre_body_m) continue;
    if (!p.wall_body_m->allFinite() || !p.centre_body_m->allFinite() || !std::isfinite(p.roll_rad)) {
      ++s.pings_without_range;
      continue;
    }
    SectionPoint& q = s.points[s.point_count++];
    q.pipe_m = body_to_level(*p.wall_body_m - *p.centre_body_m, p.roll_rad);
    q.centre_cov_m2 = p.centre_cov_level_m2;
    q.station_m = p.station_m;
    q.t_s = p.t_s;
    station_sum += p.station_m;
  }
  s.station_m = s.point_count > 0
                    ? station_sum / static_cast<double>(s.point_count)
                    : ping_station_sum / static_cast<double>(std::max<std::size_t>(state_.count, 1));
  const double min_points = std::max(static_cast<double>(options_.min_points),
                                     options_.min_point_fraction * static_cast<double>(s.pings));
  if (static_cast<double>(s.point_count) < min_points)
    s.flags |= static_cast<SectionFlags>(SectionFlag::TooFewPoints);
  if (static_cast<double>(s.pings_without_centre) >
      options_.max_centre_gap_fraction * static_cast<double>(s.pings))
    s.flags |= static_cast<SectionFlags>(SectionFlag::CentreTrackGap);
  s.max_gap_rad =
      max_angular_gap_rad(s.points.data(), s.point_count, Eigen::Vector2d::Zero(), scratch_.data());
  const std::size_t oldest = (state_.head + kCap - state_.count) % kCap;
  const std::size_t newest = (state_.head + kCap - 1) % kCap;
  s.step_rad = state_.count > 1 ? (state_.rotation[newest] - state_.rotation[oldest]) /
                                      static_cast<double>(state_.count - 1)
                                : 0.0;
  if (s.max_gap_rad > std::max(options_.max_gap_rad, options_.max_gap_steps * s.step_rad))
    s.flags |= static_cast<SectionFlags>(SectionFlag::CoverageGap);
}

}  // namespace pipescan::core
