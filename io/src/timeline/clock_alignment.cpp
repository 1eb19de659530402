#include "pipescan/io/timeline/clock_alignment.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <variant>

#include "pipescan/core/options_check.h"
#include "pipescan/io/mavlink/tlog_reader.h"
#include "pipescan/io/pingviewer/log_header.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::io::timeline {

namespace {

using core::detail::add_error;

// Time zones in use lie between UTC-12 and UTC+14, all at whole quarter hours.
constexpr int kZoneMinQuarterHours = -12 * 4;
constexpr int kZoneMaxQuarterHours = 14 * 4;
constexpr double kQuarterHour_s = 900.0;
// Depth is interpolated only between bins at most this far apart (s); beyond it is a gap.
constexpr double kMaxDepthGap_s = 1.0;
// The coarse grid scores each offset on the range samples strided by (samples / this), so on this
// many to twice as many: an hour of telemetry then costs well under a second. The fine grid strides
// by (samples / four times this): every sample up to 16 000 (26 minutes of 0.1 s bins), 8 000 to
// 16 000 beyond; its 51 offsets over every sample of an hour were 2 % of an inspection's time.
constexpr std::size_t kCoarseMaxSamples = 2000;
constexpr std::size_t kFineMaxSamples = 4 * kCoarseMaxSamples;
// The score ignores the worst tenth of the residuals (a wrong Ping1D lock, a bubble).
constexpr double kScoreKeepFraction = 0.9;

// s at t, linear between its two samples around t. For times in increasing order: `cursor` is
// where the last search ended (the first sample at or after the last t) and only moves forward, by
// a few steps or, further, by bisection from there.
std::optional<double> interpolate(const std::vector<TimedValue>& s, double t, std::size_t& cursor) {
  constexpr std::size_t kLinearSteps = 8;
  auto it = s.begin() + static_cast<std::ptrdiff_t>(std::min(cursor, s.size()));
  for (std::size_t k = 0; k < kLinearSteps && it != s.end() && it->t_s < t; ++k) ++it;
  if (it != s.end() && it->t_s < t)
    it = std::lower_bound(it, s.end(), t, [](const TimedValue& v, double x) { return v.t_s < x; });
  cursor = static_cast<std::size_t>(it - s.begin());
  if (it == s.end() || it == s.begin()) {
    if (it != s.end() && it->t_s == t) return it->value;
    return std::nullopt;
  }
  const TimedValue& b = *it;
  const TimedValue& a = *(it - 1);
  if (b.t_s - a.t_s > kMaxDepthGap_s) return std::nullopt;
  const double f = (t - a.t_s) / (b.t_s - a.t_s);
  return a.value + f * (b.value - a.value);
}

struct Score {
  double sd_m = std::numeric_limits<double>::infinity();
  std::size_t pairs = 0;
};

// sd of depth(t - o) + range(t) after removing a straight line in t (a sloping pipe), worst tenth out.
Score score_offset(const std::vector<TimedValue>& depth, const std::vector<TimedValue>& down, double offset_s,
                   std::size_t stride, double min_overlap_s, std::vector<double>& scratch_t,
                   std::vector<double>& scratch_v) {
  scratch_t.clear();
  scratch_v.clear();
  std::size_t cursor = 0;
  for (std::size_t i = 0; i < down.size(); i += stride) {
    const auto d = interpolate(depth, down[i].t_s - offset_s, cursor);
    if (!d) continue;
    scratch_t.push_back(down[i].t_s);
    scratch_v.push_back(*d + down[i].value);
  }
  Score out;
  const std::size_t n = scratch_t.size();
  if (n < 8 || scratch_t.back() - scratch_t.front() < min_overlap_s) return out;
  double mt = 0, mv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    mt += scratch_t[i];
    mv += scratch_v[i];
  }
  mt /= static_cast<double>(n);
  mv /= static_cast<double>(n);
  double stt = 0, stv = 0;
  for (std::size_t i = 0; i < n; ++i) {
    stt += (scratch_t[i] - mt) * (scratch_t[i] - mt);
    stv += (scratch_t[i] - mt) * (scratch_v[i] - mv);
  }
  const double slope = stt > 0 ? stv / stt : 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = scratch_v[i] - mv - slope * (scratch_t[i] - mt);
    scratch_v[i] = r * r;
  }
  const auto keep =
      std::max<std::size_t>(1, static_cast<std::size_t>(kScoreKeepFraction * static_cast<double>(n)));
  std::nth_element(scratch_v.begin(), scratch_v.begin() + static_cast<std::ptrdiff_t>(keep - 1),
                   scratch_v.end());
  double sum = 0;
  for (std::size_t i = 0; i < keep; ++i) sum += scratch_v[i];
  out.sd_m = std::sqrt(sum / static_cast<double>(keep));
  out.pairs = n;
  return out;
}

double days_from_civil(int y, int m, int d) {
  const std::chrono::year_month_day ymd{std::chrono::year{y}, std::chrono::month{static_cast<unsigned>(m)},
                                        std::chrono::day{static_cast<unsigned>(d)}};
  return static_cast<double>(std::chrono::sys_days{ymd}.time_since_epoch().count());
}

}  // namespace

std::vector<std::string> validate(const TelemetryAlignmentOptions& o) {
  std::vector<std::string> errors;
  if (!(o.min_overlap_s > 0.0))
    add_error(errors, "TelemetryAlignmentOptions", "min_overlap_s", o.min_overlap_s, "must be > 0");
  if (!(o.coarse_step_s > 0.0))
    add_error(errors, "TelemetryAlignmentOptions", "coarse_step_s", o.coarse_step_s, "must be > 0");
  if (!(o.fine_step_s > 0.0))
    add_error(errors, "TelemetryAlignmentOptions", "fine_step_s", o.fine_step_s, "must be > 0");
  if (!(o.bin_s > 0.0 && o.bin_s <= o.coarse_step_s))
    add_error(errors, "TelemetryAlignmentOptions", "bin_s", o.bin_s, "must be > 0 and <= coarse_step_s");
  if (!(o.max_score_ratio > 0.0 && o.max_score_ratio < 1.0))
    add_error(errors, "TelemetryAlignmentOptions", "max_score_ratio", o.max_score_ratio, "must be in (0, 1)");
  if (!(o.name_window_s > 0.0))
    add_error(errors, "TelemetryAlignmentOptions", "name_window_s", o.name_window_s, "must be > 0");
  if (!(o.containment_slack_s >= 0.0))
    add_error(errors, "TelemetryAlignmentOptions", "containment_slack_s", o.containment_slack_s,
              "must be >= 0");
  return errors;
}

std::string_view to_string(AlignmentMethod method) {
  switch (method) {
    case AlignmentMethod::Explicit:
      return "explicit";
    case AlignmentMethod::FileNames:
      return "file_names";
    case AlignmentMethod::DepthCorrelation:
      return "depth_correlation";
    case AlignmentMethod::SpanStart:
      return "span_start";
    case AlignmentMethod::None:
      return "none";
  }
  return "unknown";
}

std::optional<double> name_start_local_s(const std::filesystem::path& log) {
  const auto start = pingviewer::parse_start_time_from_name(log.filename().string());
  if (!start) return std::nullopt;
  return days_from_civil(start->year, start->month, start->day) * 86400.0 + start->hour * 3600.0 +
         start->minute * 60.0 + start->second + start->millisecond * 1e-3;
}

std::optional<double> name_start_difference_s(const std::filesystem::path& a,
                                              const std::filesystem::path& b) {
  const auto ta = name_start_local_s(a);
  const auto tb = name_start_local_s(b);
  if (!ta || !tb) return std::nullopt;
  return *tb - *ta;
}

std::vector<TimedValue> bin_series(const std::vector<TimedValue>& series, double bin_s) {
  std::vector<TimedValue> out;
  double sum_t = 0, sum_v = 0;
  std::size_t n = 0;
  double bin = 0;
  for (const TimedValue& s : series) {
    if (!std::isfinite(s.t_s) || !std::isfinite(s.value)) continue;
    const double b = std::floor(s.t_s / bin_s);
    if (n > 0 && b != bin) {
      out.push_back({sum_t / static_cast<double>(n), sum_v / static_cast<double>(n)});
      sum_t = sum_v = 0;
      n = 0;
    }
    bin = b;
    sum_t += s.t_s;
    sum_v += s.value;
    ++n;
  }
  if (n > 0) out.push_back({sum_t / static_cast<double>(n), sum_v / static_cast<double>(n)});
  return out;
}

AlignmentResult align_telemetry_by_depth(const std::vector<TimedValue>& depth_in,
                                         const std::vector<TimedValue>& down_in,
                                         const std::optional<double>& name_local_start_s,
                                         const TelemetryAlignmentOptions& options) {
  AlignmentResult out;
  if (const auto errors = validate(options); !errors.empty()) {
    out.message = errors.front();
    return out;
  }
  const std::vector<TimedValue> depth = bin_series(depth_in, options.bin_s);
  const std::vector<TimedValue> down = bin_series(down_in, options.bin_s);
  if (depth.size() < 8 || down.size() < 8) {
    out.message = "too few depth or downward-range samples to align by depth";
    return out;
  }
  // Offsets o with an overlap of at least min_overlap_s: telemetry [u0, u1] + o against [a0, a1].
  const double a0 = down.front().t_s, a1 = down.back().t_s;
  const double u0 = depth.front().t_s, u1 = depth.back().t_s;
  double lo = a0 + options.min_overlap_s - u1;
  double hi = a1 - options.min_overlap_s - u0;
  // Containment: u0 + o <= a0 + slack and u1 + o >= a1 - slack.
  const double contain_lo = a1 - u1 - options.containment_slack_s;
  const double contain_hi = a0 - u0 + options.containment_slack_s;
  if (contain_lo <= contain_hi) {
    lo = std::max(lo, contain_lo);
    hi = std::min(hi, contain_hi);
  }
  if (!(lo <= hi)) {
    out.message = "telemetry and sonar overlap by less than min_overlap_s at any offset";
    return out;
  }
  std::vector<std::pair<double, double>> intervals;
  if (name_local_start_s) {
    // Sonar t = 0 is Unix (N - Z) for zone Z: o = Z - N.
    for (int q = kZoneMinQuarterHours; q <= kZoneMaxQuarterHours; ++q) {
      const double c = q * kQuarterHour_s - *name_local_start_s;
      const double l = std::max(lo, c - options.name_window_s), h = std::min(hi, c + options.name_window_s);
      if (l <= h) intervals.emplace_back(l, h);
    }
    if (intervals.empty()) {
      out.message = "no time zone puts the log's name start time inside the telemetry";
      return out;
    }
  } else {
    intervals.emplace_back(lo, hi);
  }

  std::vector<double> st, sv;
  const std::size_t stride = std::max<std::size_t>(1, down.size() / kCoarseMaxSamples);
  const std::size_t fine_stride = std::max<std::size_t>(1, down.size() / kFineMaxSamples);
  std::vector<double> scores;
  double best_o = 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [l, h] : intervals) {
    for (double o = l; o <= h + 1e-9; o += options.coarse_step_s) {
      const Score s = score_offset(depth, down, o, stride, options.min_overlap_s, st, sv);
      if (!std::isfinite(s.sd_m)) continue;
      scores.push_back(s.sd_m);
      if (s.sd_m < best) {
        best = s.sd_m;
        best_o = o;
      }
    }
  }
  if (scores.size() < 3) {
    out.message = "too few offsets could be scored (overlap too short)";
    return out;
  }
  std::nth_element(scores.begin(), scores.begin() + static_cast<std::ptrdiff_t>(scores.size() / 2),
                   scores.end());
  const double median = scores[scores.size() / 2];
  Score fine_best;
  double fine_o = best_o;
  for (double o = best_o - 2.0 * options.coarse_step_s; o <= best_o + 2.0 * options.coarse_step_s + 1e-9;
       o += options.fine_step_s) {
    const Score s = score_offset(depth, down, o, fine_stride, options.min_overlap_s, st, sv);
    if (s.sd_m < fine_best.sd_m) {
      fine_best = s;
      fine_o = o;
    }
  }
  out.offset_s = fine_o;
  out.score_m = fine_best.sd_m;
  out.pairs = fine_best.pairs;
  out.score_ratio = median > 0 ? fine_best.sd_m / median : 1.0;
  std::ostringstream msg;
  msg.precision(3);
  msg << std::fixed << "telemetry offset " << out.offset_s << " s: depth + downward range sd " << out.score_m
      << " m over " << out.pairs << " samples, " << out.score_ratio << " of the median over " << scores.size()
      << " offsets";
  if (out.score_ratio <= options.max_score_ratio && std::isfinite(out.score_m)) {
    out.method = AlignmentMethod::DepthCorrelation;
  } else {
    msg << " (not distinct enough: the depth hardly changed?)";
  }
  out.message = msg.str();
  return out;
}

AlignmentResult align_by_span(double telemetry_first_s, double telemetry_last_s, double sonar_first_s,
                              double sonar_last_s, double tolerance_s) {
  AlignmentResult out;
  const double dt = (telemetry_last_s - telemetry_first_s) - (sonar_last_s - sonar_first_s);
  std::ostringstream msg;
  msg.precision(3);
  msg << std::fixed;
  if (std::abs(dt) <= tolerance_s) {
    out.method = AlignmentMethod::SpanStart;
    out.offset_s = sonar_first_s - telemetry_first_s;
    msg << "telemetry and sonar spans agree within " << std::abs(dt) << " s: starts aligned, offset "
        << out.offset_s << " s (weak: check it)";
  } else {
    msg << "telemetry spans " << (telemetry_last_s - telemetry_first_s) << " s, the sonar log "
        << (sonar_last_s - sonar_first_s) << " s: give --telemetry-offset or --start-time";
  }
  out.message = msg.str();
  return out;
}

std::vector<TimedValue> depth_series(const TelemetryTrack& track, double bin_s) {
  std::vector<TimedValue> raw;
  raw.reserve(track.size());
  TelemetryTrack::Cursor cursor(track);
  while (const auto s = cursor.next())
    if (s->depth_m) raw.push_back({s->t_s, *s->depth_m});
  return bin_series(raw, bin_s);
}

std::vector<TimedValue> ping1d_series(const Ping1dTrack& track, double speed_of_sound_m_s, double bin_s) {
  std::vector<TimedValue> raw;
  raw.reserve(track.size());
  Ping1dTrack::Cursor cursor(track);
  while (const auto r = cursor.next()) {
    if (r->confidence_pct > 0)
      raw.push_back(
          {r->t_s, ping1d_distance_m(r->distance_mm, speed_of_sound_m_s, r->device_speed_of_sound_m_s)});
  }
  return bin_series(raw, bin_s);
}

}  // namespace pipescan::io::timeline
