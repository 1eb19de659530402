#pragma once
// Accuracy of a range detector against ground truth (labels or the simulator's truth), one ping at a
// time: RMSE, MAE and the 95th-percentile absolute error over pings where both have a range, and the
// detection rate (detected / pings with a true wall), and how many are within kTolerance_m. A detection
// where the truth has no wall counts as a false detection. Deterministic; keeps every error for the percentile (8 bytes a ping).
#include <cstddef>
#include <optional>
#include <vector>

namespace pipescan::core {

struct RangeMetrics {
  // A range this close to the truth counts as right (m): the hand labels' own agreement, a few cm.
  static constexpr double kTolerance_m = 0.03;
  std::size_t pings = 0;            // pings compared
  std::size_t with_wall = 0;        // truth has a wall
  std::size_t detected = 0;         // truth has a wall and the detector gave a range
  std::size_t false_detections = 0; // detector gave a range where the truth has none
  std::size_t within_tolerance = 0; // detected within kTolerance_m of the truth
  std::optional<double> rmse_m, mae_m, p95_abs_error_m, mean_error_m;
  double detection_rate() const { return with_wall ? static_cast<double>(detected) / with_wall : 0.0; }
};

class RangeMetricsAccumulator {
 public:
  void add(const std::optional<double>& truth_m, const std::optional<double>& estimate_m);
  RangeMetrics result() const;

 private:
  RangeMetrics counts_;
  std::vector<double> errors_m_;  // estimate - truth
};

}  // namespace pipescan::core
