#include "pipescan/core/sonar/range_filter.h"

#include <cmath>

#include "pipescan/core/options_check.h"

namespace pipescan::core {

std::vector<std::string> validate(const RangeFilterOptions& o) {
  detail::OptionsCheck check("RangeFilterOptions");
  check.rule("measurement_variance_m2", o.measurement_variance_m2,
             std::isfinite(o.measurement_variance_m2) && o.measurement_variance_m2 > 0.0, "> 0");
  check.rule("process_variance_m2", o.process_variance_m2,
             std::isfinite(o.process_variance_m2) && o.process_variance_m2 >= 0.0, ">= 0");
  check.rule("initial_range_m", o.initial_range_m, std::isfinite(o.initial_range_m), "finite");
  check.rule("initial_variance_m2", o.initial_variance_m2,
             std::isfinite(o.initial_variance_m2) && o.initial_variance_m2 > 0.0, "> 0");
  return check.messages();
}

RangeFilter::RangeFilter(const RangeFilterOptions& options) : options_(options) {
  detail::throw_if_invalid(validate(options));
  reset();
}

void RangeFilter::reset() {
  state_ = RangeFilterState{};
  state_.range_m = options_.initial_range_m;
  state_.variance_m2 = options_.initial_variance_m2;
}

std::optional<double> RangeFilter::update(const std::optional<double>& range_m) {
  if (!range_m || !std::isfinite(*range_m)) return std::nullopt;
  const double r = options_.measurement_variance_m2;
  double x = state_.range_m;
  double p = state_.variance_m2;
  // Update, in filterpy's form: K = P / (P + R), x += K (z - x), Joseph-form P.
  const double s = p + r;
  const double k = p * (1.0 / s);
  x = x + k * (*range_m - x);
  const double i_kh = 1.0 - k;
  p = i_kh * p * i_kh + k * r * k;
  // Predict with F = 1: x unchanged, P += Q.
  p = p + options_.process_variance_m2;
  state_.range_m = x;
  state_.variance_m2 = p;
  state_.gain = k;
  ++state_.updates;
  return x;
}

}  // namespace pipescan::core
