#pragma once
// The base diameter sections are compared with (deflection, area loss, radial deviation): the mean
// D_mean and area of clean sections so far (FDOT's "representative diameter" of a defect-free barrel),
// or the nominal diameter until enough clean sections were seen (or always, if so configured), with
// its standard uncertainty from the clean sections' scatter.
// In: SectionFit values in station order. Out: a SectionBase naming its source. Allocation-free,
// not thread-safe. A traversal starting inside a defect without a nominal diameter gets a wrong
// provisional base until clean pipe follows: give the nominal when known.
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/inspect/section_fit.h"

namespace pipescan::core {

struct BaseDiameterOptions {
  // Design inner diameter, m; used until min_clean_sections clean sections exist (and always when
  // use_clean_sections is false). nullopt: the first clean sections seed a provisional base. > 0.
  std::optional<double> nominal_diameter_m;
  // true: D_base = mean D_mean of clean sections once there are enough (ASTM F1216 / FDOT practice:
  // measure the pipe as it is, so a liner 2 % under nominal is not a 2 % constriction everywhere).
  bool use_clean_sections = true;
  // Clean sections needed before their mean replaces the nominal. 10 sections at a quarter-turn stride
  // and 0.1 m/s is about 0.7 m of pipe. >= 1.
  std::size_t min_clean_sections = 10;
  // A reliable section is clean when its ovality is below this (%), ... >= 0.
  double max_ovality_pct = 2.0;
  // ... its D_mean is within this of the current base (%), ... >= 0.
  double max_diameter_deviation_pct = 2.5;
  // ... and no two neighbouring points are further inside its own shape than this fraction of D. >= 0.
  double max_inward_fraction = 0.015;
  // Bins of the sections' polygons (SectionFitOptions::bins): the nominal area uses the same polygon.
  std::size_t bins = 72;
  // Sections sharing one point (window / stride of the builder): the clean sections' mean counts
  // this many as one independent measurement in its uncertainty. >= 1.
  double sections_per_window = 4.0;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, BaseDiameterOptions& o) {
  v.derived("nominal_diameter_m", o.nominal_diameter_m);  // the pipe's
  v("use_clean_sections", o.use_clean_sections);
  v("min_clean_sections", o.min_clean_sections);
  v("max_ovality_pct", o.max_ovality_pct);
  v("max_diameter_deviation_pct", o.max_diameter_deviation_pct);
  v("max_inward_fraction", o.max_inward_fraction);
  v.derived("bins", o.bins);                                // the section fit's
  v.derived("sections_per_window", o.sections_per_window);  // the section builder's
}

std::vector<std::string> validate(const BaseDiameterOptions& options);  // empty = valid

// Area of the regular polygon with `bins` vertices on a circle of diameter_m: the section-area
// convention applied to a perfect circle (0.13 % under pi r^2 at 72 bins).
double polygon_area_m2(double diameter_m, std::size_t bins);

// Everything the tracker remembers: the clean sections' count and sums. state() and restore() for seeks.
struct BaseDiameterState {
  std::size_t clean = 0;
  double sum_diameter_m = 0.0;
  double sum_area_m2 = 0.0;
  double sum_diameter_sq_m2 = 0.0;  // for the scatter, hence the base's uncertainty
};

class BaseDiameterTracker {
 public:
  explicit BaseDiameterTracker(const BaseDiameterOptions& options = {});  // throws std::invalid_argument
  void reset();
  // The base to use now.
  SectionBase current() const;
  // Offer a fitted section; true when it counted as clean.
  bool add(const SectionFit& fit);
  std::size_t clean_sections() const { return state_.clean; }
  const BaseDiameterState& state() const { return state_; }
  void restore(const BaseDiameterState& state) { state_ = state; }
  const BaseDiameterOptions& options() const { return options_; }

 private:
  SectionBase clean_mean(BaseSource source) const;
  BaseDiameterOptions options_;
  BaseDiameterState state_;
};

}  // namespace pipescan::core
