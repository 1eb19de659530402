#pragma once
// Clock offsets between the recordings of one dive (issue 4, "One timeline"; docs/telemetry.md,
// "Aligning telemetry with sonar logs"). Ping Viewer logs count seconds from their start, which only
// the file name records (local time, no zone); a .tlog holds Unix time. (1) Two Ping Viewer logs:
// the difference of their name start times. (2) Telemetry: the offset that makes depth + downward range
// most nearly constant (a level pipe: when the vehicle rises the bottom moves away by as much), searched
// over the offsets that overlap the two spans, optionally only near name-derived candidates; (3) else,
// spans of equal length are aligned at their starts. Each result says how it was found and how sure.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/mavlink/telemetry_units.h"
#include "pipescan/io/timeline/ping1d_track.h"
#include "pipescan/io/timeline/telemetry_track.h"

namespace pipescan::io::timeline {

// A time series sample (s on its own clock, value in SI).
struct TimedValue {
  double t_s = 0.0;
  double value = 0.0;
};

// Seconds from one Ping Viewer log's name start time to the other's (b - a): the offset to add to b's
// times to put them on a's clock is this value. nullopt when either name carries no start time.
// Both names must come from one machine (same time zone), as Ping Viewer writes them.
std::optional<double> name_start_difference_s(const std::filesystem::path& a, const std::filesystem::path& b);

// The name's start time as seconds since 1970-01-01 00:00 of the same (unknown) zone; nullopt if none.
std::optional<double> name_start_local_s(const std::filesystem::path& log);

struct TelemetryAlignmentOptions {
  // Offsets are only tried where telemetry and the downward ranges overlap by at least this (s).
  // Fewer seconds can lock onto a chance match. > 0.
  double min_overlap_s = 10.0;
  // When the telemetry is at least as long as the sonar record (the usual case: the vehicle logs the
  // whole dive), only offsets that put the sonar record inside it, give or take this (s), are tried:
  // a partial overlap of a few seconds can score better by chance (a 36 s log matched 26 s off in a
  // pipe whose bottom rises in an oval section). Telemetry shorter than the record falls back to
  // min_overlap_s. >= 0.
  double containment_slack_s = 2.0;
  // Coarse grid over the whole feasible range (s), then a fine grid (s) within +-2 coarse steps of the
  // best. The Ping1D and ArduSub's depth both run at 5-30 Hz: 0.02 s is below either's period. > 0.
  double coarse_step_s = 0.25;
  double fine_step_s = 0.02;
  // Series are averaged into bins of this width before the search (s): bounds the cost of long logs
  // and averages the sensor noise. > 0, <= coarse_step_s.
  double bin_s = 0.1;
  // The search is trusted when the best score is below this fraction of the median score over all
  // offsets tried: a flat depth record (the vehicle never changed depth) cannot be aligned this way.
  // (0, 1).
  double max_score_ratio = 0.6;
  // Name-derived candidates (Ping Viewer local time and every whole quarter-hour zone) are searched
  // within this many seconds (laptop and vehicle clocks disagree by seconds). > 0.
  double name_window_s = 30.0;
};
std::vector<std::string> validate(const TelemetryAlignmentOptions& options);

enum class AlignmentMethod {
  Explicit,          // given on the command line
  FileNames,         // Ping Viewer name start times
  DepthCorrelation,  // depth + downward range most nearly constant
  SpanStart,         // spans of about equal length: starts aligned (weak)
  None,              // could not be determined
};
std::string_view to_string(AlignmentMethod method);

struct AlignmentResult {
  AlignmentMethod method = AlignmentMethod::None;
  double offset_s = 0.0;  // add to the telemetry's times to get the sonar clock
  // DepthCorrelation: sd (m) of detrended depth + range at the chosen offset, and its ratio to the
  // median over all offsets tried (lower is more certain).
  double score_m = 0.0;
  double score_ratio = 1.0;
  std::size_t pairs = 0;  // samples compared at the chosen offset
  std::string message;    // one line for the user
};

// The telemetry offset from depth (telemetry clock, m down) and downward ranges (sonar clock, m from
// the sonar to the bottom). name_local_start_s: the sonar log's name start (name_start_local_s), which
// narrows the search to the zone candidates. Series must be time-ordered.
AlignmentResult align_telemetry_by_depth(const std::vector<TimedValue>& depth_m,
                                         const std::vector<TimedValue>& down_range_m,
                                         const std::optional<double>& name_local_start_s,
                                         const TelemetryAlignmentOptions& options = {});

// Fallback when nothing correlates: equal spans (within tolerance_s) aligned at their starts.
AlignmentResult align_by_span(double telemetry_first_s, double telemetry_last_s, double sonar_first_s,
                              double sonar_last_s, double tolerance_s = 2.0);

// Depth samples of a decoded .tlog (Unix s, m), binned to bin_s (damage in the file was skipped).
std::vector<TimedValue> depth_series(const TelemetryTrack& track, double bin_s);

// Ping1D distances with non-zero confidence of a decoded log (elapsed s, m at speed_of_sound_m_s),
// binned to bin_s (damage in the log was skipped).
std::vector<TimedValue> ping1d_series(const Ping1dTrack& track, double speed_of_sound_m_s, double bin_s);

// Bins a time-ordered series: one mean per bin_s-wide bin that holds samples.
std::vector<TimedValue> bin_series(const std::vector<TimedValue>& series, double bin_s);

}  // namespace pipescan::io::timeline
