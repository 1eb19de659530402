#pragma once
// Per-ping pipe-centre tracking on recorded data (issue 4, "Bad input"): wall ranges of the Ping360 and
// distances of the Ping1D -> mounting.h wall points -> CentreEstimator, with the vehicle's depth and roll
// (when telemetry has them) as the section pose, and the health of every input as flags. Whenever an
// input is missing or contradicts the pipe (a gap, no telemetry, a zero-confidence Ping1D, points that do
// not fit the radius) the row says so, a warning with the time starts the episode, the filter keeps the
// last good centre with growing variance, and tracking resumes when data return. Reads no clock, not
// thread-safe. No lateral odometry on logs: ours estimates the relative drift inside its fit.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/centre/centre_estimator.h"
#include "pipescan/core/centre/mounting.h"

namespace pipescan::core {

// Ours for logs (docs/centre-estimation.md, "Tracking on logs"): ours_estimator_options(r) with the
// fit's relative drift estimated (there is no lateral odometry) and points older than a few seconds
// left out (a drift is only constant for so long).
CentreEstimatorOptions ours_tracking_options(double radius_m = 0.23);

struct CentreTrackerOptions {
  CentreEstimatorOptions estimator = ours_tracking_options();
  SensorMountingOptions mounting;
  // Ping360 pings further apart than this (s) are a gap: the wall points before it describe another
  // place, so the fit forgets them. Ping360s ping at 8-30 Hz; 1 s is several lost pings. > 0.
  double gap_s = 1.0;
  // A Ping1D reading older than this (s) is not paired with a Ping360 ping (flag ping1d_stale). It
  // runs at 5-30 Hz; 0.5 s tolerates a missed reading or two. > 0.
  double ping1d_max_age_s = 0.5;
  // Readings below this confidence (%) are not used; 0 is the device's "no bottom found". [0, 100].
  int ping1d_min_confidence_pct = 50;
  // The points contradict the radius when, around the fitted centre, their median distance differs from
  // the radius by more than this fraction of it (flag radius_contradicted; measurements withheld).
  // A 15 % constriction stays below 0.2; a pipe given 30 % too large does not. (0, 1).
  double radius_tolerance_fraction = 0.2;
  // No measurement fused for this long (s): the estimate is stale (flag stale). > 0.
  double stale_after_s = 2.0;
  // A sensor episode (telemetry missing, Ping1D confidence low, no recent Ping1D reading) is warned
  // about once it has lasted this long (s), dated from its start; shorter ones are only counted
  // (short_episodes()): a Ping1D that loses the bottom for a reading now and then would otherwise
  // give two warnings a flicker, thousands an hour. The per-ping flags are set either way. 0 warns
  // at once. >= 0.
  double episode_min_s = 1.0;
  // Write those warnings as text into TrackRow::warnings. The live loop turns it off: a text is an
  // allocation, and its recording keeps the flags, from which a replay writes the same warnings.
  bool text_warnings = true;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
// The estimator's circle fit is its own table, [track.circle_fit], beside [track.estimator].
template <class V>
void visit_fields(V& v, CentreTrackerOptions& o) {
  v("gap_s", o.gap_s);
  v("ping1d_max_age_s", o.ping1d_max_age_s);
  v("ping1d_min_confidence_pct", o.ping1d_min_confidence_pct);
  v("radius_tolerance_fraction", o.radius_tolerance_fraction);
  v("stale_after_s", o.stale_after_s);
  v("episode_min_s", o.episode_min_s);
  v.derived("text_warnings", o.text_warnings);
  v.table("ping360", o.mounting.ping360);
  v.table("ping1d", o.mounting.ping1d);
  v.table("estimator", o.estimator);
  v.table("circle_fit", o.estimator.circle_fit);
}
// Empty when valid; otherwise one "CentreTrackerOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const CentreTrackerOptions& options);

// Per-row health, a bit set. to_string() joins the set names with '|' ("" when healthy).
enum class TrackFlag : std::uint32_t {
  Uninitialised = 1U << 0,         // no centre yet
  Predicted = 1U << 1,             // nothing fused this ping: the last good centre, variance growing
  Stale = 1U << 2,                 // nothing fused for stale_after_s
  Gap = 1U << 3,                   // this ping ends a Ping360 gap longer than gap_s
  NoRange = 1U << 4,               // this Ping360 ping gave no wall range
  NoTelemetry = 1U << 5,           // depth or attitude missing at this ping: no motion compensation
  NavHeld = 1U << 6,               // depth or attitude held from a sample nearby, not interpolated
  Ping1dZeroConfidence = 1U << 7,  // the latest Ping1D reading had confidence below the minimum
  Ping1dStale = 1U << 8,           // a Ping1D is in use but no reading within ping1d_max_age_s
  RadiusContradicted = 1U << 9,    // the wall points do not fit the given radius
};
std::string to_string(std::uint32_t flags);
constexpr std::uint32_t bit(TrackFlag f) { return static_cast<std::uint32_t>(f); }

struct TrackNav {
  std::optional<double> depth_m;   // positive down
  std::optional<double> roll_rad;  // + starboard down
  bool held = false;               // either value was held, not interpolated
};

struct TrackRow {
  double t_s = 0.0;
  CentreEstimatorOutput output;
  Eigen::Vector2d weights = Eigen::Vector2d::Zero();  // w_x, w_z from output.control_variance_m2
  std::uint32_t flags = 0;
  std::vector<std::string> warnings;  // episodes that start (or end) at this ping, with the time
};

// Everything the tracker remembers between pings; state() and restore() for playback seeks.
struct CentreTrackerState {
  // A sensor episode: when it started, whether it was warned about, the short ones so far.
  struct Episode {
    std::optional<double> start_s;
    bool warned = false;
    std::size_t short_count = 0;
    double short_total_s = 0.0;
    double last_t_s = 0.0;
  };
  struct Ping1d {
    double t_s = 0.0;
    double distance_m = 0.0;
    int confidence_pct = 0;
    bool used = false;
  };
  static constexpr std::size_t kEpisodeKinds = 3;
  CentreEstimatorState estimator;
  std::optional<double> last_ping_t_s, last_fused_t_s;
  std::optional<Ping1d> ping1d, good_ping1d;
  std::optional<double> last_depth_m, first_depth_m;
  double last_roll_rad = 0.0;
  std::uint32_t last_flags = 0;
  std::array<Episode, kEpisodeKinds> episodes{};
};

class CentreTracker {
 public:
  // Throws std::invalid_argument when validate(options) is not empty.
  explicit CentreTracker(const CentreTrackerOptions& options);

  // A Ping1D reading (distance m along body -z from its mount, confidence %).
  void add_ping1d(double t_s, double distance_m, int confidence_pct);
  // One Ping360 ping: head angle (rad, device zero and sense), its wall range if any, nav at t_s.
  TrackRow add_ping360(double t_s, double head_angle_rad, const std::optional<double>& range_m,
                       const TrackNav& nav);

  void reset();
  CentreTrackerState state() const;
  void restore(const CentreTrackerState& state);
  const CentreTrackerOptions& options() const { return options_; }
  // One line per kind of sensor episode that had episodes shorter than episode_min_s (not warned
  // about one by one), with their count and total time; the one still running counts if it is short.
  std::vector<std::string> short_episodes() const;

 private:
  using Episode = CentreTrackerState::Episode;
  using Ping1d = CentreTrackerState::Ping1d;
  enum EpisodeKind { kNoTelemetry, kPing1dLowConfidence, kPing1dStale, kEpisodeKinds };
  static_assert(kEpisodeKinds == CentreTrackerState::kEpisodeKinds);
  void sensor_episode(EpisodeKind kind, bool now, double t_s, std::vector<std::string>& warnings);
  // "t = ... s: " + text + more into warnings, unless text_warnings is off.
  void warn(std::vector<std::string>& warnings, double t_s, std::string_view text,
            std::string_view more = {}) const;
  void episode(std::uint32_t flags, TrackFlag flag, double t_s, const char* start, const char* end,
               std::vector<std::string>& warnings);

  CentreTrackerOptions options_;
  CentreEstimator estimator_;
  std::optional<double> last_ping_t_s_;
  std::optional<double> last_fused_t_s_;
  std::optional<Ping1d> ping1d_;         // latest reading of any confidence
  std::optional<Ping1d> good_ping1d_;    // latest usable one
  std::optional<double> last_depth_m_;   // held through telemetry drop-outs (pose must not jump)
  std::optional<double> first_depth_m_;  // pose z = -(depth - first): no jump when depth first arrives
  double last_roll_rad_ = 0.0;
  std::uint32_t last_flags_ = 0;
  std::array<Episode, kEpisodeKinds> episodes_{};
};

}  // namespace pipescan::core
