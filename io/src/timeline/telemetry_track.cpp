#include "pipescan/io/timeline/telemetry_track.h"

#include "pipescan/io/mavlink/tlog_reader.h"

namespace pipescan::io::timeline {
std::optional<NavTrackSample> nav_track_sample(const mavlink::TelemetrySample& sample) {
  if (!sample.depth_m && !sample.attitude) return std::nullopt;
  NavTrackSample out;
  out.t_s = sample.t_s;
  out.depth_m = sample.depth_m;
  if (sample.attitude)
    out.attitude =
        AttitudeRad{sample.attitude->roll_rad, sample.attitude->pitch_rad, sample.attitude->yaw_rad};
  return out;
}

Result<TelemetryTrack> TelemetryTrack::read(const std::filesystem::path& tlog,
                                            const mavlink::TelemetryUnitsOptions& units) {
  auto reader = mavlink::TlogReader::open(tlog);
  if (!reader) return tl::unexpected(reader.error());
  TelemetryTrack track(tlog, units);
  mavlink::TelemetryConverter converter(units);
  while (auto item = (*reader)->next()) {
    if (!*item) {
      track.complete_ = false;
      continue;
    }
    const auto converted = converter.convert((*item)->frame, (*item)->message, (*item)->t_s);
    if (!converted) continue;
    const auto s = nav_track_sample(*converted);
    if (!s) continue;
    Packed p{
        s->t_s, s->depth_m.value_or(0.0), 0.0, 0.0, 0.0, s->depth_m.has_value(), s->attitude.has_value()};
    if (s->attitude) {
      p.roll_rad = s->attitude->roll_rad;
      p.pitch_rad = s->attitude->pitch_rad;
      p.yaw_rad = s->attitude->yaw_rad;
    }
    track.spool_.push_back(p);
  }
  return track;
}

std::optional<NavTrackSample> TelemetryTrack::Cursor::next() {
  const Packed* p = reader_.next();
  if (p == nullptr) return std::nullopt;
  NavTrackSample s;
  s.t_s = p->t_s;
  if (p->has_depth) s.depth_m = p->depth_m;
  if (p->has_attitude) s.attitude = AttitudeRad{p->roll_rad, p->pitch_rad, p->yaw_rad};
  return s;
}

}  // namespace pipescan::io::timeline
