#include "pipescan/sim/pipe_model.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "detail/option_text.h"
#include "pipescan/core/options_check.h"

namespace pipescan::sim {

namespace {

constexpr double kPi = std::numbers::pi;

// Smootherstep (C2) on [0, 1]: ramps that never kink the wall, so normals stay continuous.
double smootherstep(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (u * (u * 6.0 - 15.0) + 10.0);
}

// 0 outside [start, end], 1 in the middle, smooth ramps of length ramp at both ends.
double plateau(double s, double start, double end, double ramp) {
  if (s <= start || s >= end) return 0.0;
  if (ramp <= 0.0) return 1.0;
  return std::min(smootherstep((s - start) / ramp), smootherstep((end - s) / ramp));
}

double raised_cosine(double u, double full_width) {
  if (std::abs(u) >= 0.5 * full_width) return 0.0;
  return 0.5 * (1.0 + std::cos(2.0 * kPi * u / full_width));
}

double wrap_pi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  return a - kPi;
}

// Marching step as a fraction of |implicit|: the implicit function is the radial gap, which
// over-estimates the true distance by at most the wall's slope factor; 0.5 is safe for slopes
// up to 1.7 (a dent as deep as its angular half-width).
constexpr double kMarchFraction = 0.5;
constexpr double kMinStep_m = 2e-4;
constexpr double kMaxStep_m = 0.02;
constexpr double kBisectionTolerance_m = 1e-7;
constexpr double kNormalStep_m = 1e-5;

}  // namespace

double clock_to_rad(double clock_h) { return clock_h * kPi / 6.0; }

double rad_to_clock(double clock_rad) {
  double h = std::fmod(clock_rad * 6.0 / kPi, 12.0);
  if (h < 0.0) h += 12.0;
  return h == 0.0 ? 12.0 : h;
}

std::string to_string(DefectType type) {
  switch (type) {
    case DefectType::Dent:
      return "dent";
    case DefectType::Constriction:
      return "constriction";
    case DefectType::Ellipse:
      return "ellipse";
    case DefectType::Corrugation:
      return "corrugation";
    case DefectType::Bend:
      return "bend";
    case DefectType::Deposit:
      return "deposit";
  }
  return "unknown";
}

bool parse(std::string_view text, DefectType& type) {
  for (DefectType t : {DefectType::Dent, DefectType::Constriction, DefectType::Ellipse,
                       DefectType::Corrugation, DefectType::Bend, DefectType::Deposit}) {
    if (text == to_string(t)) {
      type = t;
      return true;
    }
  }
  return false;
}

std::vector<std::string> validate(const PipeOptions& o) {
  using detail::rule;
  std::vector<std::string> e;
  if (!(o.radius_m > 0.0)) e.push_back(rule("PipeOptions::radius_m", o.radius_m, "must be > 0"));
  if (!(o.length_m > 0.0)) e.push_back(rule("PipeOptions::length_m", o.length_m, "must be > 0"));
  if (!(std::abs(o.drift_lateral_m_per_m) <= 0.1))
    e.push_back(rule("PipeOptions::drift_lateral_m_per_m", o.drift_lateral_m_per_m, "must be within +-0.1"));
  if (!(std::abs(o.drift_vertical_m_per_m) <= 0.1))
    e.push_back(
        rule("PipeOptions::drift_vertical_m_per_m", o.drift_vertical_m_per_m, "must be within +-0.1"));
  for (std::size_t i = 0; i < o.dent.size(); ++i) {
    const DentOptions& d = o.dent[i];
    const std::string p = "DentOptions[" + std::to_string(i) + "]::";
    if (!(d.depth_m > 0.0 && d.depth_m < 0.8 * o.radius_m))
      e.push_back(rule(p + "depth_m", d.depth_m, "must be in (0, 0.8 * radius_m)"));
    if (!(d.axial_width_m > 0.0)) e.push_back(rule(p + "axial_width_m", d.axial_width_m, "must be > 0"));
    if (!(d.angular_width_rad > 0.0 && d.angular_width_rad <= 2.0 * kPi))
      e.push_back(rule(p + "angular_width_rad", d.angular_width_rad, "must be in (0, 2*pi]"));
    if (!(d.clock_h >= 0.0 && d.clock_h <= 12.0))
      e.push_back(rule(p + "clock_h", d.clock_h, "must be in [0, 12]"));
  }
  for (std::size_t i = 0; i < o.constriction.size(); ++i) {
    const ConstrictionOptions& c = o.constriction[i];
    const std::string p = "ConstrictionOptions[" + std::to_string(i) + "]::";
    if (!(c.end_m > c.start_m)) e.push_back(rule(p + "end_m", c.end_m, "must be > start_m"));
    if (!(c.ramp_m >= 0.0 && c.ramp_m <= 0.5 * (c.end_m - c.start_m)))
      e.push_back(rule(p + "ramp_m", c.ramp_m, "must be in [0, (end_m - start_m) / 2]"));
    if (!(c.radius_loss_fraction > 0.0 && c.radius_loss_fraction <= 0.9))
      e.push_back(rule(p + "radius_loss_fraction", c.radius_loss_fraction, "must be in (0, 0.9]"));
  }
  for (std::size_t i = 0; i < o.ellipse.size(); ++i) {
    const EllipseOptions& c = o.ellipse[i];
    const std::string p = "EllipseOptions[" + std::to_string(i) + "]::";
    if (!(c.end_m > c.start_m)) e.push_back(rule(p + "end_m", c.end_m, "must be > start_m"));
    if (!(c.ramp_m >= 0.0 && c.ramp_m <= 0.5 * (c.end_m - c.start_m)))
      e.push_back(rule(p + "ramp_m", c.ramp_m, "must be in [0, (end_m - start_m) / 2]"));
    if (!(c.aspect_ratio >= 1.0 && c.aspect_ratio <= 3.0))
      e.push_back(rule(p + "aspect_ratio", c.aspect_ratio, "must be in [1, 3]"));
    if (!(c.major_axis_clock_h >= 0.0 && c.major_axis_clock_h <= 12.0))
      e.push_back(rule(p + "major_axis_clock_h", c.major_axis_clock_h, "must be in [0, 12]"));
  }
  for (std::size_t i = 0; i < o.corrugation.size(); ++i) {
    const CorrugationOptions& c = o.corrugation[i];
    const std::string p = "CorrugationOptions[" + std::to_string(i) + "]::";
    if (!(c.end_m > c.start_m)) e.push_back(rule(p + "end_m", c.end_m, "must be > start_m"));
    if (!(c.amplitude_m > 0.0 && c.amplitude_m < 0.3 * o.radius_m))
      e.push_back(rule(p + "amplitude_m", c.amplitude_m, "must be in (0, 0.3 * radius_m)"));
    // The marcher's step bound needs the ripple slope 2*pi*A/pitch below ~1.5.
    if (!(c.pitch_m > 0.0 && 2.0 * kPi * c.amplitude_m / c.pitch_m <= 1.5))
      e.push_back(rule(p + "pitch_m", c.pitch_m, "must be > 0 with 2*pi*amplitude_m/pitch_m <= 1.5"));
  }
  for (std::size_t i = 0; i < o.bend.size(); ++i) {
    const BendOptions& b = o.bend[i];
    const std::string p = "BendOptions[" + std::to_string(i) + "]::";
    if (!(b.end_m > b.start_m)) {
      e.push_back(rule(p + "end_m", b.end_m, "must be > start_m"));
      continue;
    }
    // Smootherstep peaks at slope 1.875 * offset / length; keep it gentle (< 0.06).
    const double slope = 1.875 * std::hypot(b.lateral_offset_m, b.vertical_offset_m) / (b.end_m - b.start_m);
    if (!(slope <= 0.06))
      e.push_back(rule(p + "lateral_offset_m", b.lateral_offset_m,
                       "bend too sharp: 1.875 * offset / (end_m - start_m) must be <= 0.06"));
  }
  for (std::size_t i = 0; i < o.deposit.size(); ++i) {
    const DepositOptions& d = o.deposit[i];
    const std::string p = "DepositOptions[" + std::to_string(i) + "]::";
    if (!(d.end_m > d.start_m)) e.push_back(rule(p + "end_m", d.end_m, "must be > start_m"));
    if (!(d.ramp_m >= 0.0 && d.ramp_m <= 0.5 * (d.end_m - d.start_m)))
      e.push_back(rule(p + "ramp_m", d.ramp_m, "must be in [0, (end_m - start_m) / 2]"));
    if (!(d.height_m > 0.0 && d.height_m < o.radius_m))
      e.push_back(rule(p + "height_m", d.height_m, "must be in (0, radius_m)"));
  }
  return e;
}

PipeModel::PipeModel(const PipeOptions& options) : options_(options) {
  const std::vector<std::string> errors = validate(options);
  core::detail::throw_if_invalid(errors);
  for (const DentOptions& d : options_.dent)
    defects_.push_back({DefectType::Dent, d.station_m - 0.5 * d.axial_width_m,
                        d.station_m + 0.5 * d.axial_width_m, d.depth_m, d.clock_h});
  for (const ConstrictionOptions& c : options_.constriction)
    defects_.push_back({DefectType::Constriction, c.start_m, c.end_m, c.radius_loss_fraction, std::nullopt});
  for (const EllipseOptions& c : options_.ellipse)
    defects_.push_back({DefectType::Ellipse, c.start_m, c.end_m, c.aspect_ratio, c.major_axis_clock_h});
  for (const CorrugationOptions& c : options_.corrugation)
    defects_.push_back({DefectType::Corrugation, c.start_m, std::min(c.end_m, options_.length_m),
                        c.amplitude_m, std::nullopt});
  for (const BendOptions& b : options_.bend) {
    std::optional<double> clock;
    if (b.lateral_offset_m != 0.0 || b.vertical_offset_m != 0.0)
      clock = rad_to_clock(std::atan2(b.lateral_offset_m, b.vertical_offset_m));
    defects_.push_back(
        {DefectType::Bend, b.start_m, b.end_m, std::hypot(b.lateral_offset_m, b.vertical_offset_m), clock});
  }
  for (const DepositOptions& d : options_.deposit)
    defects_.push_back({DefectType::Deposit, d.start_m, d.end_m, d.height_m, 6.0});
  std::stable_sort(defects_.begin(), defects_.end(),
                   [](const Defect& a, const Defect& b) { return a.start_m < b.start_m; });
}

double PipeModel::wall_radius_m(double s, double clock_rad) const {
  const double r = pipe_radius_m(s, clock_rad);
  const double h = deposit_height_m(s);
  const double down = -std::cos(clock_rad);  // the direction's downward component
  if (h <= 0.0 || down <= 0.0) return r;
  // The top is level, h above the lowest wall point (6 o'clock's radius below the axis).
  const double top_below_axis_m = pipe_radius_m(s, kPi) - h;
  return std::min(r, top_below_axis_m / down);
}

double PipeModel::deposit_height_m(double s) const {
  double h = 0.0;
  for (const DepositOptions& d : options_.deposit)
    h = std::max(h, d.height_m * plateau(s, d.start_m, d.end_m, d.ramp_m));
  return h;
}

double PipeModel::pipe_radius_m(double s, double clock_rad) const {
  double r = options_.radius_m;
  for (const EllipseOptions& c : options_.ellipse) {
    const double w = plateau(s, c.start_m, c.end_m, c.ramp_m);
    if (w <= 0.0) continue;
    const double k = 1.0 + (c.aspect_ratio - 1.0) * w;
    const double phi = clock_rad - clock_to_rad(c.major_axis_clock_h);
    const double cp = std::cos(phi), sp = std::sin(phi);
    // Ellipse with a = r*sqrt(k), b = r/sqrt(k) (same area) in polar form about its centre.
    r /= std::sqrt(cp * cp / k + k * sp * sp);
  }
  for (const ConstrictionOptions& c : options_.constriction)
    r *= 1.0 - c.radius_loss_fraction * plateau(s, c.start_m, c.end_m, c.ramp_m);
  for (const CorrugationOptions& c : options_.corrugation) {
    const double w = plateau(s, c.start_m, c.end_m, 0.5 * c.pitch_m);
    if (w > 0.0) r += w * c.amplitude_m * std::sin(2.0 * kPi * s / c.pitch_m);
  }
  for (const DentOptions& d : options_.dent) {
    const double ga = raised_cosine(s - d.station_m, d.axial_width_m);
    if (ga <= 0.0) continue;
    r -= d.depth_m * ga * raised_cosine(wrap_pi(clock_rad - clock_to_rad(d.clock_h)), d.angular_width_rad);
  }
  return r;
}

Eigen::Vector2d PipeModel::centreline_m(double s) const {
  Eigen::Vector2d c(options_.drift_lateral_m_per_m * s, options_.drift_vertical_m_per_m * s);
  for (const BendOptions& b : options_.bend) {
    const double w = smootherstep((s - b.start_m) / (b.end_m - b.start_m));
    c += w * Eigen::Vector2d(b.lateral_offset_m, b.vertical_offset_m);
  }
  return c;
}

Eigen::Vector3d PipeModel::centre_world_m(double s) const {
  const Eigen::Vector2d c = centreline_m(s);
  return {c.x(), s, c.y()};
}

double PipeModel::implicit_m(const Eigen::Vector3d& p) const {
  // Past an open end, water: as far from a wall as the pipe's radius, so the ray march strides on.
  if (options_.open_far_end && p.y() > options_.length_m) return -options_.radius_m;
  const Eigen::Vector2d c = centreline_m(p.y());
  const double dx = p.x() - c.x();
  const double dz = p.z() - c.y();
  return std::hypot(dx, dz) - wall_radius_m(p.y(), std::atan2(dx, dz));
}

Eigen::Vector3d PipeModel::normal_at(const Eigen::Vector3d& p) const {
  Eigen::Vector3d g;
  for (int k = 0; k < 3; ++k) {
    Eigen::Vector3d a = p, b = p;
    a[k] += kNormalStep_m;
    b[k] -= kNormalStep_m;
    g[k] = implicit_m(a) - implicit_m(b);
  }
  const double n = g.norm();
  return n > 0.0 ? Eigen::Vector3d(g / n) : Eigen::Vector3d::UnitX();
}

std::optional<RayHit> PipeModel::intersect(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                           double max_range_m, double min_range_m) const {
  const double len = direction.norm();
  if (!(len > 0.0) || !(max_range_m > min_range_m)) return std::nullopt;
  const Eigen::Vector3d u = direction / len;
  double t = std::max(0.0, min_range_m);
  double f = implicit_m(origin + t * u);
  if (f >= 0.0) return std::nullopt;
  while (t < max_range_m) {
    const double step = std::clamp(kMarchFraction * -f, kMinStep_m, kMaxStep_m);
    const double t_next = std::min(t + step, max_range_m);
    const double f_next = implicit_m(origin + t_next * u);
    if (f_next >= 0.0) {
      double lo = t, hi = t_next;
      while (hi - lo > kBisectionTolerance_m) {
        const double mid = 0.5 * (lo + hi);
        (implicit_m(origin + mid * u) < 0.0 ? lo : hi) = mid;
      }
      RayHit hit;
      hit.range_m = 0.5 * (lo + hi);
      hit.point_m = origin + hit.range_m * u;
      hit.normal = normal_at(hit.point_m);
      return hit;
    }
    t = t_next;
    f = f_next;
  }
  return std::nullopt;
}

}  // namespace pipescan::sim
