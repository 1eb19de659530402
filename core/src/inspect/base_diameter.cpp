#include "pipescan/core/inspect/base_diameter.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;
}  // namespace

std::vector<std::string> validate(const BaseDiameterOptions& o) {
  std::vector<std::string> e;
  if (o.nominal_diameter_m && !(*o.nominal_diameter_m > 0.0))
    add_error(e, "BaseDiameterOptions", "nominal_diameter_m", *o.nominal_diameter_m, "must be > 0");
  if (!o.use_clean_sections && !o.nominal_diameter_m)
    add_error(e, "BaseDiameterOptions", "use_clean_sections", "false", "needs nominal_diameter_m");
  if (o.min_clean_sections < 1)
    add_error(e, "BaseDiameterOptions", "min_clean_sections", o.min_clean_sections, "must be >= 1");
  if (!(o.max_ovality_pct >= 0.0))
    add_error(e, "BaseDiameterOptions", "max_ovality_pct", o.max_ovality_pct, "must be >= 0");
  if (!(o.max_diameter_deviation_pct >= 0.0))
    add_error(e, "BaseDiameterOptions", "max_diameter_deviation_pct", o.max_diameter_deviation_pct,
              "must be >= 0");
  if (!(o.max_inward_fraction >= 0.0))
    add_error(e, "BaseDiameterOptions", "max_inward_fraction", o.max_inward_fraction, "must be >= 0");
  if (!(o.bins >= 8 && o.bins <= SectionFitOptions::kMaxBins))
    add_error(e, "BaseDiameterOptions", "bins", o.bins, "must be in [8, 360]");
  if (!(o.sections_per_window >= 1.0))
    add_error(e, "BaseDiameterOptions", "sections_per_window", o.sections_per_window, "must be >= 1");
  return e;
}

double polygon_area_m2(double diameter_m, std::size_t bins) {
  const double r = 0.5 * diameter_m;
  const double n = static_cast<double>(bins);
  return 0.5 * n * r * r * std::sin(2.0 * std::numbers::pi / n);
}

BaseDiameterTracker::BaseDiameterTracker(const BaseDiameterOptions& options) : options_(options) {
  const auto errors = validate(options_);
  detail::throw_if_invalid(errors);
}

void BaseDiameterTracker::reset() {
  state_.clean = 0;
  state_.sum_diameter_m = state_.sum_area_m2 = state_.sum_diameter_sq_m2 = 0.0;
}

// The clean sections' mean, its uncertainty from their scatter over the independent ones among them.
SectionBase BaseDiameterTracker::clean_mean(BaseSource source) const {
  const double n = static_cast<double>(state_.clean);
  const double mean = state_.sum_diameter_m / n;
  const double scatter = std::max(0.0, state_.sum_diameter_sq_m2 / n - mean * mean);
  const double independent = std::max(1.0, n / options_.sections_per_window);
  SectionBase base{mean, state_.sum_area_m2 / n, source};
  base.diameter_sd_m = std::sqrt(scatter / independent);
  base.area_sd_m2 = base.area_m2 * 2.0 * base.diameter_sd_m / mean;
  return base;
}

SectionBase BaseDiameterTracker::current() const {
  const bool enough = state_.clean >= options_.min_clean_sections;
  if (options_.use_clean_sections && enough) return clean_mean(BaseSource::CleanSections);
  if (options_.nominal_diameter_m)
    return {*options_.nominal_diameter_m, polygon_area_m2(*options_.nominal_diameter_m, options_.bins),
            BaseSource::Nominal};
  if (state_.clean > 0) return clean_mean(BaseSource::Provisional);
  return {};
}

bool BaseDiameterTracker::add(const SectionFit& fit) {
  if (!fit.reliable() || !fit.fitted || !(fit.d_mean_m > 0.0)) return false;
  if (fit.ovality_pct > options_.max_ovality_pct) return false;
  if (fit.inward_depth_m > options_.max_inward_fraction * fit.d_mean_m) return false;
  const SectionBase base = current();
  if (base.diameter_m > 0.0 &&
      std::abs(fit.d_mean_m / base.diameter_m - 1.0) * 100.0 > options_.max_diameter_deviation_pct)
    return false;
  ++state_.clean;
  state_.sum_diameter_m += fit.d_mean_m;
  state_.sum_area_m2 += fit.area_m2;
  state_.sum_diameter_sq_m2 += fit.d_mean_m * fit.d_mean_m;
  return true;
}

}  // namespace pipescan::core
