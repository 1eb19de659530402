#include "pipescan/io/timeline/ping1d_track.h"

#include <variant>

#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::io::timeline {

std::optional<Ping1dDistanceFields> ping1d_distance_fields(const ping::Message& message) {
  if (const auto* p = std::get_if<ping::Ping1dProfile>(&message))
    return Ping1dDistanceFields{p->distance.distance, p->distance.confidence};
  if (const auto* d = std::get_if<ping::Ping1dDistance>(&message))
    return Ping1dDistanceFields{d->distance, d->confidence};
  if (const auto* q = std::get_if<ping::Ping1dDistanceSimple>(&message))
    return Ping1dDistanceFields{q->distance, q->confidence};
  return std::nullopt;
}

std::optional<double> ping1d_speed_of_sound_m_s(const ping::Message& message) {
  const auto* c = std::get_if<ping::Ping1dSpeedOfSound>(&message);
  if (c == nullptr || c->speed_of_sound == 0) return std::nullopt;
  return c->speed_of_sound / 1000.0;  // mm/s on the wire
}

Result<Ping1dTrack> Ping1dTrack::read(const std::filesystem::path& log) {
  auto reader = pingviewer::LogReader::open(log);
  if (!reader) return tl::unexpected(reader.error());
  Ping1dTrack track(log);
  double device_c = kPing1dDefaultSpeedOfSound_m_s;
  while (auto item = (*reader)->next()) {
    if (!*item) {
      track.complete_ = false;
      continue;
    }
    const ping::Message& m = (*item)->message;
    if (const auto c = ping1d_speed_of_sound_m_s(m)) {
      device_c = *c;
    } else if (const auto d = ping1d_distance_fields(m)) {
      track.spool_.push_back(Ping1dTrackReading{(*item)->t_s, d->distance_mm, d->confidence_pct, device_c});
    } else if (std::holds_alternative<ping::Ping360DeviceData>(m) ||
               std::holds_alternative<ping::Ping360AutoDeviceData>(m)) {
      track.complete_ = false;  // not a Ping1D log after all: the timeline reads it itself
    }
  }
  return track;
}

std::optional<Ping1dTrackReading> Ping1dTrack::Cursor::next() {
  const Ping1dTrackReading* r = reader_.next();
  if (r == nullptr) return std::nullopt;
  return *r;
}

}  // namespace pipescan::io::timeline
