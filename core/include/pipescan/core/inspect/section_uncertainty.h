#pragma once
// Standard uncertainties of a section's figures by linear propagation through harmonics 0..2 of its
// profile: each wall point carries the fit's noise (independent) and the centre's posterior error along
// its beam (correlated over a head turn). In: the profile's points and their centre covariances.
// Out: 1-sigma values, 0 where nothing was estimated. Model: docs/inspection.md. Allocation-free.
#include <Eigen/Core>
#include <cstddef>
#include <span>

#include "pipescan/core/inspect/section_builder.h"

namespace pipescan::core {

struct SectionUncertainty {
  double d_mean_m = 0.0;
  double d_min_m = 0.0;
  double d_max_m = 0.0;
  double ovality_pct = 0.0;
  double area_m2 = 0.0;
  double minor_axis_clock_rad = 0.0;  // of the ellipse's axes (pi / 2 when the section is round)
  // Of the dent measure: a deviation from the section's own shape, which the centre's error moves
  // with the points, so the fit's noise alone.
  double inward_depth_m = 0.0;
  double profile_radius_m = 0.0;  // of one profile radius about the fitted centre (noise and centre)
  // Of the deposit's height (its top's noise and the invert's) and of its area (the chord times it).
  double deposit_height_m = 0.0;
  double deposit_area_m2 = 0.0;
  // Base-relative (apply_base), with the base's own uncertainty.
  double deflection_pct = 0.0;
  double area_loss_pct = 0.0;
  double max_inward_deviation_m = 0.0;
  double deposit_height_pct = 0.0;
  double flow_area_pct = 0.0;
  double deposit_area_pct = 0.0;
  double capacity_loss_pct = 0.0;
};

// The points a profile was made of: `by_angle` indexes section.points in clock order about centre_m,
// clock_rad[i] is point i's clock angle about it.
struct ProfilePoints {
  const Section& section;
  std::span<const std::size_t> by_angle;
  std::span<const double> clock_rad;
  Eigen::Vector2d centre_m = Eigen::Vector2d::Zero();
};

// The shape-only part (up to profile_radius_m). The scratch spans hold one entry per section point.
using SectionUncertaintyBasis = Eigen::Matrix<double, 5, 1>;
SectionUncertainty propagate_uncertainty(const ProfilePoints& profile, double noise_sd_m,
                                         std::span<double> weight_scratch,
                                         std::span<SectionUncertaintyBasis> gain_scratch);

}  // namespace pipescan::core
