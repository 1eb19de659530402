#pragma once
// Depth (pressure sensor) and IMU samples of the simulated vehicle: depth from the body origin's
// world z under a surface at axis_depth_m above the pipe axis at station 0, pressure from fluid
// statics (p = p_atm + rho g depth, Pa); roll, pitch, yaw (rad, conventions of trajectory.h) and
// FRD gyro rates (rad/s) and specific force (m/s^2, the body's acceleration less gravity), each with
// Gaussian noise and a constant random bias; the attitude has a constant bias, and the yaw, with no
// magnetometer to hold it, drifts linearly. Deterministic per seed; not thread-safe.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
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
  // The accelerometer (ArduSub's IMU, 1 mG steps in RAW_IMU): white noise and a bias per axis drawn
  // once in [-b, b], m/s^2 (3 mG and 4 mG); roll and pitch a bias drawn once in [-b, b] (0.2 deg).
  double accel_noise_m_s2 = 0.0294;
  double accel_bias_m_s2 = 0.0392;
  double attitude_bias_rad = 0.0035;
};
std::vector<std::string> validate(const NavOptions& options);  // empty = valid

struct NavSample {
  double t_s = 0.0;
  double depth_m = 0.0;
  double pressure_pa = 0.0;
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  Eigen::Vector3d gyro_frd_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_frd_m_s2 = Eigen::Vector3d::Zero();  // specific force, ~(0, 0, -g) at rest
  double true_depth_m = 0.0;
};

class NavModel {
 public:
  NavModel(const NavOptions& options, std::uint64_t seed);  // throws std::invalid_argument
  NavSample sample(const VehiclePose& pose);
  const NavOptions& options() const { return options_; }

 private:
  NavOptions options_;
  // The body's acceleration in the world frame: velocity differences between samples.
  Eigen::Vector3d acceleration_world(const VehiclePose& pose);
  Rng rng_, accel_rng_;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  double roll_bias_rad_ = 0.0, pitch_bias_rad_ = 0.0;
  std::optional<VehiclePose> last_pose_;
};

}  // namespace pipescan::sim
