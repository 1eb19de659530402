#include "pipescan/core/eval/label_agreement.h"

#include <algorithm>
#include <cmath>

namespace pipescan::core {
namespace {

// How much a difference counts in the ordering: a wall/no-wall disagreement above any range gap.
double weight(const LabelDifference& d) {
  if (d.a_m.has_value() != d.b_m.has_value()) return INFINITY;
  return d.a_m ? std::abs(*d.b_m - *d.a_m) : 0.0;
}

}  // namespace

LabelAgreement label_agreement(const std::map<std::size_t, std::optional<double>>& a,
                               const std::map<std::size_t, std::optional<double>>& b) {
  LabelAgreement g;
  double sum = 0.0, sum_sq = 0.0, max_abs = 0.0;
  for (const auto& [ping, range_a] : a) {
    const auto it = b.find(ping);
    if (it == b.end()) {
      ++g.only_a;
      continue;
    }
    const auto& range_b = it->second;
    ++g.common;
    g.differences.push_back({ping, range_a, range_b});
    if (range_a && range_b) {
      ++g.both_wall;
      const double d = *range_b - *range_a;
      sum += d;
      sum_sq += d * d;
      max_abs = std::max(max_abs, std::abs(d));
    } else if (!range_a && !range_b) {
      ++g.both_no_wall;
    } else {
      ++(range_a ? g.a_wall_only : g.b_wall_only);
    }
  }
  for (const auto& [ping, range] : b) g.only_b += a.count(ping) ? 0 : 1;
  if (g.common > 0) {
    const double n = static_cast<double>(g.common);
    g.observed = static_cast<double>(g.both_wall + g.both_no_wall) / n;
    const double pa = static_cast<double>(g.both_wall + g.a_wall_only) / n;
    const double pb = static_cast<double>(g.both_wall + g.b_wall_only) / n;
    const double chance = pa * pb + (1.0 - pa) * (1.0 - pb);
    if (chance < 1.0) g.kappa = (g.observed - chance) / (1.0 - chance);
  }
  if (g.both_wall > 0) {
    const double n = static_cast<double>(g.both_wall);
    g.rmse_m = std::sqrt(sum_sq / n);
    g.mean_difference_m = sum / n;
    g.max_abs_difference_m = max_abs;
  }
  std::stable_sort(g.differences.begin(), g.differences.end(),
                   [](const LabelDifference& x, const LabelDifference& y) { return weight(x) > weight(y); });
  return g;
}

}  // namespace pipescan::core
