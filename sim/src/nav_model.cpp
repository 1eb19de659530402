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
  return e;
}

NavModel::NavModel(const NavOptions& options, std::uint64_t seed)
    : options_(options), rng_(seed, kStreamNav) {
  const std::vector<std::string> errors = validate(options);
  core::detail::throw_if_invalid(errors);
  for (int k = 0; k < 3; ++k) gyro_bias_[k] = rng_.uniform(-options.gyro_bias_rad_s, options.gyro_bias_rad_s);
}

NavSample NavModel::sample(const VehiclePose& pose) {
  const NavOptions& o = options_;
  NavSample s;
  s.t_s = pose.t_s;
  s.true_depth_m = o.axis_depth_m - pose.position_world_m.z();
  s.depth_m = s.true_depth_m + rng_.normal(o.depth_noise_m);
  s.pressure_pa = o.atmospheric_pressure_pa + o.fluid_density_kg_m3 * o.gravity_m_s2 * s.depth_m;
  s.roll_rad = pose.roll_rad + rng_.normal(o.attitude_noise_rad);
  s.pitch_rad = pose.pitch_rad + rng_.normal(o.attitude_noise_rad);
  s.yaw_rad = pose.yaw_rad + o.yaw_drift_rad_s * pose.t_s + rng_.normal(o.attitude_noise_rad);
  for (int k = 0; k < 3; ++k)
    s.gyro_frd_rad_s[k] = pose.rates_frd_rad_s[k] + gyro_bias_[k] + rng_.normal(o.gyro_noise_rad_s);
  return s;
}

}  // namespace pipescan::sim
