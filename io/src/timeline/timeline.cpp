#include "pipescan/io/timeline/timeline.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <utility>
#include <variant>

#include "pipescan/io/mavlink/tlog_reader.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::io::timeline {
namespace {
// Two times this close are the same (a tlog's microseconds, sums of float steps).
constexpr double kSameTime_s = 1e-6;
}  // namespace

std::vector<std::string> validate(const TimelineOptions& options) {
  std::vector<std::string> errors;
  for (const auto& e : validate(options.nav)) errors.push_back("TimelineOptions::nav: " + e);
  for (const auto& e : mavlink::validate(options.telemetry_units))
    errors.push_back("TimelineOptions::telemetry_units: " + e);
  if (!(options.speed_of_sound_m_s >= 1000.0 && options.speed_of_sound_m_s <= 2000.0)) {
    std::ostringstream out;
    out << "TimelineOptions::speed_of_sound_m_s = " << options.speed_of_sound_m_s
        << ": must be in [1000, 2000]";
    errors.push_back(out.str());
  }
  return errors;
}

struct Timeline::Impl {
  // A log read from its file (reader, head), or a Ping1D log from its decoded readings (decoded,
  // decoded_head).
  struct Source {
    SonarLogInput input;
    std::unique_ptr<pingviewer::LogReader> reader;
    std::optional<pingviewer::LogMessage> head;  // borrows reader's buffer
    std::optional<Ping1dTrack::Cursor> decoded;
    std::optional<Ping1dTrackReading> decoded_head;
    EventKind head_kind = EventKind::Ping360;
    double device_speed_of_sound_m_s = kPing1dDefaultSpeedOfSound_m_s;
    bool ended = false;
    bool needs_advance = true;
    bool has_head() const { return head.has_value() || decoded_head.has_value(); }
    double head_source_t_s() const { return decoded_head ? decoded_head->t_s : head->t_s; }
  };

  TimelineOptions options;
  std::vector<Source> sources;
  std::optional<TelemetryInput> telemetry_input;
  // Telemetry comes from the decoded track (a cursor; telemetry_input->decoded keeps it alive) or
  // from the file (a reader and converter).
  std::optional<TelemetryTrack::Cursor> track_cursor;
  std::unique_ptr<mavlink::TlogReader> tlog;
  std::optional<mavlink::TelemetryConverter> converter;
  bool tlog_ended = true;
  double tlog_last_t_s = -std::numeric_limits<double>::infinity();  // timeline clock
  NavInterpolator nav;
  std::deque<IoError> pending_errors;
  std::optional<double> last_emitted_t_s;
  // The accelerometer integral at the last Ping360 ping (time, value), for the next ping's mean.
  std::optional<std::pair<double, std::array<double, 3>>> last_ping_integral;
  TimelineStats stats;

  explicit Impl(const TimelineOptions& o) : options(o), nav(o.nav) {}

  double head_time(const Source& s) const { return s.head_source_t_s() + s.input.offset_s; }

  // Reads the source's next Ping360 profile or Ping1D distance into head; errors are queued.
  void advance(Source& s) {
    s.head.reset();
    s.decoded_head.reset();
    s.needs_advance = false;
    if (s.decoded) {
      s.decoded_head = s.decoded->next();
      s.head_kind = EventKind::Ping1d;
      s.ended = !s.decoded_head;
      return;
    }
    while (!s.ended) {
      auto item = s.reader->next();
      if (!item) {
        s.ended = true;
        return;
      }
      if (!*item) {
        pending_errors.push_back(item->error());
        continue;
      }
      pingviewer::LogMessage& m = **item;
      if (std::holds_alternative<ping::Ping1dSpeedOfSound>(m.message)) {
        if (const auto c = ping1d_speed_of_sound_m_s(m.message)) s.device_speed_of_sound_m_s = *c;
        continue;
      }
      const auto problem = [&](std::uint16_t angle, std::uint16_t n, std::size_t len) {
        if (auto p = ping::ping360_profile_problem(angle, n, len)) {
          pending_errors.push_back(IoError{s.input.file, m.file_offset, m.record, "ping360.device_data", *p});
          return true;
        }
        return false;
      };
      bool use = false;
      if (const auto* d = std::get_if<ping::Ping360DeviceData>(&m.message)) {
        use = !problem(d->angle, d->number_of_samples, d->data.size());
        s.head_kind = EventKind::Ping360;
      } else if (const auto* a = std::get_if<ping::Ping360AutoDeviceData>(&m.message)) {
        use = !problem(a->angle, a->number_of_samples, a->data.size());
        s.head_kind = EventKind::Ping360;
      } else if (ping1d_distance_fields(m.message)) {
        use = true;
        s.head_kind = EventKind::Ping1d;
      }
      if (use) {
        s.head = std::move(m);
        return;
      }
    }
  }

  // The next telemetry record: a navigation sample (tlog clock), nullopt inside when the record
  // carries none (or was damage, queued); nullopt at the end. Advances tlog_last_t_s.
  std::optional<std::optional<NavTrackSample>> next_nav_sample() {
    if (track_cursor) {
      auto s = track_cursor->next();
      if (!s) {
        tlog_ended = true;
        return std::nullopt;
      }
      tlog_last_t_s = std::max(tlog_last_t_s, s->t_s + telemetry_input->offset_s);
      return s;
    }
    auto item = tlog->next();
    if (!item) {
      tlog_ended = true;
      return std::nullopt;
    }
    if (!*item) {
      pending_errors.push_back(item->error());
      return std::optional<NavTrackSample>{};
    }
    const mavlink::TlogRecord& r = **item;
    tlog_last_t_s = std::max(tlog_last_t_s, r.t_s + telemetry_input->offset_s);
    const auto converted = converter->convert(r.frame, r.message, r.t_s);
    return converted ? nav_track_sample(*converted) : std::nullopt;
  }

  // The mean specific force since the previous Ping360 ping, from the two integrals; none across a
  // hole in the accelerometer's samples (its integral stands still there) or a longer interval.
  void mean_accel_since_last_ping(NavAtTime& at) {
    const auto previous = last_ping_integral;
    last_ping_integral.reset();
    if (!at.accel_integral_frd_m_s) return;
    last_ping_integral = std::pair{at.t_s, *at.accel_integral_frd_m_s};
    if (!previous) return;
    const double dt = at.t_s - previous->first;
    // An interval longer than the gap limit may hide a hole (where the integral stands still).
    if (!(dt > 0.0 && dt <= nav.options().max_interpolation_gap_s + kSameTime_s)) return;
    std::array<double, 3> mean{};
    for (std::size_t k = 0; k < 3; ++k)
      mean[k] = ((*at.accel_integral_frd_m_s)[k] - previous->second[k]) / dt;
    at.accel_mean_frd_m_s2 = mean;
  }

  // Telemetry until both channels cover t_s, or the stream is past t_s + look-ahead, or it ends.
  void read_telemetry_until(double t_s) {
    const double limit = t_s + nav.look_ahead_s();
    // The accelerometer is waited for only in a log that has one.
    auto covered = [&] {
      return nav.covers(NavChannel::Depth, t_s) && nav.covers(NavChannel::Attitude, t_s) &&
             (!nav.newest_t_s(NavChannel::Accel) || nav.covers(NavChannel::Accel, t_s));
    };
    while (!tlog_ended && !covered() && tlog_last_t_s <= limit) {
      const auto sample = next_nav_sample();
      if (!sample) break;
      if (!*sample) continue;
      const double t = (*sample)->t_s + telemetry_input->offset_s;
      if ((*sample)->depth_m) {
        nav.push_depth(t, *(*sample)->depth_m);
        ++stats.telemetry_samples;
      }
      if ((*sample)->attitude) {
        nav.push_attitude(t, *(*sample)->attitude);
        ++stats.telemetry_samples;
      }
      if ((*sample)->accel_frd_m_s2 && nav.push_accel(t, (*sample)->imu_instance, *(*sample)->accel_frd_m_s2))
        ++stats.telemetry_samples;
    }
    stats.nav_out_of_order = nav.dropped_out_of_order();
    stats.max_nav_buffered = std::max(stats.max_nav_buffered, nav.size());
  }
};

Timeline::Timeline(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Timeline::~Timeline() = default;

Result<std::unique_ptr<Timeline>> Timeline::open(const std::vector<SonarLogInput>& sonar_logs,
                                                 const std::optional<TelemetryInput>& telemetry,
                                                 const TimelineOptions& options) {
  if (const auto errors = validate(options); !errors.empty()) {
    std::string all;
    for (const auto& e : errors) all += (all.empty() ? "" : "; ") + e;
    return tl::unexpected(IoError{{}, 0, std::nullopt, "timeline.options", all});
  }
  auto impl = std::make_unique<Impl>(options);
  for (const SonarLogInput& input : sonar_logs) {
    if (!std::isfinite(input.offset_s))
      return tl::unexpected(file_error(input.file, "timeline.offset_s", "not finite"));
    Impl::Source s;
    s.input = input;
    if (input.decoded && input.decoded->complete() && input.decoded->file() == input.file) {
      s.decoded.emplace(*input.decoded);  // input.decoded (kept in s.input) outlives the cursor
    } else {
      auto reader = pingviewer::LogReader::open(input.file);
      if (!reader) return tl::unexpected(reader.error());
      s.reader = std::move(*reader);
    }
    impl->sources.push_back(std::move(s));
  }
  if (telemetry) {
    if (!std::isfinite(telemetry->offset_s))
      return tl::unexpected(file_error(telemetry->file, "timeline.offset_s", "not finite"));
    const auto& decoded = telemetry->decoded;
    if (decoded && decoded->complete() && decoded->file() == telemetry->file &&
        decoded->units() == options.telemetry_units) {
      impl->track_cursor.emplace(*decoded);
    } else {
      auto reader = mavlink::TlogReader::open(telemetry->file);
      if (!reader) return tl::unexpected(reader.error());
      impl->tlog = std::move(*reader);
      impl->converter.emplace(options.telemetry_units);
    }
    impl->telemetry_input = telemetry;
    impl->tlog_ended = false;
  }
  return std::unique_ptr<Timeline>(new Timeline(std::move(impl)));
}

const TimelineStats& Timeline::stats() const { return impl_->stats; }
bool Timeline::has_telemetry() const { return impl_->telemetry_input.has_value(); }

std::optional<Result<TimelineEvent>> Timeline::next() {
  Impl& m = *impl_;
  // Advance the log whose message went out last time; only now may its buffer be reused.
  for (auto& s : m.sources)
    if (s.needs_advance) m.advance(s);
  if (!m.pending_errors.empty()) {
    IoError e = std::move(m.pending_errors.front());
    m.pending_errors.pop_front();
    ++m.stats.problems;
    return Result<TimelineEvent>(tl::unexpected(std::move(e)));
  }
  Impl::Source* best = nullptr;
  for (auto& s : m.sources) {
    if (!s.has_head()) continue;
    if (best == nullptr || m.head_time(s) < m.head_time(*best)) best = &s;  // ties: the earlier log
  }
  if (best == nullptr) return std::nullopt;
  best->needs_advance = true;

  TimelineEvent event;
  event.t_s = m.head_time(*best);
  event.source_t_s = best->head_source_t_s();
  event.source = static_cast<std::size_t>(best - m.sources.data());
  event.kind = best->head_kind;
  if (m.last_emitted_t_s && event.t_s < *m.last_emitted_t_s) ++m.stats.time_backwards;
  m.last_emitted_t_s = std::max(event.t_s, m.last_emitted_t_s.value_or(event.t_s));

  if (best->decoded_head) {
    const Ping1dTrackReading& r = *best->decoded_head;
    event.ping1d = Ping1dReading{
        ping1d_distance_m(r.distance_mm, m.options.speed_of_sound_m_s, r.device_speed_of_sound_m_s),
        r.confidence_pct};
    ++m.stats.ping1d;
  } else if (const auto* d = std::get_if<ping::Ping360DeviceData>(&best->head->message)) {
    event.profile = ping::to_sonar_profile(*d, event.t_s, m.options.speed_of_sound_m_s);
    ++m.stats.ping360;
  } else if (const auto* a = std::get_if<ping::Ping360AutoDeviceData>(&best->head->message)) {
    event.profile = ping::to_sonar_profile(*a, event.t_s, m.options.speed_of_sound_m_s);
    ++m.stats.ping360;
  } else {
    const Ping1dDistanceFields f =
        ping1d_distance_fields(best->head->message).value_or(Ping1dDistanceFields{});
    event.ping1d = Ping1dReading{
        ping1d_distance_m(f.distance_mm, m.options.speed_of_sound_m_s, best->device_speed_of_sound_m_s),
        f.confidence_pct};
    ++m.stats.ping1d;
  }
  if (m.telemetry_input) {
    m.read_telemetry_until(event.t_s);
    event.nav = m.nav.at(event.t_s);
    m.nav.discard_before(event.t_s);
    if (event.kind == EventKind::Ping360) m.mean_accel_since_last_ping(event.nav);
  } else {
    event.nav.t_s = event.t_s;
  }
  // Telemetry errors read during this look-ahead come out on the next calls.
  return Result<TimelineEvent>(event);
}

}  // namespace pipescan::io::timeline
