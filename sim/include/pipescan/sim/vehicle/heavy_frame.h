#pragma once
// The BlueROV2 Heavy's eight T200s: ArduSub's motor mixing (AP_Motors6DOF, vectored 6DOF frame) from
// the pilot's six axes to a pulse width per motor, and the body wrench of eight thrusts from the
// thrusters' positions and axes. Body frame FRD (x forward, y starboard, z down), SI units.
#include <Eigen/Core>
#include <array>

namespace pipescan::sim {

inline constexpr int kHeavyMotors = 8;

// The pilot's axes, each in [-1, 1] (ArduSub's roll, pitch, yaw, throttle = climb, forward, lateral).
struct MotorAxes {
  double roll = 0, pitch = 0, yaw = 0, climb = 0, forward = 0, lateral = 0;
};

// ArduSub's mixing: each motor's output is its factors times the axes; when one exceeds 1 in
// magnitude all are scaled down together. Output -1..1 maps to 1100..1900 us.
std::array<double, kHeavyMotors> mix_heavy_pwm_us(const MotorAxes& axes);

struct Thruster {
  Eigen::Vector3d position_m;  // body FRD
  Eigen::Vector3d axis;        // unit; a positive thrust pushes the vehicle along it
};
const std::array<Thruster, kHeavyMotors>& heavy_thrusters();

// Force (N) and moment (N m) about the body origin: (X, Y, Z, K, M, N).
using Wrench = Eigen::Matrix<double, 6, 1>;
Wrench heavy_wrench(const std::array<double, kHeavyMotors>& thrust_n);

}  // namespace pipescan::sim
