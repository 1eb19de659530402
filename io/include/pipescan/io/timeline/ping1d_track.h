#pragma once
// A Ping Viewer Ping1D log's distance readings decoded once, in file order, on the log's own clock
// (elapsed s), held on a record spool (io/spool: flat memory): the clock alignment's downward-range
// series and the timeline's Ping1D events then read the same readings instead of parsing the log
// twice. complete() is false when the log had damage (an IoError from the reader) or carried Ping360
// profiles: the timeline then reads the log itself, so that every message and problem comes out.
// Move-only; a const track may be read by several cursors at once.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>

#include "pipescan/io/io_error.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/spool/record_spool.h"

namespace pipescan::io::timeline {

// Until a log's first speed_of_sound message, a Ping1D is taken to assume Ping Viewer's 1500 m/s.
inline constexpr double kPing1dDefaultSpeedOfSound_m_s = 1500.0;

// A distance message's fields (distance, distance_simple or profile), or nullopt for any other.
struct Ping1dDistanceFields {
  std::uint32_t distance_mm = 0;
  int confidence_pct = 0;
};
std::optional<Ping1dDistanceFields> ping1d_distance_fields(const ping::Message& message);

// The device's speed of sound (m/s) a speed_of_sound message sets, or nullopt for any other message
// (or a zero speed, which sets nothing).
std::optional<double> ping1d_speed_of_sound_m_s(const ping::Message& message);

// A distance measured at the device's speed of sound, rescaled to the water's (m).
inline double ping1d_distance_m(std::uint32_t distance_mm, double water_c_m_s, double device_c_m_s) {
  return distance_mm / 1000.0 * water_c_m_s / device_c_m_s;
}

struct Ping1dTrackReading {
  double t_s = 0.0;  // the log's elapsed time
  std::uint32_t distance_mm = 0;
  int confidence_pct = 0;
  double device_speed_of_sound_m_s = kPing1dDefaultSpeedOfSound_m_s;  // in force at this reading
};

class Ping1dTrack {
 public:
  // Reads every record of the log. Fails only when it cannot be opened.
  static Result<Ping1dTrack> read(const std::filesystem::path& log);

  const std::filesystem::path& file() const { return file_; }
  bool complete() const { return complete_; }
  std::size_t size() const { return spool_.size(); }

  class Cursor {
   public:
    explicit Cursor(const Ping1dTrack& track) : reader_(track.spool_) {}
    std::optional<Ping1dTrackReading> next();

   private:
    SpoolReader<Ping1dTrackReading> reader_;
  };

 private:
  explicit Ping1dTrack(std::filesystem::path file) : file_(std::move(file)) {}

  std::filesystem::path file_;
  Spool<Ping1dTrackReading> spool_;
  bool complete_ = true;
};

}  // namespace pipescan::io::timeline
