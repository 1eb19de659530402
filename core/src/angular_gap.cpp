#include "pipescan/core/angular_gap.h"

namespace pipescan::core {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kQuarterPi = 0.25 * std::numbers::pi;
// atan(t) ~ t (pi / 4 + kAtanCurve (1 - t)) on [0, 1]: within 0.0038 rad, increasing (its
// derivative is >= pi / 4 + kAtanCurve - 2 kAtanCurve > 0.5), exact at 0 and 1.
constexpr double kAtanCurve = 0.273;

double approx_atan_unit(double t) { return t * (kQuarterPi + kAtanCurve * (1.0 - t)); }

// The angle of (u, v), u, v >= 0, from +v towards +u, in [0, pi / 2].
double approx_quadrant_angle(double u, double v) {
  if (u == 0.0 && v == 0.0) return 0.0;
  return u <= v ? approx_atan_unit(u / v) : kHalfPi - approx_atan_unit(v / u);
}

}  // namespace

double clock_angle_rad(const Eigen::Vector2d& d) {
  const double a = std::atan2(d.x(), d.y());
  return a < 0.0 ? a + kTwoPi : a;
}

double approx_clock_angle_rad(const Eigen::Vector2d& d) {
  const double x = d.x(), y = d.y();
  if (x >= 0.0)
    return y >= 0.0 ? approx_quadrant_angle(x, y) : std::numbers::pi - approx_quadrant_angle(x, -y);
  return y < 0.0 ? std::numbers::pi + approx_quadrant_angle(-x, -y) : kTwoPi - approx_quadrant_angle(-x, y);
}

}  // namespace pipescan::core
