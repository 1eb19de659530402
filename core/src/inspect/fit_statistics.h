#pragma once
// Private: the section fit's robust statistics over plain arrays (median, 1.4826 MAD scale, Tukey
// weight) and a direction's clock angle. Shared by section_fit.cpp and section_deposit.cpp.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

namespace pipescan::core::detail {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// 1.4826 MAD is the standard deviation of Gaussian noise.
constexpr double kMadToSigma = 1.4826;

// Clock angle [0, 2 pi) of a direction (x starboard, z up): 0 = 12 o'clock, pi / 2 = 3 o'clock.
inline double clock_of(const Eigen::Vector2d& d) {
  double a = std::atan2(d.x(), d.y());
  if (a < 0.0) a += kTwoPi;
  return a;
}

// Median of values[0..n) using scratch (n entries); n > 0.
inline double median(const double* values, std::size_t n, double* scratch) {
  std::copy(values, values + n, scratch);
  std::nth_element(scratch, scratch + n / 2, scratch + n);
  double m = scratch[n / 2];
  if (n % 2 == 0) m = 0.5 * (m + *std::max_element(scratch, scratch + n / 2));
  return m;
}

// Robust scale 1.4826 MAD of residuals with weight > 0 (all when none has), floored.
inline double robust_scale(const double* r, const double* w, std::size_t n, double* scratch, double floor_m) {
  std::size_t m = 0;
  for (std::size_t i = 0; i < n; ++i)
    if (!w || w[i] > 0.0) scratch[m++] = r[i];
  if (m == 0) return floor_m;
  std::nth_element(scratch, scratch + m / 2, scratch + m);
  const double med = scratch[m / 2];
  for (std::size_t i = 0; i < m; ++i) scratch[i] = std::abs(scratch[i] - med);
  std::nth_element(scratch, scratch + m / 2, scratch + m);
  return std::max(kMadToSigma * scratch[m / 2], floor_m);
}

inline double tukey(double r, double c_scale) {
  const double u = r / c_scale;
  if (std::abs(u) >= 1.0) return 0.0;
  const double v = 1.0 - u * u;
  return v * v;
}

}  // namespace pipescan::core::detail
