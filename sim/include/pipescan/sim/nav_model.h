#pragma once
// Depth (pressure sensor) and IMU samples of the simulated vehicle: depth from the body origin's
// world z under a surface at axis_depth_m above the pipe axis at station 0, pressure from fluid
// statics (p = p_atm + rho g depth, Pa); roll, pitch, yaw (rad, conventions of trajectory.h) and
// FRD gyro rates (rad/s), each with Gaussian noise; the gyro has a constant random bias and the
// yaw, having no magnetometer to hold it, drifts linearly. Deterministic per seed; not thread-safe.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pipescan/sim/random.h"
#include "pipescan/sim/trajectory.h"

namespace pipescan::sim {

struct NavOptions {
  double rate_hz = 30.0;               // paper: pressure and IMU at 30 Hz
  double axis_depth_m = 2.0;           // depth of world z = 0 (pipe axis at station 0)
  double fluid_density_kg_m3 = 997.0;  // fresh water at 25 C; 1025 for sea water
  double atmospheric_pressure_pa = 101325.0;
  double gravity_m_s2 = 9.80665;
  double depth_noise_m = 0.003;       // Bar30-class sensor: a few mm
  double attitude_noise_rad = 0.003;  // AHRS roll/pitch/yaw noise, 1 sigma
  double gyro_noise_rad_s = 0.005;    // per axis, 1 sigma
  double gyro_bias_rad_s = 0.002;     // bias per axis drawn once in [-b, b]
  double yaw_drift_rad_s = 0.0005;    // heading drift without a magnetometer
};
std::vector<std::string> validate(const NavOptions& options);  // empty = valid

struct NavSample {
  double t_s = 0.0;
  double depth_m = 0.0;
  double pressure_pa = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  Eigen::Vector3d gyro_frd_rad_s = Eigen::Vector3d::Zero();
  double true_depth_m = 0.0;
};

class NavModel {
 public:
  NavModel(const NavOptions& options, std::uint64_t seed);  // throws std::invalid_argument
  NavSample sample(const VehiclePose& pose);
  const NavOptions& options() const { return options_; }

 private:
  NavOptions options_;
  Rng rng_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
};

}  // namespace pipescan::sim
