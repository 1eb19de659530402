#pragma once
// Pipe centre from two wall points and the known radius (paper: "Geometric Centers from Two Sonar
// Points", Eq. (1)-(3) and Step 4 a-b). In: the Ping1D and Ping360 wall points in the body cross-section
// frame (m; x starboard, z up), radius r (m). Out: both candidates and the selected one, with a status
// for the degenerate cases (coincident points, chord longer than 2r, near-colinear beams). Pure,
// allocation-free, thread-safe. Differences: the half-chord is written (x_a, z_a) = (p_360 - p_D)/2 as the
// construction needs (the paper's x_a/z_a slip); a chord up to 2r + max_chord_excess_m is clamped (b = 0).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace pipescan::core {

struct TwoPointCentreOptions {
  // r: pipe radius, m. 0.23 m for the paper's 46 cm pipe. > 0.
  double radius_m = 0.23;
  // Chords shorter than this are Coincident: the perpendicular bisector is undefined and the noise of
  // the points swamps its direction. Raise it with noisier ranges. >= 0.
  double min_chord_m = 0.01;
  // Noise can push a chord a little past the diameter 2r (beams ~180 deg apart). Up to 2r + this the
  // chord is clamped (b = 0, chord_clamped set); longer ones are ChordTooLong (no centre): a range that
  // far off is a bad return, not noise. 0.1 m is 2.5x the paper's simulated noise bound. >= 0.
  double max_chord_excess_m = 0.1;
  // near_colinear is set when the beam separation is within this of 0 or 180 deg (Fig. "stability"):
  // the centre is then poorly constrained across the chord. Reporting only; it rejects nothing. [0, 90].
  double colinear_threshold_deg = 10.0;
};

// Empty when valid; otherwise one "TwoPointCentreOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const TwoPointCentreOptions& options);

enum class TwoPointStatus {
  Ok,            // candidates and the selected centre are set
  Coincident,    // the points are closer than min_chord_m: no bisector
  ChordTooLong,  // the points are more than 2r + max_chord_excess_m apart: not both on this pipe
  NonFinite,     // an input coordinate is not finite
};

// Which rule of Step 4 picked the centre.
enum class CentreSelection {
  None,             // status != Ok
  InsideTest,       // exactly one candidate has ||c|| < r (Step 4a)
  NearestPrevious,  // both or neither pass; the one nearer the previous estimate (Step 4b)
  NearestRobot,     // both or neither pass and no previous estimate: the one nearer the robot (ours)
};

std::string_view to_string(TwoPointStatus status);
std::string_view to_string(CentreSelection selection);

struct TwoPointCentre {
  TwoPointStatus status = TwoPointStatus::NonFinite;
  CentreSelection selection = CentreSelection::None;
  // c1 = mid + b n, c2 = mid - b n with n = (z_a, -x_a)/a (Eq. centers); set when status == Ok.
  std::array<Eigen::Vector2d, 2> candidates_body_m{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  // Index into candidates_body_m of the chosen one (0 = c1, 1 = c2); meaningful when status == Ok.
  std::uint8_t selected_index = 0;
  // The chosen candidate; empty unless status == Ok.
  std::optional<Eigen::Vector2d> centre_body_m;
  double half_chord_m = 0.0;  // a
  double offset_m = 0.0;      // b = sqrt(r^2 - a^2), 0 when clamped
  // theta = angle(p_D, 0, p_360), clockwise from p_D seen from behind, [0, 2 pi) (beam_covariance.h).
  double beam_separation_rad = 0.0;
  bool chord_clamped = false;  // 2a > 2r through noise; b set to 0
  bool near_colinear = false;  // theta within colinear_threshold_deg of 0, 180 or 360 deg

  bool ok() const { return status == TwoPointStatus::Ok; }
};

// The paper's construction and selection. previous_centre_body_m is the filter's last (predicted) centre;
// without it a tie goes to the candidate nearer the robot (the origin).
TwoPointCentre solve_two_point_centre(
    const Eigen::Vector2d& wall_down_body_m, const Eigen::Vector2d& wall_sweep_body_m,
    const TwoPointCentreOptions& options,
    const std::optional<Eigen::Vector2d>& previous_centre_body_m = std::nullopt);

}  // namespace pipescan::core
