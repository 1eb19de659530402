#include "pipescan/sim/nav_model.h"

#include <stdexcept>

#include "detail/option_text.h"
#include "pipescan/core/options_check.h"

namespace pipescan::sim {

std::vector<std::string> validate(const NavOptions& o) {
  using detail::rule;
  std::vector<std::string> e;
  const std::string p = "NavOptions::";
  auto need = [&](bool ok, const char* field, double v, const char* text) {
    if (!ok) e.push_back(rule(p + field, v, text));
  };
  need(o.rate_hz > 0.0 && o.rate_hz <= 1000.0, "rate_hz", o.rate_hz, "must be in (0, 1000]");
  need(o.fluid_density_kg_m3 > 500.0 && o.fluid_density_kg_m3 < 1500.0, "fluid_density_kg_m3",
       o.fluid_density_kg_m3, "must be in (500, 1500)");
  need(o.atmospheric_pressure_pa > 0.0, "atmospheric_pressure_pa", o.atmospheric_pressure_pa, "must be > 0");
  need(o.gravity_m_s2 > 0.0, "gravity_m_s2", o.gravity_m_s2, "must be > 0");
  need(o.depth_noise_m >= 0.0, "depth_noise_m", o.depth_noise_m, "must be >= 0");
  need(o.attitude_noise_rad >= 0.0, "attitude_noise_rad", o.attitude_noise_rad, "must be >= 0");
  need(o.gyro_noise_rad_s >= 0.0, "gyro_noise_rad_s", o.gyro_noise_rad_s, "must be >= 0");
  need(o.gyro_bias_rad_s >= 0.0, "gyro_bias_rad_s", o.gyro_bias_rad_s, "must be >= 0");
  need(o.accel_noise_m_s2 >= 0.0, "accel_noise_m_s2", o.accel_noise_m_s2, "must be >= 0");
  need(o.accel_bias_m_s2 >= 0.0, "accel_bias_m_s2", o.accel_bias_m_s2, "must be >= 0");
  need(o.attitude_bias_rad >= 0.0, "attitude_bias_rad", o.attitude_bias_rad, "must be >= 0");
  return e;
}

NavModel::NavModel(const NavOptions& options, std::uint64_t seed)
    : options_(options), rng_(seed, kStreamNav), accel_rng_(seed, kStreamAccel) {
  const std::vector<std::string> errors = validate(options);
  core::detail::throw_if_invalid(errors);
  for (int k = 0; k < 3; ++k) gyro_bias_[k] = rng_.uniform(-options.gyro_bias_rad_s, options.gyro_bias_rad_s);
  for (int k = 0; k < 3; ++k)
    accel_bias_[k] = accel_rng_.uniform(-options.accel_bias_m_s2, options.accel_bias_m_s2);
  roll_bias_rad_ = accel_rng_.uniform(-options.attitude_bias_rad, options.attitude_bias_rad);
  pitch_bias_rad_ = accel_rng_.uniform(-options.attitude_bias_rad, options.attitude_bias_rad);
}

Eigen::Vector3d NavModel::acceleration_world(const VehiclePose& pose) {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  if (last_pose_ && pose.t_s > last_pose_->t_s)
    a = (pose.velocity_world_m_s - last_pose_->velocity_world_m_s) / (pose.t_s - last_pose_->t_s);
  last_pose_ = pose;
  return a;
}

NavSample NavModel::sample(const VehiclePose& pose) {
  const NavOptions& o = options_;
  NavSample s;
  s.t_s = pose.t_s;
  s.true_depth_m = o.axis_depth_m - pose.position_world_m.z();
  s.depth_m = s.true_depth_m + rng_.normal(o.depth_noise_m);
  s.pressure_pa = o.atmospheric_pressure_pa + o.fluid_density_kg_m3 * o.gravity_m_s2 * s.depth_m;
  s.roll_rad = pose.roll_rad + rng_.normal(o.attitude_noise_rad) + roll_bias_rad_;
  s.pitch_rad = pose.pitch_rad + rng_.normal(o.attitude_noise_rad) + pitch_bias_rad_;
  s.yaw_rad = pose.yaw_rad + o.yaw_drift_rad_s * pose.t_s + rng_.normal(o.attitude_noise_rad);
  for (int k = 0; k < 3; ++k)
    s.gyro_frd_rad_s[k] = pose.rates_frd_rad_s[k] + gyro_bias_[k] + rng_.normal(o.gyro_noise_rad_s);
  // Specific force in the body (x starboard, y forward, z up), then FRD.
  const Eigen::Vector3d up(0.0, 0.0, o.gravity_m_s2);
  const Eigen::Vector3d f = pose.body_to_world().transpose() * (acceleration_world(pose) + up);
  const Eigen::Vector3d frd(f.y(), f.x(), -f.z());
  for (int k = 0; k < 3; ++k)
    s.accel_frd_m_s2[k] = frd[k] + accel_bias_[k] + accel_rng_.normal(o.accel_noise_m_s2);
  return s;
}

}  // namespace pipescan::sim
