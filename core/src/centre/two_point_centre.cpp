#include "pipescan/core/centre/two_point_centre.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "pipescan/core/centre/beam_covariance.h"
#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;

}  // namespace

std::vector<std::string> validate(const TwoPointCentreOptions& options) {
  std::vector<std::string> errors;
  if (!(options.radius_m > 0.0) || !std::isfinite(options.radius_m))
    add_error(errors, "TwoPointCentreOptions", "radius_m", options.radius_m, "must be finite and > 0");
  if (!(options.min_chord_m >= 0.0) || !std::isfinite(options.min_chord_m))
    add_error(errors, "TwoPointCentreOptions", "min_chord_m", options.min_chord_m, "must be finite and >= 0");
  if (!(options.max_chord_excess_m >= 0.0) || !std::isfinite(options.max_chord_excess_m))
    add_error(errors, "TwoPointCentreOptions", "max_chord_excess_m", options.max_chord_excess_m,
              "must be finite and >= 0");
  if (!(options.colinear_threshold_deg >= 0.0 && options.colinear_threshold_deg <= 90.0))
    add_error(errors, "TwoPointCentreOptions", "colinear_threshold_deg", options.colinear_threshold_deg,
              "must be in [0, 90]");
  return errors;
}

std::string_view to_string(TwoPointStatus status) {
  switch (status) {
    case TwoPointStatus::Ok:
      return "ok";
    case TwoPointStatus::Coincident:
      return "coincident";
    case TwoPointStatus::ChordTooLong:
      return "chord_too_long";
    case TwoPointStatus::NonFinite:
      return "non_finite";
  }
  return "unknown";
}

std::string_view to_string(CentreSelection selection) {
  switch (selection) {
    case CentreSelection::None:
      return "none";
    case CentreSelection::InsideTest:
      return "inside_test";
    case CentreSelection::NearestPrevious:
      return "nearest_previous";
    case CentreSelection::NearestRobot:
      return "nearest_robot";
  }
  return "unknown";
}

TwoPointCentre solve_two_point_centre(const Eigen::Vector2d& wall_down_body_m,
                                      const Eigen::Vector2d& wall_sweep_body_m,
                                      const TwoPointCentreOptions& options,
                                      const std::optional<Eigen::Vector2d>& previous_centre_body_m) {
  TwoPointCentre out;
  if (!wall_down_body_m.allFinite() || !wall_sweep_body_m.allFinite()) return out;
  const double r = options.radius_m;

  out.beam_separation_rad = beam_separation_rad(wall_down_body_m, wall_sweep_body_m);
  const double theta = out.beam_separation_rad;
  const double colinear = options.colinear_threshold_deg * std::numbers::pi / 180.0;
  out.near_colinear = theta < colinear || std::abs(theta - std::numbers::pi) < colinear ||
                      theta > 2.0 * std::numbers::pi - colinear;

  // Eq. (1)-(2): half-chord (x_a, z_a) and midpoint.
  const Eigen::Vector2d half = 0.5 * (wall_sweep_body_m - wall_down_body_m);
  const Eigen::Vector2d mid = wall_down_body_m + half;
  const double a = half.norm();
  out.half_chord_m = a;
  if (2.0 * a < options.min_chord_m || a == 0.0) {
    out.status = TwoPointStatus::Coincident;
    return out;
  }
  if (a > r) {
    if (2.0 * (a - r) > options.max_chord_excess_m) {
      out.status = TwoPointStatus::ChordTooLong;
      return out;
    }
    out.chord_clamped = true;
  }
  const double b = out.chord_clamped ? 0.0 : std::sqrt(r * r - a * a);
  out.offset_m = b;

  // Eq. (3): the unit perpendicular (z_a, -x_a)/a scaled by b.
  const Eigen::Vector2d normal(half.y() / a, -half.x() / a);
  out.candidates_body_m[0] = mid + b * normal;
  out.candidates_body_m[1] = mid - b * normal;
  out.status = TwoPointStatus::Ok;

  // Step 4a: inside test ||c_i|| < r (the robot is the origin).
  const bool inside0 = out.candidates_body_m[0].norm() < r;
  const bool inside1 = out.candidates_body_m[1].norm() < r;
  if (inside0 != inside1) {
    out.selection = CentreSelection::InsideTest;
    out.selected_index = inside0 ? 0 : 1;
  } else {
    // Step 4b: nearest the previous estimate; without one, nearest the robot.
    const Eigen::Vector2d reference =
        previous_centre_body_m.has_value() && previous_centre_body_m->allFinite() ? *previous_centre_body_m
                                                                                  : Eigen::Vector2d::Zero();
    out.selection = previous_centre_body_m.has_value() && previous_centre_body_m->allFinite()
                        ? CentreSelection::NearestPrevious
                        : CentreSelection::NearestRobot;
    const double d0 = (out.candidates_body_m[0] - reference).squaredNorm();
    const double d1 = (out.candidates_body_m[1] - reference).squaredNorm();
    out.selected_index = d1 < d0 ? 1 : 0;
  }
  out.centre_body_m = out.candidates_body_m[out.selected_index];
  return out;
}

}  // namespace pipescan::core
