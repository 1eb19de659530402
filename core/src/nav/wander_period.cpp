#include "pipescan/core/nav/wander_period.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

namespace pipescan::core {
namespace {

// Depth less its centred running mean over `half` samples each side (a prefix sum: O(n), no copy of
// the record beyond the residual itself is kept by the caller).
double residual_at(std::span<const double> depth, std::span<const double> prefix, std::size_t i,
                   std::size_t half) {
  const std::size_t lo = i >= half ? i - half : 0, hi = std::min(depth.size(), i + half + 1);
  return depth[i] - (prefix[hi] - prefix[lo]) / static_cast<double>(hi - lo);
}

}  // namespace

std::optional<double> wander_period_s(std::span<const double> depth_m, double step_s,
                                      const WanderPeriodOptions& o) {
  const std::size_t n = depth_m.size();
  if (!(step_s > 0.0) || n < 4) return std::nullopt;
  std::vector<double> prefix(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) prefix[i + 1] = prefix[i] + depth_m[i];
  const auto half = static_cast<std::size_t>(std::max(1.0, 0.5 * o.trend_window_s / step_s));
  double sum_sq = 0.0;
  for (std::size_t i = 0; i < n; ++i) sum_sq += std::pow(residual_at(depth_m, prefix, i, half), 2);
  const double band = o.hysteresis_fraction * std::sqrt(sum_sq / static_cast<double>(n));
  if (!(band > 0.0)) return std::nullopt;
  // Crossings with hysteresis: the side changes only past +-band.
  int side = 0, crossings = 0;
  std::size_t first = 0, last = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double r = residual_at(depth_m, prefix, i, half);
    const int now = r > band ? 1 : r < -band ? -1 : side;
    if (side != 0 && now != side) {
      if (crossings == 0) first = i;
      last = i;
      ++crossings;
    }
    side = now;
  }
  if (crossings < o.min_crossings) return std::nullopt;
  const double period = 2.0 * static_cast<double>(last - first) * step_s / static_cast<double>(crossings - 1);
  if (period < o.min_period_s || period > o.max_period_s) return std::nullopt;
  return period;
}

}  // namespace pipescan::core
