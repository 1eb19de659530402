#pragma once
// Several recordings of one dive on one clock (issue 4, "One timeline"): Ping Viewer logs (Ping360
// profiles, Ping1D distances; record times = seconds since their recording started) and a MAVLink
// .tlog (Unix time). Each source's own time plus its offset_s is the timeline time; the usual
// timeline is the first Ping360 log's clock. Sonar messages come out in timeline order (a k-way merge
// holding one message per log), each with depth and attitude interpolated to its time from a
// look-ahead of the telemetry (NavInterpolator: interpolated, held and flagged, or missing; never
// extrapolated). Memory is bounded by one read window per file plus the look-ahead. Reader damage comes
// out as IoErrors (the file is named) and reading goes on. Not thread-safe. Offsets: clock_alignment.h.
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "pipescan/core/sonar/sonar_profile.h"
#include "pipescan/io/io_error.h"
#include "pipescan/io/mavlink/telemetry_units.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/timeline/nav_interpolator.h"
#include "pipescan/io/timeline/ping1d_track.h"
#include "pipescan/io/timeline/telemetry_track.h"

namespace pipescan::io::timeline {

struct SonarLogInput {
  std::filesystem::path file;  // a Ping Viewer .bin: every Ping360 and Ping1D message in it is used
  double offset_s = 0.0;       // added to the log's elapsed times
  // A Ping1D log's readings already decoded (the clock alignment's pass): read instead of the file
  // when they are this file's and complete; else ignored.
  std::shared_ptr<const Ping1dTrack> decoded = nullptr;
};

struct TelemetryInput {
  std::filesystem::path file;  // a .tlog
  double offset_s = 0.0;       // added to its Unix times (s): usually minus the sonar log's start
  // The file's samples already decoded (the clock alignment's pass): read instead of the file when
  // it is this file's, complete, and decoded with the timeline's telemetry_units; else ignored.
  std::shared_ptr<const TelemetryTrack> decoded = nullptr;
};

struct TimelineOptions {
  NavInterpolatorOptions nav;
  mavlink::TelemetryUnitsOptions telemetry_units;
  // Speed of sound in the water (m/s): the Ping360 range scale, and the Ping1D's distances are
  // rescaled from the device's own speed of sound (its speed_of_sound messages; 1500 until one came).
  // Not in any log. 1400..1600 covers fresh to sea water.
  double speed_of_sound_m_s = 1500.0;
};
// Empty when valid; otherwise one "TimelineOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const TimelineOptions& options);

enum class EventKind { Ping360, Ping1d };

struct Ping1dReading {
  double distance_m = 0.0;  // rescaled to speed_of_sound_m_s
  int confidence_pct = 0;   // as reported: 0 means the device found no bottom
};

struct TimelineEvent {
  EventKind kind = EventKind::Ping360;
  double t_s = 0.0;                     // timeline clock
  double source_t_s = 0.0;              // the log's own elapsed time
  std::size_t source = 0;               // index into the sonar logs given to open()
  core::SonarProfile profile;           // Ping360 only; intensity borrows the reader until next()
  std::optional<Ping1dReading> ping1d;  // Ping1d only
  NavAtTime nav;                        // all Missing without telemetry
};

struct TimelineStats {
  std::size_t ping360 = 0, ping1d = 0;
  std::size_t telemetry_samples = 0;  // converted samples pushed (depth or attitude)
  std::size_t problems = 0;           // IoErrors returned
  std::size_t time_backwards = 0;     // sonar messages earlier than the last emitted one
  std::size_t nav_out_of_order = 0;   // telemetry samples dropped for going back in time
  std::size_t max_nav_buffered = 0;   // most telemetry samples held at once (the look-ahead)
};

class Timeline {
 public:
  // Fails when a file cannot be opened or options are invalid.
  static Result<std::unique_ptr<Timeline>> open(const std::vector<SonarLogInput>& sonar_logs,
                                                const std::optional<TelemetryInput>& telemetry,
                                                const TimelineOptions& options = {});
  ~Timeline();

  // The next sonar event in timeline order, an IoError (then call again), or nullopt at the end.
  std::optional<Result<TimelineEvent>> next();
  const TimelineStats& stats() const;
  bool has_telemetry() const;

  struct Impl;

 private:
  explicit Timeline(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace pipescan::io::timeline
