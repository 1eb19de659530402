#include "pipescan/sim/vehicle/heavy_frame.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pipescan/sim/vehicle/t200_thruster.h"

namespace pipescan::sim {
namespace {

constexpr double kPwmHalfRange_us = 400.0;
constexpr double kDiagonal = 0.70710678118654752;

// AP_Motors6DOF's SUB_FRAME_VECTORED_6DOF table: roll, pitch, yaw, throttle, forward, lateral.
constexpr double kFactors[kHeavyMotors][6] = {
    {0, 0, 1, 0, -1, 1},  {0, 0, -1, 0, -1, -1}, {0, 0, -1, 0, 1, 1}, {0, 0, 1, 0, 1, -1},
    {1, -1, 0, -1, 0, 0}, {-1, -1, 0, -1, 0, 0}, {1, 1, 0, -1, 0, 0}, {-1, 1, 0, -1, 0, 0}};

// Positions from the public `blue` model (FLU there, FRD here). Each axis is the direction the factor
// table implies: a horizontal motor's forward and lateral factors, a vertical's pushing down (its
// throttle factor is -1, so a climb command drives it in reverse).
std::array<Thruster, kHeavyMotors> make_thrusters() {
  return {{{{0.14, 0.092, 0.0}, {-kDiagonal, kDiagonal, 0.0}},
           {{0.14, -0.092, 0.0}, {-kDiagonal, -kDiagonal, 0.0}},
           {{-0.15, 0.092, 0.0}, {kDiagonal, kDiagonal, 0.0}},
           {{-0.15, -0.092, 0.0}, {kDiagonal, -kDiagonal, 0.0}},
           {{0.118, 0.215, -0.064}, {0.0, 0.0, 1.0}},
           {{0.118, -0.215, -0.064}, {0.0, 0.0, 1.0}},
           {{-0.118, 0.215, -0.064}, {0.0, 0.0, 1.0}},
           {{-0.118, -0.215, -0.064}, {0.0, 0.0, 1.0}}}};
}

}  // namespace

std::array<double, kHeavyMotors> mix_heavy_pwm_us(const MotorAxes& a) {
  const double axes[6] = {a.roll, a.pitch, a.yaw, a.climb, a.forward, a.lateral};
  std::array<double, kHeavyMotors> out{};
  double largest = 1.0;
  for (int m = 0; m < kHeavyMotors; ++m) {
    for (int k = 0; k < 6; ++k)
      out[m] += kFactors[m][k] * (std::isfinite(axes[k]) ? std::clamp(axes[k], -1.0, 1.0) : 0.0);
    largest = std::max(largest, std::abs(out[m]));
  }
  for (double& o : out) o = kPwmNeutral_us + kPwmHalfRange_us * o / largest;
  return out;
}

const std::array<Thruster, kHeavyMotors>& heavy_thrusters() {
  static const std::array<Thruster, kHeavyMotors> thrusters = make_thrusters();
  return thrusters;
}

Wrench heavy_wrench(const std::array<double, kHeavyMotors>& thrust_n) {
  Wrench w = Wrench::Zero();
  for (int m = 0; m < kHeavyMotors; ++m) {
    const Thruster& t = heavy_thrusters()[m];
    const Eigen::Vector3d force = thrust_n[m] * t.axis;
    w.head<3>() += force;
    w.tail<3>() += t.position_m.cross(force);
  }
  return w;
}

}  // namespace pipescan::sim
