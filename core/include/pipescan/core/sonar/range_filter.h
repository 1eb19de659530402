#pragma once
// Scalar Kalman filter over successive wall ranges (paper: "Temporal Smoothing"), as released:
// filterpy KalmanFilter(dim_x=1, dim_z=1), F = H = 1, x0 = 0, P0 = 1, R = 5, Q = 1; each ping does
// update then predict and returns the state after predict. Pings without a range skip the filter.
// Steady state: gain 2 / (1 + sqrt(1 + 4R/Q)) ~ 0.358 per ping; the first output
// is r/6 (pulled toward x0 = 0). Deterministic, reads no clock, no heap, not thread-safe.
// We differ only in offering reset/restore; like the released filter it is per ping (no dt).
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace pipescan::core {

struct RangeFilterOptions {
  // R: measurement variance (m^2). Released value 5 (KF(noise=5.0)). Only the ratio to Q sets the
  // steady gain; raising it smooths more and lags more. > 0.
  double measurement_variance_m2 = 5.0;
  // Q: process variance added per ping (m^2). Released value 1 (filterpy's default). > 0 keeps
  // the filter tracking; lower trusts the past more. >= 0.
  double process_variance_m2 = 1.0;
  // x0: range before the first ping (m). Released 0, which drags the first outputs toward 0; set
  // it to a nominal wall distance (e.g. the pipe radius) to avoid the start-up transient.
  double initial_range_m = 0.0;
  // P0: variance of x0 (m^2). Released 1. Larger lets the first ping through almost unfiltered. > 0.
  double initial_variance_m2 = 1.0;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, RangeFilterOptions& o) {
  v("measurement_variance_m2", o.measurement_variance_m2);
  v("process_variance_m2", o.process_variance_m2);
  v("initial_range_m", o.initial_range_m);
  v("initial_variance_m2", o.initial_variance_m2);
}

std::vector<std::string> validate(const RangeFilterOptions& options);  // empty = valid

// Everything the filter remembers; restore() it to seek during playback.
struct RangeFilterState {
  double range_m = 0.0;      // x after the last predict (m)
  double variance_m2 = 1.0;  // P after the last predict: the prior for the next ping (m^2)
  double gain = 0.0;         // Kalman gain of the last update (0 before any)
  std::size_t updates = 0;   // pings that reached the filter

  friend bool operator==(const RangeFilterState&, const RangeFilterState&) = default;
};

class RangeFilter {
 public:
  explicit RangeFilter(const RangeFilterOptions& options = {});  // throws on invalid options

  // Back to x0, P0.
  void reset();
  // Fuses one ping's range and predicts one ping ahead; returns the filtered range. An empty or
  // non-finite range leaves the state untouched and returns nullopt (released: publish -1).
  std::optional<double> update(const std::optional<double>& range_m);

  RangeFilterState state() const { return state_; }
  void restore(const RangeFilterState& state) { state_ = state; }
  const RangeFilterOptions& options() const { return options_; }

 private:
  RangeFilterOptions options_;
  RangeFilterState state_;
};

}  // namespace pipescan::core
