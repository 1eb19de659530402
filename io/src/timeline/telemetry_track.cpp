#include "pipescan/io/timeline/telemetry_track.h"

#include <algorithm>
#include <limits>

#include "pipescan/io/mavlink/tlog_reader.h"

namespace pipescan::io::timeline {

std::optional<NavTrackSample> nav_track_sample(const mavlink::TelemetrySample& sample) {
  if (!sample.depth_m && !sample.attitude && !sample.accel_body_m_s2) return std::nullopt;
  NavTrackSample out;
  out.t_s = sample.t_s;
  out.depth_m = sample.depth_m;
  if (sample.accel_body_m_s2) {
    const Eigen::Vector3d& f = *sample.accel_body_m_s2;
    out.accel_frd_m_s2 = std::array<double, 3>{f.x(), f.y(), f.z()};
    out.imu_instance = sample.imu_instance.value_or(0);
  }
  if (sample.attitude)
    out.attitude =
        AttitudeRad{sample.attitude->roll_rad, sample.attitude->pitch_rad, sample.attitude->yaw_rad};
  return out;
}

TelemetryTrack::Packed TelemetryTrack::time_only_sample(double t_s) {
  return Packed{t_s, 0.0, 0.0, 0.0, 0.0, {0.0, 0.0, 0.0}, 0, 0, 0, 0};
}

Result<TelemetryTrack> TelemetryTrack::read(const std::filesystem::path& tlog,
                                            const mavlink::TelemetryUnitsOptions& units) {
  auto reader = mavlink::TlogReader::open(tlog);
  if (!reader) return tl::unexpected(reader.error());
  TelemetryTrack track(tlog, units);
  mavlink::TelemetryConverter converter(units);
  // The timeline stops reading ahead at the first record past its look-ahead, whatever the record
  // carries: a record without navigation that raises the latest time read is kept as a time-only
  // sample, the last of each run between two samples (the earlier ones of a run change nothing).
  double latest_t_s = -std::numeric_limits<double>::infinity();
  double time_only_t_s = 0.0;
  bool time_only = false;  // time_only_t_s holds a record still to push
  auto push = [&](const Packed& p) { track.spool_.push_back(p); };
  while (auto item = (*reader)->next()) {
    if (!*item) {
      track.complete_ = false;
      continue;
    }
    const double t_s = (*item)->t_s;
    const auto converted = converter.convert((*item)->frame, (*item)->message, t_s);
    const auto s = converted ? nav_track_sample(*converted) : std::nullopt;
    const bool raises = t_s > latest_t_s;
    latest_t_s = std::max(latest_t_s, t_s);
    if (!s) {
      if (raises) {
        time_only_t_s = t_s;
        time_only = true;
      }
      continue;
    }
    if (time_only) push(time_only_sample(time_only_t_s));
    time_only = false;
    Packed p = time_only_sample(s->t_s);
    p.depth_m = s->depth_m.value_or(0.0);
    p.has_depth = s->depth_m.has_value();
    p.has_attitude = s->attitude.has_value();
    if (s->accel_frd_m_s2) {
      p.accel_frd_m_s2 = *s->accel_frd_m_s2;
      p.has_accel = 1;
      p.imu_instance = static_cast<std::uint8_t>(s->imu_instance);
    }
    if (s->attitude) {
      p.roll_rad = s->attitude->roll_rad;
      p.pitch_rad = s->attitude->pitch_rad;
      p.yaw_rad = s->attitude->yaw_rad;
    }
    push(p);
  }
  if (time_only) push(time_only_sample(time_only_t_s));
  return track;
}

std::optional<NavTrackSample> TelemetryTrack::Cursor::next() {
  const Packed* p = reader_.next();
  if (p == nullptr) return std::nullopt;
  NavTrackSample s;
  s.t_s = p->t_s;
  if (p->has_depth) s.depth_m = p->depth_m;
  if (p->has_attitude) s.attitude = AttitudeRad{p->roll_rad, p->pitch_rad, p->yaw_rad};
  if (p->has_accel) {
    s.accel_frd_m_s2 = p->accel_frd_m_s2;
    s.imu_instance = p->imu_instance;
  }
  return s;
}

}  // namespace pipescan::io::timeline
