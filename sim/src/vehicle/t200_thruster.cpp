#include "pipescan/sim/vehicle/t200_thruster.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "pipescan/core/options_check.h"

namespace pipescan::sim {
namespace {

constexpr double kNewtonPerKgf = 9.80665;
// Blue Robotics T200 at 16 V (kgf every 100 us), with the dead band's ends (1472, 1528 us) as zeros.
constexpr std::array<std::pair<double, double>, 10> kCurve16V_kgf = {{{1100.0, -4.07},
                                                                      {1200.0, -2.71},
                                                                      {1300.0, -1.44},
                                                                      {1400.0, -0.48},
                                                                      {1472.0, 0.0},
                                                                      {1528.0, 0.0},
                                                                      {1600.0, 0.60},
                                                                      {1700.0, 1.82},
                                                                      {1800.0, 3.42},
                                                                      {1900.0, 5.25}}};

}  // namespace

std::vector<std::string> validate(const T200Options& o) {
  core::detail::OptionsCheck check("T200Options");
  check.rule("lag_time_constant_s", o.lag_time_constant_s,
             std::isfinite(o.lag_time_constant_s) && o.lag_time_constant_s >= 0.0, ">= 0");
  return check.messages();
}

double t200_thrust_16v_n(double pwm_us) {
  if (!std::isfinite(pwm_us)) return 0.0;
  const double pwm = std::clamp(pwm_us, kPwmMin_us, kPwmMax_us);
  std::size_t k = 1;
  while (k + 1 < kCurve16V_kgf.size() && kCurve16V_kgf[k].first < pwm) ++k;
  const auto [x0, y0] = kCurve16V_kgf[k - 1];
  const auto [x1, y1] = kCurve16V_kgf[k];
  return kNewtonPerKgf * std::lerp(y0, y1, (pwm - x0) / (x1 - x0));  // exact at the points
}

T200Thruster::T200Thruster(const T200Options& options) : options_(options) {
  if (const auto errors = validate(options); !errors.empty()) throw std::invalid_argument(errors.front());
}

double T200Thruster::step(double pwm_us, double dt_s) {
  const double target = t200_thrust_16v_n(pwm_us);
  const double tau = options_.lag_time_constant_s;
  // Exact for a held input: the lag's step response over dt.
  const double follow = tau > 0.0 ? 1.0 - std::exp(-dt_s / tau) : 1.0;
  thrust_n_ += (target - thrust_n_) * follow;
  return thrust_n_;
}

}  // namespace pipescan::sim
