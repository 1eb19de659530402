#pragma once
// The largest angular gap between directions seen from one point (a section's wall points around
// its centre, a sweep's inliers around the fitted circle's): sort the directions by angle and take
// the largest difference between neighbours, the wrap-around included; 2 pi for fewer than two.
// The value is that of sorting their atan2 angles (bit for bit), but atan2 is evaluated only at
// the gaps that can be the largest: the directions are sorted by an approximate angle (an octant and a
// rational arctangent, strictly increasing with the exact angle, within kApproxClockAngleError_rad of it),
// and a gap whose approximate width is more than 4 errors short of the widest cannot be it.
// Allocation-free (the caller's scratch); deterministic.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace pipescan::core {

// Largest |approx_clock_angle_rad(d) - clock angle of d| over all directions (measured by the test
// ApproxClockAngle.StaysWithinItsErrorAndIncreasesWithTheAngle; the arctangent's own is 0.0038).
inline constexpr double kApproxClockAngleError_rad = 0.004;

// The clock angle atan2(d.x, d.y) (clockwise from +y), in [0, 2 pi).
double clock_angle_rad(const Eigen::Vector2d& d);
// The same to within kApproxClockAngleError_rad, without trigonometry.
double approx_clock_angle_rad(const Eigen::Vector2d& d);

struct AngleOrder {
  double approx_rad = 0.0;
  std::uint32_t index = 0;
};

// direction_of(i) for i in [0, count) gives the i-th direction (Eigen::Vector2d); scratch holds
// count entries.
template <class DirectionOf>
double max_angular_gap_rad(std::size_t count, const DirectionOf& direction_of, AngleOrder* scratch) {
  constexpr double kTwoPi = 2.0 * std::numbers::pi;
  if (count < 2) return kTwoPi;
  for (std::size_t i = 0; i < count; ++i)
    scratch[i] = {approx_clock_angle_rad(direction_of(i)), static_cast<std::uint32_t>(i)};
  std::sort(scratch, scratch + count,
            [](const AngleOrder& a, const AngleOrder& b) { return a.approx_rad < b.approx_rad; });
  const double wrap = scratch[0].approx_rad + kTwoPi - scratch[count - 1].approx_rad;
  double widest = wrap;
  for (std::size_t k = 1; k < count; ++k)
    widest = std::max(widest, scratch[k].approx_rad - scratch[k - 1].approx_rad);
  const double candidate = widest - 4.0 * kApproxClockAngleError_rad;
  // The exact angles on either side of a gap: directions whose approximate angles tie to rounding
  // may sort in either order, so the side's extreme exact angle over its ties is taken.
  constexpr double kTie_rad = 1e-9;
  auto exact = [&](std::size_t k) { return clock_angle_rad(direction_of(scratch[k].index)); };
  auto left_of = [&](std::size_t k) {  // the largest exact angle of k and its ties before it
    double a = exact(k);
    for (std::size_t j = k; j > 0 && scratch[k].approx_rad - scratch[j - 1].approx_rad <= kTie_rad; --j)
      a = std::max(a, exact(j - 1));
    return a;
  };
  auto right_of = [&](std::size_t k) {  // the smallest exact angle of k and its ties after it
    double a = exact(k);
    for (std::size_t j = k + 1; j < count && scratch[j].approx_rad - scratch[k].approx_rad <= kTie_rad; ++j)
      a = std::min(a, exact(j));
    return a;
  };
  double gap = 0.0;
  if (wrap >= candidate) gap = right_of(0) + kTwoPi - left_of(count - 1);
  for (std::size_t k = 1; k < count; ++k) {
    if (scratch[k].approx_rad - scratch[k - 1].approx_rad >= candidate)
      gap = std::max(gap, right_of(k) - left_of(k - 1));
  }
  return gap;
}

}  // namespace pipescan::core
