#include "pipescan/core/inspect/section_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "fit_statistics.h"
#include "harmonics.h"
#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;
using detail::clock_of;
using detail::kTwoPi;
using detail::median;
using detail::robust_scale;
using detail::tukey;
// Ridge on the taper g (m/m), as if the window spanned 1 cm of station: keeps g defined when the
// vehicle hovers, and negligible once it moves a few centimetres per turn.
constexpr double kTaperRidge_m2 = 1e-4;
// A taper is applied when it exceeds this many of its standard errors (3: 0.3 % of straight, round
// sections get one by chance).
constexpr double kTaperSignificance = 3.0;
// An ellipse has five parameters: six points are the fewest that over-determine it.
constexpr std::size_t kMinEllipsePoints = 6;
// A dent's run left out of the shape covers less than a third of the points (a wider one is the shape).
constexpr std::size_t kDentMaxShareDivisor = 3;
// A believable ellipse against the circle's radius r, bounds far outside any real deformation:
// past them the IRLS weights have lost the wall, and the previous iterate is kept.
constexpr double kMinSemiMinorFraction = 0.2;    // semi-minor axis >= 0.2 r
constexpr double kMaxSemiMajorFraction = 2.0;    // semi-major axis <= 2 r
constexpr double kMaxCentreShiftFraction = 0.5;  // centre within 0.5 r of the circle's
// |det| of the conic's quadratic part below this: no unique centre (a parabola), so no ellipse.
constexpr double kSingularConicDeterminant = 1e-300;
// Noise part of E[(a - b)^2]: 16 sigma^2 / N (axis_diameters).
constexpr double kAxisNoiseFactor = 16.0;

constexpr std::pair<std::string_view, std::string_view> kConventions[] = {
    {"station_m", "mean station of the section's wall points (StationSource named in the output)"},
    {"d_mean_m", "2 x mean of the radial profile over equal angle bins about the fitted centre"},
    {"d_min_m",
     "minor axis 2b of the direct least-squares ellipse (Fitzgibbon/Halir-Flusser); opposite-bin caliper if "
     "no ellipse"},
    {"d_max_m", "major axis 2a of the same ellipse; opposite-bin caliper if no ellipse"},
    {"d_min_caliper_m", "min over k of r_k + r_(k + bins/2) (through the fitted centre)"},
    {"d_horizontal_m", "r(3 o'clock) + r(9 o'clock), each the mean of 3 bins"},
    {"d_vertical_m", "r(12 o'clock) + r(6 o'clock), each the mean of 3 bins"},
    {"ovality_pct", "ASTM F1216 X1.1: q = 100 max(D_mean - D_min, D_max - D_mean) / D_mean"},
    {"out_of_roundness_pct", "ISO 3162 / DNV-OS-F101: 100 (D_max - D_min) / D_nominal"},
    {"deflection_pct", "100 (D_base - D_min) / D_base (flexible-pipe deflection; D_base in base_source)"},
    {"area_m2", "shoelace area of the radial-profile polygon: 1/2 sum r_k r_(k+1) sin(2 pi / bins)"},
    {"area_loss_pct",
     "100 (A_base - A) / A_base, A_base the same polygon area of the base (PACP % area lost)"},
    {"deviation_m",
     "r_k - D_base / 2 per bin, signed, negative = inward; bin 0 at 12 o'clock, clockwise looking down the "
     "pipe"},
    {"local_deviation_m", "r_k - ellipse radius at the bin's clock angle (the section's own shape removed)"},
    {"clock", "clock hour 1..12 looking down the pipe (direction of travel), 12 = up, 3 = starboard"},
    {"*_sd",
     "standard uncertainty (1 sigma) of the figure: fit noise and the centre's posterior, propagated "
     "through harmonics 0..2 of the profile (docs/inspection.md, \"Uncertainty\")"},
};
}  // namespace

std::vector<std::string> validate(const SectionFitOptions& o) {
  std::vector<std::string> e;
  if (!(o.dent_exclusion_sigmas > 0.0 && std::isfinite(o.dent_exclusion_sigmas)))
    add_error(e, "SectionFitOptions", "dent_exclusion_sigmas", o.dent_exclusion_sigmas,
              "must be finite and > 0");
  if (!(o.dent_edge_sigmas > 0.0 && o.dent_edge_sigmas <= o.dent_exclusion_sigmas))
    add_error(e, "SectionFitOptions", "dent_edge_sigmas", o.dent_edge_sigmas,
              "must be in (0, dent_exclusion_sigmas]");
  if (!(o.bins >= 8 && o.bins <= SectionFitOptions::kMaxBins && o.bins % 4 == 0))
    add_error(e, "SectionFitOptions", "bins", o.bins, "must be a multiple of 4 in [8, kMaxBins]");
  if (o.nominal_diameter_m && !(*o.nominal_diameter_m > 0.0))
    add_error(e, "SectionFitOptions", "nominal_diameter_m", *o.nominal_diameter_m, "must be > 0");
  if (!(o.max_radius_error_fraction > 0.0))
    add_error(e, "SectionFitOptions", "max_radius_error_fraction", o.max_radius_error_fraction,
              "must be > 0");
  if (!(o.tukey_c > 0.0)) add_error(e, "SectionFitOptions", "tukey_c", o.tukey_c, "must be > 0");
  if (!(o.residual_scale_floor_m > 0.0))
    add_error(e, "SectionFitOptions", "residual_scale_floor_m", o.residual_scale_floor_m, "must be > 0");
  if (!(o.gross_outlier_fraction > 0.0 && o.gross_outlier_fraction <= 1.0))
    add_error(e, "SectionFitOptions", "gross_outlier_fraction", o.gross_outlier_fraction,
              "must be in (0, 1]");
  if (!(o.iterations >= 1 && o.iterations <= 50))
    add_error(e, "SectionFitOptions", "iterations", o.iterations, "must be in [1, 50]");
  if (!(std::isfinite(o.convergence_m) && o.convergence_m >= 0.0))
    add_error(e, "SectionFitOptions", "convergence_m", o.convergence_m, "must be finite and >= 0");
  if (!(o.inward_support_points >= 1 && o.inward_support_points <= 16))
    add_error(e, "SectionFitOptions", "inward_support_points", o.inward_support_points, "must be in [1, 16]");
  if (!(o.max_residual_fraction > 0.0))
    add_error(e, "SectionFitOptions", "max_residual_fraction", o.max_residual_fraction, "must be > 0");
  if (!(o.min_inlier_fraction > 0.0 && o.min_inlier_fraction <= 1.0))
    add_error(e, "SectionFitOptions", "min_inlier_fraction", o.min_inlier_fraction, "must be in (0, 1]");
  if (!(o.deposit_sector_half_angle_rad > 0.0 && o.deposit_sector_half_angle_rad < 0.5 * std::numbers::pi))
    add_error(e, "SectionFitOptions", "deposit_sector_half_angle_rad", o.deposit_sector_half_angle_rad,
              "must be in (0, pi / 2)");
  if (!(o.deposit_min_points >= 3))
    add_error(e, "SectionFitOptions", "deposit_min_points", o.deposit_min_points, "must be >= 3");
  if (!(o.deposit_flatness_sigmas > 0.0))
    add_error(e, "SectionFitOptions", "deposit_flatness_sigmas", o.deposit_flatness_sigmas, "must be > 0");
  if (!(o.deposit_min_cover > 0.0 && o.deposit_min_cover <= 1.0))
    add_error(e, "SectionFitOptions", "deposit_min_cover", o.deposit_min_cover, "must be in (0, 1]");
  if (!(o.deposit_min_height_fraction > 0.0 && o.deposit_min_height_fraction < 1.0))
    add_error(e, "SectionFitOptions", "deposit_min_height_fraction", o.deposit_min_height_fraction,
              "must be in (0, 1)");
  if (!(o.deposit_min_height_sigmas >= 0.0))
    add_error(e, "SectionFitOptions", "deposit_min_height_sigmas", o.deposit_min_height_sigmas,
              "must be >= 0");
  return e;
}

std::string_view to_string(BaseSource source) {
  switch (source) {
    case BaseSource::None:
      return "none";
    case BaseSource::Nominal:
      return "nominal";
    case BaseSource::CleanSections:
      return "clean_sections";
    case BaseSource::Provisional:
      return "provisional";
  }
  return "unknown";
}

std::span<const std::pair<std::string_view, std::string_view>> section_conventions() { return kConventions; }

int clock_hour(double clock_rad) {
  double a = std::fmod(clock_rad, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  const int h = static_cast<int>(std::lround(a / kTwoPi * 12.0)) % 12;
  return h == 0 ? 12 : h;
}

double FittedEllipse::radius_at(double clock_rad) const {
  const double psi = clock_rad - major_clock_rad;
  const double c = std::cos(psi), s = std::sin(psi);
  const double a = semi_major_m, b = semi_minor_m;
  const double q = (b * c) * (b * c) + (a * s) * (a * s);
  return q > 0.0 ? a * b / std::sqrt(q) : 0.0;
}

Eigen::Vector2d FittedEllipse::major_axis() const {
  return {std::sin(major_clock_rad), std::cos(major_clock_rad)};
}

double FittedEllipse::radius_toward(const Eigen::Vector2d& d, const Eigen::Vector2d& axis) const {
  // cos and sin of the angle from the major axis, times |d|; the radius is scale-free in them.
  const double c = d.dot(axis), s = d.x() * axis.y() - d.y() * axis.x();
  const double a = semi_major_m, b = semi_minor_m;
  const double q = (b * c) * (b * c) + (a * s) * (a * s);
  return q > 0.0 ? a * b * d.norm() / std::sqrt(q) : 0.0;
}

std::optional<FittedEllipse> fit_ellipse_direct(const Eigen::Vector2d* p, const double* w, std::size_t n) {
  // Centre and scale the coordinates: the scatter matrix holds 4th powers, badly conditioned in metres
  // around an offset centre (Halir & Flusser's remark on normalisation).
  double wsum = 0.0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::size_t used = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double wi = w ? w[i] : 1.0;
    if (!(wi > 0.0)) continue;
    mean += wi * p[i];
    wsum += wi;
    ++used;
  }
  if (used < kMinEllipsePoints || !(wsum > 0.0)) return std::nullopt;
  mean /= wsum;
  double spread = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double wi = w ? w[i] : 1.0;
    if (wi > 0.0) spread += wi * (p[i] - mean).squaredNorm();
  }
  const double scale = std::sqrt(spread / wsum);
  if (!(scale > 0.0)) return std::nullopt;
  Eigen::Matrix3d s1 = Eigen::Matrix3d::Zero(), s2 = Eigen::Matrix3d::Zero(), s3 = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const double wi = w ? w[i] : 1.0;
    if (!(wi > 0.0)) continue;
    const Eigen::Vector2d q = (p[i] - mean) / scale;
    const Eigen::Vector3d d1(q.x() * q.x(), q.x() * q.y(), q.y() * q.y());
    const Eigen::Vector3d d2(q.x(), q.y(), 1.0);
    s1.noalias() += wi * d1 * d1.transpose();
    s2.noalias() += wi * d1 * d2.transpose();
    s3.noalias() += wi * d2 * d2.transpose();
  }
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(s3);
  if (!lu.isInvertible()) return std::nullopt;
  const Eigen::Matrix3d t = -lu.solve(s2.transpose());
  const Eigen::Matrix3d m = s1 + s2 * t;
  Eigen::Matrix3d mc;  // C1^-1 M, C1 = [[0, 0, 2], [0, -1, 0], [2, 0, 0]]
  mc.row(0) = m.row(2) / 2.0;
  mc.row(1) = -m.row(1);
  mc.row(2) = m.row(0) / 2.0;
  const Eigen::EigenSolver<Eigen::Matrix3d> eig(mc);
  if (eig.info() != Eigen::Success) return std::nullopt;
  std::optional<Eigen::Vector3d> a1;
  double best = 0.0;
  for (int k = 0; k < 3; ++k) {
    const Eigen::Vector3d v = eig.eigenvectors().col(k).real();
    const double cond = 4.0 * v(0) * v(2) - v(1) * v(1);
    if (cond > best) {  // exactly one eigenvector satisfies the ellipse constraint for a true ellipse
      best = cond;
      a1 = v;
    }
  }
  if (!a1) return std::nullopt;
  const Eigen::Vector3d a2 = t * *a1;
  const double A = (*a1)(0), B = (*a1)(1), C = (*a1)(2), D = a2(0), E = a2(1), F = a2(2);
  Eigen::Matrix2d h;
  h << 2.0 * A, B, B, 2.0 * C;
  if (std::abs(h.determinant()) < kSingularConicDeterminant) return std::nullopt;
  const Eigen::Vector2d c = h.inverse() * Eigen::Vector2d(-D, -E);
  const double f0 = F + 0.5 * (D * c.x() + E * c.y());
  Eigen::Matrix2d qm;
  qm << A, 0.5 * B, 0.5 * B, C;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> se(qm);
  const Eigen::Vector2d lambda = se.eigenvalues();
  const double s_0 = -f0 / lambda(0), s_1 = -f0 / lambda(1);
  if (!(s_0 > 0.0 && s_1 > 0.0) || !std::isfinite(s_0) || !std::isfinite(s_1)) return std::nullopt;
  const int major = s_0 >= s_1 ? 0 : 1;
  FittedEllipse e;
  e.centre_m = mean + scale * c;
  e.semi_major_m = scale * std::sqrt(std::max(s_0, s_1));
  e.semi_minor_m = scale * std::sqrt(std::min(s_0, s_1));
  const Eigen::Vector2d axis = se.eigenvectors().col(major);
  double clock = clock_of(axis);
  if (clock >= std::numbers::pi) clock -= std::numbers::pi;
  e.major_clock_rad = clock;
  return e;
}

void SectionFit::resize_bins(std::size_t n) {
  bins = n;
  for (auto* v : {&radius_m, &bin_station_m, &local_deviation_m, &deviation_m}) v->assign(n, 0.0);
}

namespace {

// A ratio's uncertainty: 100 (b - x) / b with x and b independent.
double loss_sd_pct(double x, double x_sd, double b, double b_sd) {
  if (!(b > 0.0)) return 0.0;
  return 100.0 / b * std::hypot(x_sd, x / b * b_sd);
}

void apply_base_uncertainty(SectionFit& f, const SectionBase& base) {
  f.sd.deflection_pct = loss_sd_pct(f.d_min_m, f.sd.d_min_m, base.diameter_m, base.diameter_sd_m);
  f.sd.area_loss_pct = loss_sd_pct(f.area_m2, f.sd.area_m2, base.area_m2, base.area_sd_m2);
  f.sd.max_inward_deviation_m = std::hypot(f.sd.profile_radius_m, 0.5 * base.diameter_sd_m);
}

// The deposit's height and the free area against the nominal section.
void apply_nominal_capacity(SectionFit& f, const SectionBase& base) {
  if (!(f.d_nominal_m > 0.0)) return;
  f.deposit_height_pct = 100.0 * f.deposit_height_m / f.d_nominal_m;
  f.sd.deposit_height_pct = 100.0 * f.sd.deposit_height_m / f.d_nominal_m;
  if (!(base.diameter_m > 0.0 && base.area_m2 > 0.0)) return;
  const double ratio = f.d_nominal_m / base.diameter_m;
  const double nominal_area_m2 = base.area_m2 * ratio * ratio;
  f.flow_area_pct = 100.0 * f.flow_area_m2 / nominal_area_m2;
  f.sd.flow_area_pct = 100.0 * std::hypot(f.sd.area_m2, f.sd.deposit_area_m2) / nominal_area_m2;
  f.deposit_area_pct = 100.0 * f.deposit_area_m2 / nominal_area_m2;
  f.sd.deposit_area_pct = 100.0 * f.sd.deposit_area_m2 / nominal_area_m2;
  f.capacity_loss_pct = 100.0 - f.flow_area_pct;
  f.sd.capacity_loss_pct = f.sd.flow_area_pct;
}

}  // namespace

void apply_base(SectionFit& f, const SectionBase& base, std::optional<double> nominal_diameter_m) {
  f.base = base;
  f.d_nominal_m = nominal_diameter_m.value_or(base.diameter_m);
  f.out_of_roundness_pct = f.deflection_pct = f.area_loss_pct = 0.0;
  f.sd.deflection_pct = f.sd.area_loss_pct = f.sd.max_inward_deviation_m = 0.0;
  f.deposit_height_pct = f.flow_area_pct = f.deposit_area_pct = f.capacity_loss_pct = 0.0;
  f.sd.deposit_height_pct = f.sd.flow_area_pct = f.sd.deposit_area_pct = f.sd.capacity_loss_pct = 0.0;
  f.max_inward_deviation_m = f.max_inward_clock_rad = 0.0;
  std::fill(f.deviation_m.begin(), f.deviation_m.end(), 0.0);
  if (!f.fitted) return;
  if (f.d_nominal_m > 0.0) f.out_of_roundness_pct = 100.0 * (f.d_max_m - f.d_min_m) / f.d_nominal_m;
  apply_nominal_capacity(f, base);
  if (!(base.diameter_m > 0.0)) return;
  f.deflection_pct = 100.0 * (base.diameter_m - f.d_min_m) / base.diameter_m;
  if (base.area_m2 > 0.0) f.area_loss_pct = 100.0 * (base.area_m2 - f.area_m2) / base.area_m2;
  apply_base_uncertainty(f, base);
  const double r_base = 0.5 * base.diameter_m;
  double worst = 0.0;
  for (std::size_t k = 0; k < f.bins; ++k) {
    f.deviation_m[k] = f.radius_m[k] - r_base;
    if (-f.deviation_m[k] > worst) {
      worst = -f.deviation_m[k];
      f.max_inward_clock_rad = kTwoPi * static_cast<double>(k) / static_cast<double>(f.bins);
    }
  }
  f.max_inward_deviation_m = worst;
}

SectionFitter::SectionFitter(const SectionFitOptions& options) : options_(options) {
  const auto errors = validate(options_);
  detail::throw_if_invalid(errors);
  bin_direction_.resize(options_.bins);
  for (std::size_t k = 0; k < options_.bins; ++k) {
    const double phi = kTwoPi * static_cast<double>(k) / static_cast<double>(options_.bins);
    bin_direction_[k] = {std::sin(phi), std::cos(phi)};
  }
}

namespace {

// Builder flags that leave a section unfitted (too little data to fit).
constexpr SectionFlags kNotFittedFlags = static_cast<SectionFlags>(SectionFlag::TooFewPoints) |
                                         static_cast<SectionFlags>(SectionFlag::CoverageGap) |
                                         static_cast<SectionFlags>(SectionFlag::CentreTrackGap) |
                                         static_cast<SectionFlags>(SectionFlag::TimeGap);

// The section's identity from the builder, with zeroed per-bin vectors.
SectionFit start_fit(const Section& section, std::size_t bins) {
  SectionFit result;
  result.index = section.index;
  result.station_m = section.station_m;
  result.station_start_m = section.station_start_m;
  result.station_end_m = section.station_end_m;
  result.t_start_s = section.t_start_s;
  result.t_end_s = section.t_end_s;
  result.points = section.point_count;
  result.flags = section.flags;
  result.resize_bins(bins);
  return result;
}

// Outside the believable bounds above (kMinSemiMinorFraction and the next two).
bool wild_ellipse(const FittedEllipse& e, const FittedCircle& circle) {
  const double radius = circle.radius_m;
  return e.semi_minor_m < kMinSemiMinorFraction * radius || e.semi_major_m > kMaxSemiMajorFraction * radius ||
         (e.centre_m - circle.centre_m).norm() > kMaxCentreShiftFraction * radius;
}

// The taper re-estimated from the weighted sums of the residuals r on ds_perp, applied only where it
// stands out of its own noise (sigma / sqrt(sum w ds_perp^2)): a noisy g would inject a sawtooth,
// i.e. false ovality, into a straight round pipe.
double significant_taper(double taper, double swd, double swdd, double sw, double sigma) {
  const double estimate = taper + swd / (swdd + kTaperRidge_m2 * sw);
  const double sigma_g = sigma / std::sqrt(swdd + kTaperRidge_m2 * sw);
  return std::abs(estimate) > kTaperSignificance * sigma_g ? estimate : 0.0;
}

// D_mean, the area, the calipers and the clock diameters from the resampled profile.
void profile_diameters(std::size_t bins, SectionFit& result) {
  const double dtheta = kTwoPi / static_cast<double>(bins);
  double sum_r = 0.0, area2 = 0.0;
  for (std::size_t k = 0; k < bins; ++k) {
    sum_r += result.radius_m[k];
    area2 += result.radius_m[k] * result.radius_m[(k + 1) % bins];
  }
  result.d_mean_m = 2.0 * sum_r / static_cast<double>(bins);
  result.area_m2 = 0.5 * area2 * std::sin(dtheta);
  const std::size_t half = bins / 2, quarter = bins / 4;
  result.d_min_caliper_m = std::numeric_limits<double>::infinity();
  result.d_max_caliper_m = 0.0;
  for (std::size_t k = 0; k < half; ++k) {
    const double d = result.radius_m[k] + result.radius_m[k + half];
    result.d_min_caliper_m = std::min(result.d_min_caliper_m, d);
    result.d_max_caliper_m = std::max(result.d_max_caliper_m, d);
  }
  auto around = [&](std::size_t k) {
    return (result.radius_m[(k + bins - 1) % bins] + result.radius_m[k] + result.radius_m[(k + 1) % bins]) /
           3.0;
  };
  result.d_vertical_m = around(0) + around(half);
  result.d_horizontal_m = around(quarter) + around(3 * quarter);
}

// D_min and D_max from the ellipse's axes (the calipers without one), then the ovality.
void axis_diameters(const std::optional<FittedEllipse>& ellipse, bool debias, SectionFit& result) {
  if (ellipse) {
    // Noise makes a - b positive even for a round pipe: with N points of radial noise sigma, each
    // component of the fitted second harmonic carries variance 2 sigma^2 / N, so E[(a - b)^2] =
    // (a - b)_true^2 + 16 sigma^2 / N. Remove that (Rice-style) and keep (a + b) / 2.
    double half_sum = ellipse->semi_major_m + ellipse->semi_minor_m;
    double diff = ellipse->semi_major_m - ellipse->semi_minor_m;
    if (debias && result.inliers > 0) {
      const double noise2 = kAxisNoiseFactor * result.residual_sigma_m * result.residual_sigma_m /
                            static_cast<double>(result.inliers);
      diff = std::sqrt(std::max(0.0, diff * diff - noise2));
    }
    result.d_min_m = half_sum - diff;
    result.d_max_m = half_sum + diff;
    result.minor_axis_clock_rad =
        std::fmod(ellipse->major_clock_rad + 0.5 * std::numbers::pi, std::numbers::pi);
  } else {
    result.d_min_m = result.d_min_caliper_m;
    result.d_max_m = result.d_max_caliper_m;
  }
  result.ovality_pct =
      100.0 * std::max(result.d_mean_m - result.d_min_m, result.d_max_m - result.d_mean_m) / result.d_mean_m;
}

}  // namespace

SectionFitter::Shape::Shape(const std::optional<FittedEllipse>& fitted, const FittedCircle& fallback)
    : ellipse(fitted),
      circle(fallback),
      centre_m(fitted ? fitted->centre_m : fallback.centre_m),
      major_axis(fitted ? fitted->major_axis() : Eigen::Vector2d::UnitY()) {}

double SectionFitter::Shape::radius_toward(const Eigen::Vector2d& direction) const {
  return ellipse ? ellipse->radius_toward(direction, major_axis) : circle.radius_m;
}

SectionFit SectionFitter::fit(const Section& section, const SectionBase& base) {
  SectionFit result = start_fit(section, options_.bins);
  const std::size_t point_count = section.point_count;
  for (std::size_t i = 0; i < point_count; ++i) residual_[i] = section.points[i].pipe_m.norm();
  result.points_median_radius_m =
      point_count > 0 ? median(residual_.data(), point_count, scratch_.data()) : 0.0;
  if ((section.flags & kNotFittedFlags) != 0 || point_count < kMinEllipsePoints) {
    if (point_count < kMinEllipsePoints) result.flags |= static_cast<SectionFlags>(SectionFlag::TooFewPoints);
    apply_base(result, base, options_.nominal_diameter_m);
    return result;
  }
  std::optional<ShapeFit> fitted = fit_without_features(section);
  if (!fitted) {
    result.flags |= static_cast<SectionFlags>(SectionFlag::FitFailed);
    apply_base(result, base, options_.nominal_diameter_m);
    return result;
  }
  const FittedCircle* circle = &fitted->circle;
  const EllipseFit& ellipse_fit = fitted->ellipse;
  result.circle = *circle;
  result.circle_rms_m = fitted->circle_rms_m;
  const Shape shape(ellipse_fit.ellipse, *circle);
  result.taper = ellipse_fit.taper;
  result.ellipse_ok = shape.ellipse.has_value();
  if (shape.ellipse) result.ellipse = *shape.ellipse;
  result.residual_sigma_m =
      shape.ellipse ? ellipse_fit.residual_sigma_m : reweight_about_circle(*circle, point_count);
  score_weights(point_count, result);

  const std::size_t profile_count = drop_lone_rejections(sort_kept_by_angle(shape.centre_m, point_count));
  if (profile_count < kMinEllipsePoints) {
    result.flags |= static_cast<SectionFlags>(SectionFlag::TooFewPoints);
    apply_base(result, base, options_.nominal_diameter_m);
    return result;
  }
  resample_profile(section, shape, profile_count, result);
  result.deposit = std::any_of(deposit_.begin(), deposit_.begin() + static_cast<std::ptrdiff_t>(point_count),
                               [](bool d) { return d; });
  const double top_sd_m = result.deposit ? measure_deposit(shape, point_count, result) : 0.0;
  profile_diameters(options_.bins, result);
  axis_diameters(shape.ellipse, options_.debias_axes, result);
  measure_dent(section, shape, profile_count, result);
  result.sd = propagate_uncertainty({section, {order_.data(), profile_count}, angle_, shape.centre_m},
                                    result.residual_sigma_m, scratch_, gain_);
  if (result.deposit) {
    result.deposit_area_m2 = std::max(0.0, result.area_m2 - result.flow_area_m2);
    deposit_uncertainty(top_sd_m, result);
  } else {
    result.flow_area_m2 = result.area_m2;
  }
  flag_reliability(circle->radius_m, point_count, result);
  result.fitted = true;
  apply_base(result, base, options_.nominal_diameter_m);
  return result;
}

std::optional<SectionFitter::ShapeFit> SectionFitter::fit_without_features(const Section& section) {
  const std::size_t point_count = section.point_count;
  std::fill_n(excluded_.begin(), point_count, false);
  std::fill_n(deposit_.begin(), point_count, false);
  // Fit without the points just excluded; when the rest cannot hold the shape, undo that exclusion
  // and fit again (the scratch arrays follow the last fit).
  auto fit_or_undo = [&](auto undo) {
    std::optional<ShapeFit> without = fit_shape(section);
    if (without) return without;
    undo();
    return fit_shape(section);
  };
  std::optional<ShapeFit> fitted;
  if (options_.find_deposits && find_deposit(section)) {
    fitted = fit_or_undo([&] {
      std::fill_n(deposit_.begin(), point_count, false);
      std::fill_n(excluded_.begin(), point_count, false);
    });
  } else {
    fitted = fit_shape(section);
  }
  if (fitted && exclude_dent(Shape(fitted->ellipse.ellipse, fitted->circle), point_count))
    fitted = fit_or_undo([&] { std::copy_n(deposit_.begin(), point_count, excluded_.begin()); });
  return fitted;
}

std::optional<SectionFitter::ShapeFit> SectionFitter::fit_shape(const Section& section) {
  const std::optional<FittedCircle> circle = fit_circle(section);
  if (!circle) return std::nullopt;
  ShapeFit out;
  out.circle = *circle;
  out.circle_rms_m = circle_residuals(*circle, section.point_count);
  station_offsets(section, circle->centre_m);
  out.ellipse = fit_ellipse(section, *circle);
  return out;
}

// --- A dent's run: around the deepest point (by clock angle about the shape), the neighbours deeper
// than the edge bar; only when the deepest is past the exclusion bar and the run is narrow enough.
bool SectionFitter::exclude_dent(const Shape& shape, std::size_t point_count) {
  double* residual = residual_.data();
  for (std::size_t i = 0; i < point_count; ++i) {
    const Eigen::Vector2d d = xy_[i] - shape.centre_m;
    residual[i] = deposit_[i] ? 0.0 : d.norm() - shape.radius_toward(d);
    angle_[i] = clock_of(d);
    order_[i] = i;
  }
  const double sigma =
      robust_scale(residual, nullptr, point_count, scratch_.data(), options_.residual_scale_floor_m);
  std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(point_count),
            [&](std::size_t a, std::size_t b) { return angle_[a] < angle_[b]; });
  std::size_t deepest = 0;
  for (std::size_t q = 1; q < point_count; ++q)
    if (residual[order_[q]] < residual[order_[deepest]]) deepest = q;
  if (!(residual[order_[deepest]] < -options_.dent_exclusion_sigmas * sigma)) return false;
  const double edge = -options_.dent_edge_sigmas * sigma;
  const std::size_t most = point_count / kDentMaxShareDivisor;
  std::size_t before = 0, after = 0;  // run = deepest - before .. deepest + after (circular)
  auto at = [&](std::size_t q) { return residual[order_[q % point_count]]; };
  while (before + after + 1 < most && at(deepest + point_count - before - 1) < edge) ++before;
  while (before + after + 1 < most && at(deepest + after + 1) < edge) ++after;
  if (before + after + 1 >= most) return false;
  // A dent, not a spike among noise: inward_support_points of the run are half the bar deep.
  std::size_t deep = 0;
  for (std::size_t k = 0; k <= before + after; ++k)
    deep += at(deepest + point_count - before + k) < -0.5 * options_.dent_exclusion_sigmas * sigma;
  if (deep < options_.inward_support_points) return false;
  for (std::size_t k = 0; k <= before + after; ++k)
    excluded_[order_[(deepest + point_count - before + k) % point_count]] = true;
  return true;
}

// --- Robust circle: start at the track centre with the median radius, Tukey IRLS Gauss-Newton.
std::optional<FittedCircle> SectionFitter::fit_circle(const Section& section) {
  const std::size_t point_count = section.point_count;
  for (std::size_t i = 0; i < point_count; ++i) xy_[i] = section.points[i].pipe_m;
  double* residual = residual_.data();
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < point_count; ++i) residual[i] = xy_[i].norm();
  double radius = median(residual, point_count, scratch_.data());
  if (!(radius > 0.0)) return std::nullopt;
  for (int it = 0; it < options_.iterations; ++it) {
    const std::optional<Eigen::Vector3d> step = circle_step(centre, radius, point_count);
    if (!step) return std::nullopt;
    centre += step->head<2>();
    radius += (*step)(2);
    if (step->norm() < options_.convergence_m) break;
  }
  if (!(radius > 0.0) || !centre.allFinite() || centre.norm() > radius) return std::nullopt;
  return FittedCircle{centre, radius};
}

std::optional<Eigen::Vector3d> SectionFitter::circle_step(const Eigen::Vector2d& centre, double radius,
                                                          std::size_t point_count) {
  double* residual = residual_.data();
  double* weight = weight_.data();
  for (std::size_t i = 0; i < point_count; ++i) residual[i] = (xy_[i] - centre).norm() - radius;
  const double sigma =
      robust_scale(residual, nullptr, point_count, scratch_.data(), options_.residual_scale_floor_m);
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < point_count; ++i) {
    weight[i] = excluded_[i] ? 0.0 : tukey(residual[i], options_.tukey_c * sigma);
    if (weight[i] <= 0.0) continue;
    const Eigen::Vector2d d = xy_[i] - centre;
    const double dn = d.norm();
    if (dn <= 0.0) continue;
    const Eigen::Vector3d j(-d.x() / dn, -d.y() / dn, -1.0);
    jtj.noalias() += weight[i] * j * j.transpose();
    jtr.noalias() += weight[i] * j * residual[i];
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(jtj);
  if (ldlt.info() != Eigen::Success) return std::nullopt;
  const Eigen::Vector3d step = -ldlt.solve(jtr);
  if (!step.allFinite()) return std::nullopt;
  return step;
}

double SectionFitter::circle_residuals(const FittedCircle& circle, std::size_t point_count) {
  double* residual = residual_.data();
  const double* weight = weight_.data();
  double sw = 0.0, swr = 0.0;
  for (std::size_t i = 0; i < point_count; ++i) {
    residual[i] = (xy_[i] - circle.centre_m).norm() - circle.radius_m;
    sw += weight[i];
    swr += weight[i] * residual[i] * residual[i];
  }
  return sw > 0.0 ? std::sqrt(swr / sw) : 0.0;
}

// --- Taper: the window is a helix along the pipe (speed x turn time long), so a section that
// narrows or widens along it shows a radius drifting with station: R(s) = R(s_mean) + g (s - s_mean).
// Over one turn, station is nearly linear in angle, so its smooth part is indistinguishable from a
// centre offset or an oval; only what is left after projecting out harmonics 0..2 of the angle (the
// jump at the window's seam) measures g. ds_perp holds that part; g is regressed on it in
// fit_ellipse and the points are moved to s_mean by -g (s - s_mean). A ridge keeps g defined when
// the vehicle hovers.
void SectionFitter::station_offsets(const Section& section, const Eigen::Vector2d& centre) {
  const std::size_t point_count = section.point_count;
  double mean_station_m = 0.0;
  for (std::size_t i = 0; i < point_count; ++i) mean_station_m += section.points[i].station_m;
  mean_station_m /= static_cast<double>(point_count);
  double* ds = ds_.data();
  double* ds_perp = ds_perp_.data();
  Eigen::Matrix<double, 5, 5> ata = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Matrix<double, 5, 1> atb = Eigen::Matrix<double, 5, 1>::Zero();
  // Harmonics of the clock angle t from the unit direction (sin t, cos t) = (x, z) / |d|.
  auto harmonics = [&](std::size_t i) {
    const Eigen::Vector2d d = xy_[i] - centre;
    const double dn = d.norm();
    return dn > 0.0 ? detail::harmonics(d.x() / dn, d.y() / dn) : detail::harmonics(0.0, 1.0);
  };
  for (std::size_t i = 0; i < point_count; ++i) {
    ds[i] = section.points[i].station_m - mean_station_m;
    const Eigen::Matrix<double, 5, 1> h = harmonics(i);
    ata.noalias() += h * h.transpose();
    atb.noalias() += h * ds[i];
  }
  const Eigen::Matrix<double, 5, 1> coef = ata.ldlt().solve(atb);
  for (std::size_t i = 0; i < point_count; ++i) {
    ds_perp[i] = coef.allFinite() ? ds[i] - harmonics(i).dot(coef) : 0.0;
  }
}

// --- Ellipse: start from the points near the circle (a 2-sided gate), IRLS on radial residuals.
// The taper is re-estimated from the ellipse's residuals each round (the circle's estimate is
// biased when the circle cannot follow an oval): regress them on station, move the points.
SectionFitter::EllipseFit SectionFitter::fit_ellipse(const Section& section, const FittedCircle& circle) {
  const std::size_t point_count = section.point_count;
  double* residual = residual_.data();
  double* weight = weight_.data();
  const double gross_out = options_.gross_outlier_fraction * circle.radius_m;
  // Points kept for the profile: everything but gross outward outliers (multipath lands outside the
  // wall, never inside it; inward points may be a deep dent).
  for (std::size_t i = 0; i < point_count; ++i) keep_[i] = residual[i] < gross_out;
  for (std::size_t i = 0; i < point_count; ++i) {
    raw_[i] = section.points[i].pipe_m;
    weight[i] = std::abs(residual[i]) < gross_out && !excluded_[i] ? 1.0 : 0.0;
  }
  EllipseFit out;
  out.residual_sigma_m = options_.residual_scale_floor_m;
  for (int it = 0; it < options_.iterations; ++it) {
    const auto iterate = fit_ellipse_direct(xy_.data(), weight, point_count);
    if (!iterate || wild_ellipse(*iterate, circle)) break;  // keep the previous iterate
    const bool converged =
        out.ellipse && (iterate->centre_m - out.ellipse->centre_m).norm() < options_.convergence_m &&
        std::abs(iterate->semi_major_m - out.ellipse->semi_major_m) < options_.convergence_m &&
        std::abs(iterate->semi_minor_m - out.ellipse->semi_minor_m) < options_.convergence_m;
    out.ellipse = iterate;
    if (converged) break;  // the residuals, weights and taper would not change either
    const TaperSums sums = ellipse_residuals(*iterate, point_count);
    out.residual_sigma_m =
        robust_scale(residual, weight, point_count, scratch_.data(), options_.residual_scale_floor_m);
    for (std::size_t i = 0; i < point_count; ++i)
      weight[i] =
          keep_[i] && !excluded_[i] ? tukey(residual[i], options_.tukey_c * out.residual_sigma_m) : 0.0;
    if (it + 1 < options_.iterations) {
      const double applied = significant_taper(out.taper, sums.swd, sums.swdd, sums.sw, out.residual_sigma_m);
      if (applied != out.taper) {
        out.taper = applied;
        move_to_station(circle.centre_m, out.taper, point_count);
      }
    }
  }
  if (out.ellipse) refit_ellipse(out.ellipse, circle.radius_m, point_count);
  return out;
}

SectionFitter::TaperSums SectionFitter::ellipse_residuals(const FittedEllipse& ellipse,
                                                          std::size_t point_count) {
  double* residual = residual_.data();
  const double* weight = weight_.data();
  const double* ds_perp = ds_perp_.data();
  const Eigen::Vector2d axis = ellipse.major_axis();
  double swd = 0.0, swdd = 0.0, sw = 0.0;
  for (std::size_t i = 0; i < point_count; ++i) {
    const Eigen::Vector2d d = xy_[i] - ellipse.centre_m;
    residual[i] = d.norm() - ellipse.radius_toward(d, axis);
    swd += weight[i] * residual[i] * ds_perp[i];
    swdd += weight[i] * ds_perp[i] * ds_perp[i];
    sw += weight[i];
  }
  return {swd, swdd, sw};
}

void SectionFitter::move_to_station(const Eigen::Vector2d& centre, double taper, std::size_t point_count) {
  const double* ds = ds_.data();
  for (std::size_t i = 0; i < point_count; ++i) {
    const Eigen::Vector2d d = raw_[i] - centre;
    const double dn = d.norm();
    xy_[i] = dn > 0.0 ? Eigen::Vector2d(centre + d * ((dn - taper * ds[i]) / dn)) : raw_[i];
  }
}

void SectionFitter::refit_ellipse(std::optional<FittedEllipse>& ellipse, double radius,
                                  std::size_t point_count) {
  const auto refit = fit_ellipse_direct(xy_.data(), weight_.data(), point_count);
  if (refit && refit->semi_minor_m >= kMinSemiMinorFraction * radius &&
      refit->semi_major_m <= kMaxSemiMajorFraction * radius)
    ellipse = refit;
  double* residual = residual_.data();
  const Eigen::Vector2d axis = ellipse->major_axis();
  for (std::size_t i = 0; i < point_count; ++i) {
    const Eigen::Vector2d d = xy_[i] - ellipse->centre_m;
    residual[i] = d.norm() - ellipse->radius_toward(d, axis);
  }
}

double SectionFitter::reweight_about_circle(const FittedCircle& circle, std::size_t point_count) {
  double* residual = residual_.data();
  double* weight = weight_.data();
  for (std::size_t i = 0; i < point_count; ++i)
    residual[i] = (xy_[i] - circle.centre_m).norm() - circle.radius_m;
  const double sigma =
      robust_scale(residual, nullptr, point_count, scratch_.data(), options_.residual_scale_floor_m);
  for (std::size_t i = 0; i < point_count; ++i)
    weight[i] = keep_[i] && !excluded_[i] ? tukey(residual[i], options_.tukey_c * sigma) : 0.0;
  return sigma;
}

void SectionFitter::score_weights(std::size_t point_count, SectionFit& result) const {
  double sw = 0.0, swr = 0.0;
  std::size_t inliers = 0;
  for (std::size_t i = 0; i < point_count; ++i) {
    sw += weight_[i];
    swr += weight_[i] * residual_[i] * residual_[i];
    if (weight_[i] > 0.0) ++inliers;
  }
  result.ellipse_rms_m = sw > 0.0 ? std::sqrt(swr / sw) : 0.0;
  result.inliers = inliers;
}

// --- Radial profile about the fitted centre, from the points the fit kept plus the rejected ones
// that form a run of inward_support_points angular neighbours on the same side (a real feature: a
// dent or a bulge); an isolated rejected point is a spike and stays out, else one short range
// would pull D_mean and the area.
std::size_t SectionFitter::sort_kept_by_angle(const Eigen::Vector2d& centre, std::size_t point_count) {
  std::size_t count = 0;
  for (std::size_t i = 0; i < point_count; ++i) {
    if (!keep_[i]) continue;
    angle_[i] = clock_of(xy_[i] - centre);
    order_[count++] = i;
  }
  std::sort(order_.begin(), order_.begin() + static_cast<std::ptrdiff_t>(count),
            [&](std::size_t a, std::size_t b) { return angle_[a] < angle_[b]; });
  return count;
}

std::size_t SectionFitter::drop_lone_rejections(std::size_t count) {
  const std::size_t support = std::min(options_.inward_support_points, count);
  auto side = [&](std::size_t q) {  // -1 rejected inward, +1 rejected outward, 0 kept
    const std::size_t i = order_[q % count];
    return weight_[i] > 0.0 ? 0 : (residual_[i] < 0.0 ? -1 : 1);
  };
  for (std::size_t q = 0; q < count; ++q) {
    bool use = side(q) == 0;
    // In a run of `support` same-side rejections that contains q?
    for (std::size_t start = 0; !use && start < support; ++start) {
      const std::size_t first = q + count - start;
      bool run = true;
      for (std::size_t k = 0; run && k < support; ++k) run = side(first + k) == side(q);
      use = run;
    }
    keep_profile_[q] = use;
  }
  std::size_t kept = 0;
  for (std::size_t q = 0; q < count; ++q)
    if (keep_profile_[q]) order_[kept++] = order_[q];
  return kept;
}

void SectionFitter::resample_profile(const Section& section, const Shape& shape, std::size_t count,
                                     SectionFit& result) const {
  const std::size_t bins = options_.bins;
  const double dtheta = kTwoPi / static_cast<double>(bins);
  auto rho = [&](std::size_t j) { return (xy_[order_[j]] - shape.centre_m).norm(); };
  std::size_t j = 0;  // first sorted point with angle > bin angle
  for (std::size_t k = 0; k < bins; ++k) {
    const double phi = dtheta * static_cast<double>(k);
    while (j < count && angle_[order_[j]] <= phi) ++j;
    const std::size_t lo = (j + count - 1) % count, hi = j % count;
    double a_lo = angle_[order_[lo]], a_hi = angle_[order_[hi]];
    if (j == 0) a_lo -= kTwoPi;
    if (j == count) a_hi += kTwoPi;
    const double span = a_hi - a_lo;
    const double u = span > 0.0 ? (phi - a_lo) / span : 0.5;
    result.radius_m[k] = (1.0 - u) * rho(lo) + u * rho(hi);
    result.bin_station_m[k] =
        (1.0 - u) * section.points[order_[lo]].station_m + u * section.points[order_[hi]].station_m;
    result.local_deviation_m[k] = result.radius_m[k] - shape.radius_toward(bin_direction_[k]);
  }
}

// --- Dent measure: the deepest local inward deviation that inward_support_points angular
// neighbours all share (the least deep of them), so one or two spikes cannot make a dent.
void SectionFitter::measure_dent(const Section& section, const Shape& shape, std::size_t count,
                                 SectionFit& result) {
  for (std::size_t q = 0; q < count; ++q) {
    const std::size_t a = order_[q];
    residual_[q] =
        deposit_[a] ? 0.0 : (xy_[a] - shape.centre_m).norm() - shape.radius_toward(xy_[a] - shape.centre_m);
  }
  const std::size_t support = std::min(options_.inward_support_points, count);
  double deepest = 0.0;
  for (std::size_t q = 0; q < count; ++q) {
    double shared = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < support; ++k) shared = std::min(shared, -residual_[(q + k) % count]);
    if (shared > deepest) {
      deepest = shared;
      const std::size_t mid = order_[(q + support / 2) % count];
      result.inward_clock_rad = angle_[mid];
      result.inward_station_m = section.points[mid].station_m;
    }
  }
  result.inward_depth_m = deepest;
}

// --- Reliability of the fit itself.
void SectionFitter::flag_reliability(double radius, std::size_t point_count, SectionFit& result) const {
  if (options_.nominal_diameter_m) {
    const double nominal_r = 0.5 * *options_.nominal_diameter_m;
    if (std::abs(radius / nominal_r - 1.0) > options_.max_radius_error_fraction)
      result.flags |= static_cast<SectionFlags>(SectionFlag::RadiusMismatch);
  }
  if (result.residual_sigma_m > options_.max_residual_fraction * radius)
    result.flags |= static_cast<SectionFlags>(SectionFlag::HighResidual);
  const auto on_deposit = static_cast<std::size_t>(
      std::count(deposit_.begin(), deposit_.begin() + static_cast<std::ptrdiff_t>(point_count), true));
  if (static_cast<double>(result.inliers) <
      options_.min_inlier_fraction * static_cast<double>(point_count - on_deposit))
    result.flags |= static_cast<SectionFlags>(SectionFlag::TooManyOutliers);
}

}  // namespace pipescan::core
