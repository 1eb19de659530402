#pragma once
// Cross-sections from a traversal: one ping in (a body-frame wall point from mounting.h, the centre
// track and roll at that ping's time, its station), a Section out every stride of head rotation over
// the last 360 deg window (sliding) of pings. Points are motion-compensated into the pipe frame: wall
// minus the pipe centre (both body frame, m), then rolled to level (x starboard, z up, origin = track
// centre). Out: the section's points, its angular coverage and its reliability flags with reasons.
// Fixed capacity, no allocation after construction, deterministic, not thread-safe. Pitch and yaw are
// not compensated (sections stay in the body plane: a radius error of 1 - cos, 0.1 % at 0.05 rad).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/angular_gap.h"

namespace pipescan::core {

// Why a section is not trusted; a bit set, several at once. The builder sets the first four, the fit
// (section_fit.h) the others.
enum class SectionFlag : std::uint32_t {
  TooFewPoints = 1u << 0,     // fewer wall points in the window than the options' bar
  CoverageGap = 1u << 1,      // an angular gap between wall points (about the centre) over the bar
  CentreTrackGap = 1u << 2,   // too many pings in the window without a centre-track value
  TimeGap = 1u << 3,          // two consecutive pings further apart in time than max_ping_gap_s
  RadiusMismatch = 1u << 4,   // fitted radius far from the nominal one (fit: max_radius_error_fraction)
  FitFailed = 1u << 5,        // the circle fit did not converge or is degenerate
  TooManyOutliers = 1u << 6,  // fewer than min_inlier_fraction of the points fit the section's shape
  HighResidual = 1u << 7,     // the points scatter about the fitted shape by more than max_residual_fraction
};

using SectionFlags = std::uint32_t;
std::string_view to_string(SectionFlag flag);  // "too_few_points", "coverage_gap", ...
// "ok" for 0, else the flags' names joined by ';' (the `reasons` column).
std::string reasons_string(SectionFlags flags);

// One ping as the builder takes it; the caller looks the centre track and attitude up at t_s.
struct SectionPing {
  double t_s = 0.0;
  double station_m = 0.0;                        // from a StationSource
  double beam_clock_body_rad = 0.0;              // beam direction in the body section (mounting.h)
  std::optional<Eigen::Vector2d> wall_body_m;    // wall point (mounting.h); nullopt = no range
  std::optional<Eigen::Vector2d> centre_body_m;  // pipe centre relative to the body (e_x, e_z); nullopt = gap
  double roll_rad = 0.0;                         // + = starboard down (IMU)
  std::optional<double> depth_m;                 // vehicle depth, + down (the offline centre's input)
  // Posterior covariance of the centre (level frame x, z), m^2, from the offline smoother; zero when
  // no smoother estimated it (the causal centre). The sections' uncertainties read it.
  Eigen::Matrix2d centre_cov_level_m2 = Eigen::Matrix2d::Zero();
  // The vehicle's mean acceleration since the previous ping, level frame (x starboard, z up), m/s^2,
  // from the IMU (level_acceleration.h); nullopt without one. The offline centre's motion input.
  std::optional<Eigen::Vector2d> accel_level_m_s2;
};

// A motion-compensated wall point: pipe frame (level, origin = the centre track's centre), m.
struct SectionPoint {
  Eigen::Vector2d pipe_m = Eigen::Vector2d::Zero();
  double station_m = 0.0;
  double t_s = 0.0;
  Eigen::Matrix2d centre_cov_m2 = Eigen::Matrix2d::Zero();  // the ping's centre_cov_level_m2
};

struct SectionBuilderOptions {
  static constexpr std::size_t kMaxPings = 1024;  // window capacity (a 360 deg turn at 1 grad step: 400)
  // Head rotation a window spans, rad. 2 pi = one full turn: every clock angle seen once. Longer
  // windows average more noise and smear the section along the pipe (station span = speed x turn time).
  // (0, 4 pi].
  double window_rad = 6.283185307179586;
  // Head rotation between two sections, rad: pi/2 gives four overlapping sections per turn, so
  // defect ends are located to a quarter of the helix pitch. (0, window_rad].
  double stride_rad = 1.5707963267948966;
  // Fewest wall points for a section: the larger of min_points and min_point_fraction of the window's
  // pings (so the bar follows the scan step: 20 of 40 pings at 9 deg, 10 of 20 at 18 deg); fewer is
  // TooFewPoints and the section is not fitted. A circle plus an ellipse have 5 parameters. >= 6; [0, 1].
  std::size_t min_points = 8;
  double min_point_fraction = 0.5;
  // Largest angular gap between neighbouring wall points about the centre: the larger of max_gap_rad
  // and max_gap_steps head steps (two pings missing in a row); wider is CoverageGap (no fit: an ellipse
  // through a wide hole is unconstrained). 30 deg = three missing 9 deg pings. (0, 2 pi]; >= 1.
  double max_gap_rad = 0.5235987755982988;
  double max_gap_steps = 3.0;
  // Largest fraction of the window's pings without a centre-track value before CentreTrackGap (points
  // without a centre are dropped: they cannot be compensated). [0, 1].
  double max_centre_gap_fraction = 0.2;
  // Two consecutive pings further apart than this are a TimeGap (the vehicle moved unseen). > 0.
  double max_ping_gap_s = 1.0;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, SectionBuilderOptions& o) {
  v("window_rad", o.window_rad);
  v("stride_rad", o.stride_rad);
  v("min_points", o.min_points);
  v("min_point_fraction", o.min_point_fraction);
  v("max_gap_rad", o.max_gap_rad);
  v("max_gap_steps", o.max_gap_steps);
  v("max_centre_gap_fraction", o.max_centre_gap_fraction);
  v("max_ping_gap_s", o.max_ping_gap_s);
}

std::vector<std::string> validate(const SectionBuilderOptions& options);  // empty = valid

struct Section {
  std::size_t index = 0;         // 0, 1, ... in emission order
  double station_m = 0.0;        // mean station of the points (or of the pings without points)
  double station_start_m = 0.0;  // min / max station over the window's pings
  double station_end_m = 0.0;
  double t_start_s = 0.0;
  double t_end_s = 0.0;
  std::size_t pings = 0;  // in the window
  std::size_t pings_without_range = 0;
  std::size_t pings_without_centre = 0;
  double max_gap_rad = 0.0;  // largest angular gap between points about the track centre
  double step_rad = 0.0;     // mean head step between the window's pings
  SectionFlags flags = 0;    // builder's flags (0 = nothing against it yet)
  std::size_t point_count = 0;
  std::array<SectionPoint, SectionBuilderOptions::kMaxPings> points{};
  bool usable() const { return flags == 0; }
};

// Everything the builder remembers between pings: the window's pings (a ring) and the head rotation
// so far. A plain value (about 100 KB, no heap); state() and restore() for playback seeks.
struct SectionBuilderState {
  std::array<SectionPing, SectionBuilderOptions::kMaxPings> ring{};
  std::array<double, SectionBuilderOptions::kMaxPings> rotation{};  // cumulative head rotation per ping
  std::size_t head = 0, count = 0;
  double cumulative_rad = 0.0, last_emit_rad = 0.0;
  std::optional<double> last_clock_rad;
  bool emitted_any = false;
  std::size_t next_index = 0;
};

class SectionBuilder {
 public:
  explicit SectionBuilder(const SectionBuilderOptions& options = {});  // throws std::invalid_argument
  void reset();
  // Add one ping; returns true when a section is ready (read it with section(); valid until the next
  // add()). The first section comes once a full window has been seen.
  bool add(const SectionPing& ping);
  const Section& section() const { return section_; }
  const SectionBuilderState& state() const { return state_; }
  void restore(const SectionBuilderState& state) { state_ = state; }
  const SectionBuilderOptions& options() const { return options_; }

 private:
  void build();
  SectionBuilderOptions options_;
  SectionBuilderState state_;
  std::array<AngleOrder, SectionBuilderOptions::kMaxPings> scratch_{};
  Section section_;
};

// Largest angular gap (rad) between the directions of `points` seen from `centre_m` (2 pi if < 2).
// `scratch` must hold `count` entries. Allocation-free (angular_gap.h).
double max_angular_gap_rad(const SectionPoint* points, std::size_t count, const Eigen::Vector2d& centre_m,
                           AngleOrder* scratch);

}  // namespace pipescan::core
