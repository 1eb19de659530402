#pragma once
// Shape of one cross-section (Section from section_builder.h, pipe frame: x starboard, z up, m).
// Fits: a robust circle (Tukey-weighted IRLS on the geometric distance, started at the track centre
// and the median radius) and an ellipse (Fitzgibbon's direct least squares in Halir and Flusser's
// numerically stable form, IRLS-weighted on radial residuals). Then the radial profile per angle bin
// about the fitted centre and the trade's metrics (conventions in section_conventions(), docs/inspection.md).
// Failure: flags + reasons, metrics left at 0, never NaN. Allocation-free per section, not thread-safe.
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_uncertainty.h"

namespace pipescan::core {

struct SectionFitOptions {
  static constexpr std::size_t kMaxBins = 360;
  // Angle bins of the resampled radial profile, bin 0 centred on 12 o'clock, clockwise seen looking
  // down the pipe. 72 = 5 deg, finer than the Ping360's usual 9 deg step (bins between points are
  // interpolated). Multiple of 4 (so 3, 6, 9 and 12 o'clock are bin centres), 8..kMaxBins.
  std::size_t bins = 72;
  // Nominal (design) inner diameter, m: the D_nominal of out-of-roundness, the fallback base
  // diameter and the reference of the radius check. nullopt: the base diameter stands in. > 0.
  std::optional<double> nominal_diameter_m;
  // RadiusMismatch when the fitted radius differs from nominal/2 by more than this fraction: the
  // configured pipe (or the centre track built on it) does not match the points. 0.4 keeps 30 %
  // constrictions reliable. > 0.
  double max_radius_error_fraction = 0.4;
  // Tukey biweight constant in units of the residual scale (1.4826 MAD): 4.685 is 95 % efficient
  // on Gaussian noise. Lower rejects more of a dent's edge, and more good points. > 0.
  double tukey_c = 4.685;
  // Floor of the residual scale, m: a near-perfect set (synthetic, or a quantised 1.5 mm range step)
  // would otherwise call every point beyond a millimetre an outlier. > 0.
  double residual_scale_floor_m = 0.002;
  // Points farther than this fraction of the radius from the circle are gross outliers before the
  // ellipse fit (multipath at twice the range, spikes). Must exceed the largest ovality to keep:
  // 0.45 holds a 40 % oval. (0, 1].
  double gross_outlier_fraction = 0.45;
  // IRLS iterations of each fit; both converge in 3-6 on real shapes. 1..50.
  int iterations = 8;
  // Each IRLS loop stops once a round moves the centre and the radius (the ellipse's centre and both
  // semi-axes) by less than this, m: 10 um, far below a sonar's millimetres (docs/inspection.md:
  // sections within 0.1 mm of running every round). 0 runs every round. >= 0.
  double convergence_m = 1e-5;
  // Points (neighbours in angle) that must all lie inside the section's shape for the inward (dent)
  // measure; 3 = 18 deg at a 9 deg step, narrower than any dent worth a flag, and two consecutive
  // spikes (a burst of interference) cannot make one. 1..16.
  std::size_t inward_support_points = 3;
  // HighResidual when the robust residual scale of the points about the fitted shape exceeds this
  // fraction of the radius: the points do not describe a wall (garbage ranges, a lost centre track).
  // A Ping360 wall at 2 cm RMSE (the paper's real-pipe figure) is 0.09 of 0.23 m. > 0.
  double max_residual_fraction = 0.12;
  // Remove the noise bias of the ellipse's axis difference (E[(a-b)^2] grows by 16 sigma^2 / N): at
  // 3 mm noise and 40 points a round pipe otherwise reads 0.4 % ovality on average. D_min and D_max
  // keep their mean (a + b). false reports the raw axes.
  bool debias_axes = true;
  // TooManyOutliers when fewer than this fraction of the points carry weight in the final fit. (0, 1].
  double min_inlier_fraction = 0.6;
  // A dent pulls the fitted shape toward itself, so it reads shallower. When the deepest point lies this
  // many residual sigmas inside the shape and inward_support_points of its run (neighbours deeper than
  // dent_edge_sigmas, under a third of the points) half as deep, the run is left out and the shape
  // refitted; the dent stays in the profile. > 0.
  double dent_exclusion_sigmas = 4.0;
  double dent_edge_sigmas = 1.0;
  // A settled deposit: in the lower sector (this half-angle about 6 o'clock) of a circle fitted to the
  // rest, at least deposit_min_points inside it that lie on one level line, rising or falling along
  // the pipe (their vertical spread within deposit_flatness_sigmas of the wall's noise), covering
  // deposit_min_cover of the points below that line, as high as the larger of deposit_min_height_fraction of
  // the diameter and deposit_min_height_sigmas of the noise. Its points are left out of the shape.
  // docs/inspection.md.
  bool find_deposits = true;
  double deposit_sector_half_angle_rad = 1.3;  // 75 deg: tops up to 37 % of D
  std::size_t deposit_min_points = 4;
  double deposit_flatness_sigmas = 3.0;
  double deposit_min_cover = 0.7;
  double deposit_min_height_fraction = 0.02;
  double deposit_min_height_sigmas = 4.0;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, SectionFitOptions& o) {
  v("bins", o.bins);
  v.derived("nominal_diameter_m", o.nominal_diameter_m);  // the pipe's
  v("max_radius_error_fraction", o.max_radius_error_fraction);
  v("tukey_c", o.tukey_c);
  v("residual_scale_floor_m", o.residual_scale_floor_m);
  v("gross_outlier_fraction", o.gross_outlier_fraction);
  v("iterations", o.iterations);
  v("convergence_m", o.convergence_m);
  v("inward_support_points", o.inward_support_points);
  v("max_residual_fraction", o.max_residual_fraction);
  v("debias_axes", o.debias_axes);
  v("min_inlier_fraction", o.min_inlier_fraction);
  v("dent_exclusion_sigmas", o.dent_exclusion_sigmas);
  v("dent_edge_sigmas", o.dent_edge_sigmas);
  v("find_deposits", o.find_deposits);
  v("deposit_sector_half_angle_rad", o.deposit_sector_half_angle_rad);
  v("deposit_min_points", o.deposit_min_points);
  v("deposit_flatness_sigmas", o.deposit_flatness_sigmas);
  v("deposit_min_cover", o.deposit_min_cover);
  v("deposit_min_height_fraction", o.deposit_min_height_fraction);
  v("deposit_min_height_sigmas", o.deposit_min_height_sigmas);
}

std::vector<std::string> validate(const SectionFitOptions& options);  // empty = valid

struct FittedCircle {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double radius_m = 0.0;
};

struct FittedEllipse {
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
  double semi_major_m = 0.0;
  double semi_minor_m = 0.0;
  double major_clock_rad = 0.0;  // clock direction of the major axis, [0, pi)
  // Distance from the centre to the ellipse along a clock direction (m).
  double radius_at(double clock_rad) const;
  // The same along the direction of d (any nonzero length; 0 for d = 0), without trigonometry:
  // major_axis() is the unit vector (x, z) at major_clock_rad, computed once for a loop of points.
  Eigen::Vector2d major_axis() const;
  double radius_toward(const Eigen::Vector2d& d, const Eigen::Vector2d& major_axis) const;
};

// Fitzgibbon, Pilu & Fisher (1999) direct least-squares ellipse, Halir & Flusser (1998) stable
// solution, with optional per-point weights (nullptr = 1). Coordinates are centred and scaled first.
// nullopt: fewer than 6 weighted points or no elliptical solution. Allocation-free.
std::optional<FittedEllipse> fit_ellipse_direct(const Eigen::Vector2d* points_m, const double* weights,
                                                std::size_t count);

// The base the section is compared with: mean of clean sections, or the nominal diameter.
enum class BaseSource { None, Nominal, CleanSections, Provisional };
std::string_view to_string(BaseSource source);  // "none", "nominal", "clean_sections", "provisional"

struct SectionBase {
  double diameter_m = 0.0;  // D_base
  double area_m2 = 0.0;     // A_base (same polygon convention as the section's area)
  BaseSource source = BaseSource::None;
  double diameter_sd_m = 0.0;  // standard uncertainty of D_base (0 for a given nominal)
  double area_sd_m2 = 0.0;
};

struct SectionFit {
  // Identity, copied from the Section.
  std::size_t index = 0;
  double station_m = 0.0, station_start_m = 0.0, station_end_m = 0.0;
  double t_start_s = 0.0, t_end_s = 0.0;
  std::size_t points = 0;
  double points_median_radius_m = 0.0;  // of the points about the section's origin, fitted or not
  // Builder's and fit's flags; reliable() when none.
  SectionFlags flags = 0;
  bool reliable() const { return flags == 0; }
  std::string reasons() const { return reasons_string(flags); }
  bool fitted = false;  // false: not fitted (builder flags), everything below stays 0

  FittedCircle circle;
  double circle_rms_m = 0.0;  // weighted rms of the circle's geometric residuals
  // Radius change per metre of station over the window (m/m): the helix through a ramp. Points are
  // moved to the section's station by it before the ellipse and the profile.
  double taper = 0.0;
  bool ellipse_ok = false;
  FittedEllipse ellipse;
  double ellipse_rms_m = 0.0;     // weighted rms of the radial residuals to the ellipse
  double residual_sigma_m = 0.0;  // robust scale (1.4826 MAD) of those residuals: the noise level
  std::size_t inliers = 0;        // points with weight > 0 in the final fit

  // Radial profile about the fitted centre (the ellipse's, else the circle's): bin k at clock
  // k * 2 pi / bins, radius interpolated between the neighbouring points in angle. Each vector holds
  // `bins` values (zeros when not fitted): sized to the bins, so that a report keeping every
  // section of an hour-long traversal stays small (one allocation per section, none per ping).
  std::size_t bins = 0;
  std::vector<double> radius_m;
  std::vector<double> bin_station_m;      // station where bin k was seen
  std::vector<double> local_deviation_m;  // radius - ellipse (circle) radius
  std::vector<double> deviation_m;        // radius - D_base / 2 (apply_base)
  void resize_bins(std::size_t n);        // sets bins and every per-bin vector to n zeros

  // Shape (base-independent).
  double d_mean_m = 0.0;         // 2 x mean radius over the bins
  double d_min_m = 0.0;          // ellipse minor axis 2b, noise-debiased (caliper if no ellipse)
  double d_max_m = 0.0;          // ellipse major axis 2a, noise-debiased (caliper if no ellipse)
  double d_min_caliper_m = 0.0;  // min over opposite-bin sums r_k + r_(k + bins/2)
  double d_max_caliper_m = 0.0;
  double d_horizontal_m = 0.0;  // 3 + 9 o'clock (mean of 3 bins around each)
  double d_vertical_m = 0.0;    // 12 + 6 o'clock
  double ovality_pct = 0.0;     // ASTM F1216 X1.1 q
  double area_m2 = 0.0;         // shoelace over the bins' polygon
  double minor_axis_clock_rad = 0.0;
  // Largest local inward deviation that inward_support_points angular neighbours agree on (m, >= 0), where
  // and at what station: the dent measure (a single-ping spike cannot make it).
  double inward_depth_m = 0.0;
  double inward_clock_rad = 0.0;
  double inward_station_m = 0.0;
  // A settled deposit on the invert (find_deposits); zeros without one. The profile above is then
  // the wall's: the deposit's bins hold the shape's radius, and area_m2 is the pipe's own area.
  bool deposit = false;
  double deposit_height_m = 0.0;            // its level top above the wall's lowest point
  double deposit_top_below_centre_m = 0.0;  // the top's depth below the fitted centre
  double deposit_area_m2 = 0.0;             // the wall's cross-section below the top
  double flow_area_m2 = 0.0;                // free cross-section: area_m2 - deposit_area_m2

  // Base-relative (apply_base).
  SectionBase base;
  double d_nominal_m = 0.0;             // D_nominal used by out-of-roundness (the base if no nominal)
  double out_of_roundness_pct = 0.0;    // ISO 3162 / DNV-OS-F101
  double deflection_pct = 0.0;          // 100 (D_base - D_min) / D_base
  double area_loss_pct = 0.0;           // 100 (A_base - A) / A_base
  double max_inward_deviation_m = 0.0;  // -min_k deviation_m (>= 0 when some bin is inside the base circle)
  double max_inward_clock_rad = 0.0;
  double deposit_height_pct = 0.0;  // 100 deposit_height_m / D_nominal
  double flow_area_pct = 0.0;       // 100 flow_area_m2 / A_nominal (the base's area scaled to D_nominal)
  double deposit_area_pct = 0.0;    // 100 deposit_area_m2 / A_nominal
  double capacity_loss_pct = 0.0;   // 100 - flow_area_pct: the nominal section's share not free

  // Standard uncertainty of the figures above (section_uncertainty.h).
  SectionUncertainty sd;
};

// (field, convention) pairs for output headers: every metric's definition and standard.
std::span<const std::pair<std::string_view, std::string_view>> section_conventions();

// Fill the base-relative fields from a base (and the nominal diameter, if any). Cheap: a report can
// re-apply the final clean-section base to stored fits. A base with diameter 0 leaves them 0.
void apply_base(SectionFit& fit, const SectionBase& base, std::optional<double> nominal_diameter_m);

class SectionFitter {
 public:
  explicit SectionFitter(const SectionFitOptions& options = {});  // throws std::invalid_argument
  // Fit one section and apply `base`. Sections the builder flagged TooFewPoints, CoverageGap,
  // CentreTrackGap or TimeGap are not fitted (fitted = false, reasons kept).
  SectionFit fit(const Section& section, const SectionBase& base);
  const SectionFitOptions& options() const { return options_; }

 private:
  // The shape the profile is measured against: the ellipse when it held, else the circle.
  struct Shape {
    Shape(const std::optional<FittedEllipse>& fitted, const FittedCircle& fallback);
    double radius_toward(const Eigen::Vector2d& direction) const;  // any nonzero length
    std::optional<FittedEllipse> ellipse;
    FittedCircle circle;
    Eigen::Vector2d centre_m;
    Eigen::Vector2d major_axis;  // unit; +z without an ellipse
  };
  struct EllipseFit {
    std::optional<FittedEllipse> ellipse;  // the last iterate that kept the shape
    double taper = 0.0;
    double residual_sigma_m = 0.0;
  };
  // Weighted sums of the taper regression: w r ds_perp, w ds_perp^2 and w.
  struct TaperSums {
    double swd = 0.0, swdd = 0.0, sw = 0.0;
  };

  struct ShapeFit {
    FittedCircle circle;
    double circle_rms_m = 0.0;
    EllipseFit ellipse;
  };
  // Each step reads and writes the scratch arrays below, in the order fit() calls them.
  // Circle, then the ellipse (and taper) about it; nullopt when the circle fails.
  std::optional<ShapeFit> fit_shape(const Section& section);
  // fit_shape without a deposit's and then a dent's points, where there are; nullopt when it fails.
  std::optional<ShapeFit> fit_without_features(const Section& section);
  // Marks the deepest inward run of points in excluded_ (true) when it is a dent by the options.
  bool exclude_dent(const Shape& shape, std::size_t point_count);
  // Marks a deposit's points in deposit_ and excluded_ (true when one is found); section_deposit.cpp.
  bool find_deposit(const Section& section);
  // The top's level at the section's mean station, its slope along the pipe and its points' robust
  // spread about it, from the points flagged in `on` (xy_ and ds_); nullopt: too few.
  struct DepositTop {
    double z_m = 0.0, slope = 0.0, spread_m = 0.0;
    std::size_t points = 0;
    double at(double ds_m) const { return z_m + slope * ds_m; }
  };
  // The wall a deposit is measured against: an ellipse where one holds, else a circle.
  struct Reference {
    Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
    double radius_m = 0.0;
    std::optional<FittedEllipse> ellipse;
    Eigen::Vector2d major_axis = Eigen::Vector2d::UnitY();
    double radius_toward(const Eigen::Vector2d& d) const {
      return ellipse ? ellipse->radius_toward(d, major_axis) : radius_m;
    }
  };
  std::optional<Reference> deposit_reference(const Section& section);
  bool level_across(const DepositTop& top, double centre_x_m, double noise_m, std::size_t point_count) const;
  std::optional<DepositTop> fit_deposit_top(const std::array<bool, SectionBuilderOptions::kMaxPings>& on,
                                            std::size_t point_count);
  // Its top, height and area on the final shape; the profile's deposit bins set to the wall's
  // radius. Returns the top's own standard uncertainty (m).
  double measure_deposit(const Shape& shape, std::size_t point_count, SectionFit& result);
  // The height's and area's standard uncertainties from the top's and the profile's.
  static void deposit_uncertainty(double top_sd_m, SectionFit& result);
  // nullopt: the Gauss-Newton failed or the circle leaves the vehicle outside.
  std::optional<FittedCircle> fit_circle(const Section& section);
  // One Tukey-weighted Gauss-Newton step (centre, radius); nullopt when singular.
  std::optional<Eigen::Vector3d> circle_step(const Eigen::Vector2d& centre, double radius,
                                             std::size_t point_count);
  // Residuals to the circle; returns their weighted rms.
  double circle_residuals(const FittedCircle& circle, std::size_t point_count);
  // ds_ (station - mean) and ds_perp_ (its part orthogonal to harmonics 0..2 of the angle).
  void station_offsets(const Section& section, const Eigen::Vector2d& centre);
  EllipseFit fit_ellipse(const Section& section, const FittedCircle& circle);
  TaperSums ellipse_residuals(const FittedEllipse& ellipse, std::size_t point_count);
  // Moves the raw points radially to the section's station by -taper ds.
  void move_to_station(const Eigen::Vector2d& centre, double taper, std::size_t point_count);
  // Refits on the final weights (kept when plausible); leaves the residuals to the result.
  void refit_ellipse(std::optional<FittedEllipse>& ellipse, double radius, std::size_t point_count);
  // Without an ellipse: residuals and weights about the circle; returns their robust scale.
  double reweight_about_circle(const FittedCircle& circle, std::size_t point_count);
  void score_weights(std::size_t point_count, SectionFit& result) const;  // rms and inliers
  // order_ = the kept points by clock angle (angle_ set); returns their count.
  std::size_t sort_kept_by_angle(const Eigen::Vector2d& centre, std::size_t point_count);
  // Drops the rejected points of order_ that no same-side run supports; returns the count left.
  std::size_t drop_lone_rejections(std::size_t count);
  void resample_profile(const Section& section, const Shape& shape, std::size_t count,
                        SectionFit& result) const;
  void measure_dent(const Section& section, const Shape& shape, std::size_t count, SectionFit& result);
  void flag_reliability(double radius, std::size_t point_count, SectionFit& result) const;

  SectionFitOptions options_;
  std::array<Eigen::Vector2d, SectionBuilderOptions::kMaxPings> xy_{};
  std::array<double, SectionBuilderOptions::kMaxPings> weight_{};
  std::array<double, SectionBuilderOptions::kMaxPings> residual_{};
  std::array<double, SectionBuilderOptions::kMaxPings> scratch_{};
  std::array<double, SectionBuilderOptions::kMaxPings> angle_{};
  std::array<std::size_t, SectionBuilderOptions::kMaxPings> order_{};
  std::array<bool, SectionBuilderOptions::kMaxPings> keep_{};
  std::array<bool, SectionBuilderOptions::kMaxPings> excluded_{};     // a dent's points: no weight
  std::array<bool, SectionBuilderOptions::kMaxPings> deposit_{};      // a deposit's points (also excluded_)
  std::array<bool, SectionBuilderOptions::kMaxPings> deposit_top_{};  // those on its top
  std::array<bool, SectionBuilderOptions::kMaxPings> keep_profile_{};
  std::array<Eigen::Vector2d, SectionBuilderOptions::kMaxPings> raw_{};
  std::array<double, SectionBuilderOptions::kMaxPings> ds_{};
  std::array<double, SectionBuilderOptions::kMaxPings> ds_perp_{};
  std::array<SectionUncertaintyBasis, SectionBuilderOptions::kMaxPings> gain_{};  // propagate_uncertainty's
  std::vector<Eigen::Vector2d> bin_direction_;  // unit (x, z) at each bin's clock angle
};

// Clock hour 1..12 of a clock angle (0 rad = 12 o'clock, pi/2 = 3 o'clock), rounded to the nearest hour.
int clock_hour(double clock_rad);

}  // namespace pipescan::core
