// A settled deposit in a section (SectionFitter::find_deposit and measure_deposit): the lower
// sector's points that lie on one level line inside a circle fitted to the rest. docs/inspection.md.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "fit_statistics.h"
#include "pipescan/core/inspect/section_fit.h"

namespace pipescan::core {
namespace {

using detail::clock_of;
using detail::median;
using detail::robust_scale;

constexpr double kPi = std::numbers::pi;
// A lower-sector point is a candidate when it lies this many noise sigmas inside the reference circle.
constexpr double kInsideSigmas = 2.0;
// A point beside the top is the deposit's (the beam's footprint on its edge) this many sigmas inside.
constexpr double kBesideSigmas = 4.0;
// A point in the top's span is on the top when within this many noise sigmas of its level.
constexpr double kOnTopSigmas = 3.0;
// The reference circle needs this many points outside the sector (as the ellipse's minimum).
constexpr std::size_t kMinReferencePoints = 6;
// A believable reference ellipse against its circle's radius r: axes in [0.7 r, 1.4 r] (ovals to
// 2:1), its centre within 0.3 r of the circle's.
constexpr double kReferenceAxisMin = 0.7;
constexpr double kReferenceAxisMax = 1.4;
constexpr double kReferenceShiftMax = 0.3;
// The top's tilt and bow across the pipe must stay within this many of their standard errors.
constexpr double kShapeSigmas = 3.0;
// Rounds of the top's intercept and slope, the slope's ridge (m^2 of squared station offsets) and
// the significance, in its standard errors, that a slope needs to be kept.
constexpr int kTopRounds = 2;
constexpr double kSlopeRidge_m2 = 1e-4;
constexpr double kSlopeSignificance = 3.0;

// Angle of a direction from straight down (0 at 6 o'clock, pi at 12), rad.
double from_down(const Eigen::Vector2d& d) { return std::abs(clock_of(d) - kPi); }

}  // namespace

bool SectionFitter::find_deposit(const Section& section) {
  const std::size_t n = section.point_count;
  const double sector = options_.deposit_sector_half_angle_rad;
  // The reference: the wall through the points outside the lower sector (about the track centre).
  std::size_t lower = 0;
  double mean_station_m = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    excluded_[i] = from_down(section.points[i].pipe_m) < sector;
    lower += excluded_[i];
    mean_station_m += section.points[i].station_m / static_cast<double>(n);
  }
  const std::optional<Reference> ref =
      lower >= options_.deposit_min_points && n - lower >= kMinReferencePoints ? deposit_reference(section)
                                                                               : std::nullopt;
  std::fill_n(excluded_.begin(), n, false);
  if (!ref) return false;
  // The noise of the rest about it, and the lower sector's points well inside it.
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = xy_[i] - ref->centre_m;
    ds_[i] = section.points[i].station_m - mean_station_m;
    angle_[i] = from_down(d);
    residual_[i] = d.norm() - ref->radius_toward(d);
    weight_[i] = angle_[i] < sector ? 0.0 : 1.0;
  }
  const double sigma =
      robust_scale(residual_.data(), weight_.data(), n, scratch_.data(), options_.residual_scale_floor_m);
  for (std::size_t i = 0; i < n; ++i) keep_[i] = angle_[i] < sector && residual_[i] < -kInsideSigmas * sigma;
  // The points far inside beside the top, for the exclusion below (the near ones are the wall's noise:
  // leaving them out would push the shape outward).
  for (std::size_t i = 0; i < n; ++i) keep_profile_[i] = keep_[i] && residual_[i] < -kBesideSigmas * sigma;
  const std::optional<DepositTop> top = fit_deposit_top(keep_, n);
  if (!top) return false;
  // High enough above the reference's invert, and below the centre.
  const Eigen::Vector2d down(0.0, -1.0);
  const double height = top->z_m - (ref->centre_m.y() - ref->radius_toward(down));
  if (height < std::max(options_.deposit_min_height_fraction * 2.0 * ref->radius_toward(down),
                        options_.deposit_min_height_sigmas * sigma) ||
      !(top->z_m < ref->centre_m.y()))
    return false;
  // Whole: the points whose direction meets the top before the wall lie on it; level: no tilt or
  // bow across it (an oval's bottom or a dent's hump has them).
  std::size_t in_span = 0, on_top = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d d = xy_[i] - ref->centre_m;
    const double wall_z = ref->centre_m.y() + ref->radius_toward(d) * d.y() / d.norm();
    keep_[i] = angle_[i] < sector && wall_z < top->at(ds_[i]);
    if (!keep_[i]) continue;
    const double off = xy_[i].y() - top->at(ds_[i]);
    scratch_[in_span++] = off;
    on_top += std::abs(off) <= kOnTopSigmas * sigma;
  }
  if (in_span < options_.deposit_min_points) return false;
  const double spread = robust_scale(scratch_.data(), nullptr, in_span, weight_.data(), 0.0);
  if (spread > options_.deposit_flatness_sigmas * sigma ||
      static_cast<double>(on_top) < options_.deposit_min_cover * static_cast<double>(in_span) ||
      !level_across(*top, ref->centre_m.x(), sigma, n))
    return false;
  // The deposit's points are the top and the points far inside beside it: where the beam's footprint
  // meets the top's edge, the first return is the deposit's, not the wall's.
  for (std::size_t i = 0; i < n; ++i) {
    deposit_top_[i] = keep_[i];
    deposit_[i] = excluded_[i] = keep_[i] || keep_profile_[i];
  }
  return true;
}

// The wall outside the lower sector (excluded_ marks the sector): a robust circle, and the ellipse
// through the same points when it is believable (an oval pipe's bottom is then not a deposit).
std::optional<SectionFitter::Reference> SectionFitter::deposit_reference(const Section& section) {
  const std::size_t n = section.point_count;
  const std::optional<FittedCircle> circle = fit_circle(section);
  if (!circle) return std::nullopt;
  Reference ref;
  ref.centre_m = circle->centre_m;
  ref.radius_m = circle->radius_m;
  for (std::size_t i = 0; i < n; ++i) weight_[i] = excluded_[i] ? 0.0 : weight_[i];
  const std::optional<FittedEllipse> e = fit_ellipse_direct(xy_.data(), weight_.data(), n);
  if (e && e->semi_minor_m >= kReferenceAxisMin * circle->radius_m &&
      e->semi_major_m <= kReferenceAxisMax * circle->radius_m &&
      (e->centre_m - circle->centre_m).norm() <= kReferenceShiftMax * circle->radius_m) {
    ref.ellipse = e;
    ref.centre_m = e->centre_m;
    ref.major_axis = e->major_axis();
  }
  return ref;
}

// z - top = b x + c x^2 over the points on the top (keep_ and within kOnTopSigmas of it): level when
// neither the tilt |b| w nor the bow |c| w^2 over the half-width w stands out of the noise.
bool SectionFitter::level_across(const DepositTop& top, double centre_x_m, double noise_m,
                                 std::size_t point_count) const {
  Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
  Eigen::Vector3d atb = Eigen::Vector3d::Zero();
  double w = 0.0;
  for (std::size_t i = 0; i < point_count; ++i) {
    const double off = xy_[i].y() - top.at(ds_[i]);
    if (!keep_[i] || std::abs(off) > kOnTopSigmas * noise_m) continue;
    const double x = xy_[i].x() - centre_x_m;
    const Eigen::Vector3d a(1.0, x, x * x);
    ata.noalias() += a * a.transpose();
    atb.noalias() += a * off;
    w = std::max(w, std::abs(x));
  }
  const Eigen::LDLT<Eigen::Matrix3d> ldlt(ata);
  if (ldlt.info() != Eigen::Success || !(w > 0.0)) return false;
  const Eigen::Vector3d coef = ldlt.solve(atb);
  const Eigen::Matrix3d cov = ldlt.solve(Eigen::Matrix3d::Identity()) * noise_m * noise_m;
  const double tilt = std::abs(coef(1)) * w, tilt_se = std::sqrt(std::max(0.0, cov(1, 1))) * w;
  const double bow = std::abs(coef(2)) * w * w, bow_se = std::sqrt(std::max(0.0, cov(2, 2))) * w * w;
  return coef.allFinite() && tilt <= std::max(kShapeSigmas * tilt_se, noise_m) &&
         bow <= std::max(kShapeSigmas * bow_se, noise_m);
}

// z = z0 + slope ds: a median intercept, then the slope regressed on the points' station offsets
// about their own mean, kept only where it stands kSlopeSignificance of its noise out (a window holds
// a quarter turn of top: a noisy slope would tilt a level deposit).
std::optional<SectionFitter::DepositTop> SectionFitter::fit_deposit_top(
    const std::array<bool, SectionBuilderOptions::kMaxPings>& on, std::size_t point_count) {
  DepositTop top;
  std::size_t m = 0;
  double mean_ds = 0.0;
  for (std::size_t i = 0; i < point_count; ++i)
    if (on[i]) {
      mean_ds += ds_[i];
      ++m;
    }
  if (m < options_.deposit_min_points) return std::nullopt;
  mean_ds /= static_cast<double>(m);
  for (int round = 0; round < kTopRounds; ++round) {
    m = 0;
    for (std::size_t i = 0; i < point_count; ++i)
      if (on[i]) scratch_[m++] = xy_[i].y() - top.slope * (ds_[i] - mean_ds);
    const double level = median(scratch_.data(), m, residual_.data());
    for (std::size_t i = 0; i < m; ++i) scratch_[i] -= level;
    const double noise =
        robust_scale(scratch_.data(), nullptr, m, residual_.data(), options_.residual_scale_floor_m);
    // The slope from the points near the level only: a wall point at the top's edge would tip it.
    double sdz = 0.0, sdd = 0.0;
    for (std::size_t i = 0; i < point_count; ++i) {
      if (!on[i]) continue;
      const double dsi = ds_[i] - mean_ds;
      if (std::abs(xy_[i].y() - level - top.slope * dsi) > kOnTopSigmas * noise) continue;
      sdz += (xy_[i].y() - level) * dsi;
      sdd += dsi * dsi;
    }
    const double slope = sdz / (sdd + kSlopeRidge_m2);
    // Kept when it stands out of the noise it leaves.
    m = 0;
    for (std::size_t i = 0; i < point_count; ++i)
      if (on[i]) scratch_[m++] = xy_[i].y() - level - slope * (ds_[i] - mean_ds);
    const double left =
        robust_scale(scratch_.data(), nullptr, m, residual_.data(), options_.residual_scale_floor_m);
    top.slope = std::abs(slope) * std::sqrt(sdd + kSlopeRidge_m2) > kSlopeSignificance * left ? slope : 0.0;
    top.z_m = level - top.slope * mean_ds;  // at the section's mean station
  }
  m = 0;
  for (std::size_t i = 0; i < point_count; ++i)
    if (on[i]) scratch_[m++] = xy_[i].y() - top.at(ds_[i]);
  top.spread_m = robust_scale(scratch_.data(), nullptr, m, residual_.data(), 0.0);
  top.points = m;
  return top;
}

double SectionFitter::measure_deposit(const Shape& shape, std::size_t point_count, SectionFit& result) {
  const std::optional<DepositTop> top = fit_deposit_top(deposit_top_, point_count);
  if (!top) {
    result.deposit = false;
    return 0.0;
  }
  const double top_z = top->z_m;  // at the section's station
  const double top_sd_m = top->spread_m / std::sqrt(static_cast<double>(top->points));
  const Eigen::Vector2d down(0.0, -1.0);
  const double invert_z = shape.centre_m.y() - shape.radius_toward(down);
  result.deposit_height_m = std::max(0.0, top_z - invert_z);
  result.deposit_top_below_centre_m = shape.centre_m.y() - top_z;
  // The free section is the profile as measured (the top in the deposit's bins); the wall's is the
  // shape's radius there.
  const std::size_t bins = options_.bins;
  double flow2 = 0.0;
  for (std::size_t k = 0; k < bins; ++k) flow2 += result.radius_m[k] * result.radius_m[(k + 1) % bins];
  result.flow_area_m2 = 0.5 * flow2 * std::sin(detail::kTwoPi / static_cast<double>(bins));
  // The wall's profile: the shape's radius across the deposit's points (its top and the footprint's
  // returns beside it) and wherever the wall lies below the top.
  double extent = 0.0;
  for (std::size_t i = 0; i < point_count; ++i)
    if (deposit_[i]) extent = std::max(extent, from_down(xy_[i] - shape.centre_m));
  for (std::size_t k = 0; k < bins; ++k) {
    const Eigen::Vector2d& u = bin_direction_[k];
    const double wall_r = shape.radius_toward(u);
    if (shape.centre_m.y() + wall_r * u.y() >= top_z && from_down(u) > extent) continue;
    result.radius_m[k] = wall_r;
    result.local_deviation_m[k] = 0.0;
  }
  return top_sd_m;
}

void SectionFitter::deposit_uncertainty(double top_sd_m, SectionFit& result) {
  const double h_sd = std::hypot(top_sd_m, result.sd.profile_radius_m);
  result.sd.deposit_height_m = h_sd;
  // dA/dh is the top's width, 2 sqrt(R^2 - (R - h)^2) for a round wall of radius R.
  const double r = 0.5 * result.d_mean_m;
  const double below = std::max(0.0, r - result.deposit_height_m);
  result.sd.deposit_area_m2 = 2.0 * std::sqrt(std::max(0.0, r * r - below * below)) * h_sd;
}

}  // namespace pipescan::core
