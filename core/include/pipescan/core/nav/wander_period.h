#pragma once
// The vehicle's wander period from its depth record: the mean time between up- and down-crossings of
// the depth about its running mean, with hysteresis against the sensor's noise (Rice: for a damped
// oscillator and for a sway of one period alike, twice the mean crossing interval is the period).
// In: depth samples evenly spaced by step_s. Out: seconds, or nullopt when too few crossings. Pure.
#include <optional>
#include <span>

namespace pipescan::core {

struct WanderPeriodOptions {
  // The running mean removed first: slower changes are the pipe's own depth, not wander. > 0, s.
  double trend_window_s = 20.0;
  // A crossing counts once the wander passes this fraction of its rms on the other side. (0, 1).
  double hysteresis_fraction = 0.15;
  // Fewest crossings for an estimate, and the periods believed. >= 2; 0 < min < max, s.
  int min_crossings = 10;
  double min_period_s = 1.5;
  double max_period_s = 30.0;
};

std::optional<double> wander_period_s(std::span<const double> depth_m, double step_s,
                                      const WanderPeriodOptions& options = {});

}  // namespace pipescan::core
