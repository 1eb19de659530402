#include "pipescan/core/eval/range_metrics.h"

#include <algorithm>
#include <cmath>

namespace pipescan::core {

namespace {
constexpr double kPercentile = 0.95;
}

void RangeMetricsAccumulator::add(const std::optional<double>& truth_m, const std::optional<double>& estimate_m) {
  counts_.pings++;
  if (truth_m) {
    counts_.with_wall++;
    if (estimate_m) {
      counts_.detected++;
      errors_m_.push_back(*estimate_m - *truth_m);
      if (std::abs(*estimate_m - *truth_m) <= RangeMetrics::kTolerance_m) counts_.within_tolerance++;
    }
  } else if (estimate_m) {
    counts_.false_detections++;
  }
}

RangeMetrics RangeMetricsAccumulator::result() const {
  RangeMetrics m = counts_;
  if (errors_m_.empty()) return m;
  double sum_sq = 0.0, sum_abs = 0.0, sum = 0.0;
  std::vector<double> abs_errors;
  abs_errors.reserve(errors_m_.size());
  for (double e : errors_m_) {
    sum_sq += e * e;
    sum_abs += std::abs(e);
    sum += e;
    abs_errors.push_back(std::abs(e));
  }
  const auto n = static_cast<double>(errors_m_.size());
  m.rmse_m = std::sqrt(sum_sq / n);
  m.mae_m = sum_abs / n;
  m.mean_error_m = sum / n;
  // Nearest-rank percentile: the smallest error that at least 95 % of pings do not exceed.
  std::sort(abs_errors.begin(), abs_errors.end());
  const auto rank = static_cast<std::size_t>(std::ceil(kPercentile * n));
  m.p95_abs_error_m = abs_errors[std::max<std::size_t>(rank, 1) - 1];
  return m;
}

}  // namespace pipescan::core
