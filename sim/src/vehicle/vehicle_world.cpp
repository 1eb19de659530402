#include "pipescan/sim/vehicle/vehicle_world.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "pipescan/core/options_check.h"

namespace pipescan::sim {

std::vector<std::string> validate(const VehicleWorldOptions& o) {
  core::detail::OptionsCheck check("VehicleWorldOptions");
  check.add(validate(o.body));
  check.add(validate(o.thruster));
  check.add(validate(o.contact));
  check.add(validate(o.current));
  check.add(validate(o.tether));
  check.rule("start_station_m", o.start_station_m, std::isfinite(o.start_station_m), "finite");
  check.rule("start_offset_x_m", o.start_offset_x_m, std::isfinite(o.start_offset_x_m), "finite");
  check.rule("start_offset_z_m", o.start_offset_z_m, std::isfinite(o.start_offset_z_m), "finite");
  check.rule("start_yaw_rad", o.start_yaw_rad, std::isfinite(o.start_yaw_rad), "finite");
  return check.messages();
}

namespace {
const VehicleWorldOptions& checked(const VehicleWorldOptions& options) {
  core::detail::throw_if_invalid(validate(options));
  return options;
}

std::array<T200Thruster, kHeavyMotors> make_motors(const T200Options& options) {
  std::array<T200Thruster, kHeavyMotors> motors{
      T200Thruster(options), T200Thruster(options), T200Thruster(options), T200Thruster(options),
      T200Thruster(options), T200Thruster(options), T200Thruster(options), T200Thruster(options)};
  return motors;
}
}  // namespace

VehicleWorld::VehicleWorld(const PipeModel& pipe, const VehicleWorldOptions& options, std::uint64_t seed)
    : pipe_(pipe),
      options_(checked(options)),
      dynamics_(options.body),
      wall_(pipe, options.contact),
      current_(pipe, options.current, seed),
      motors_(make_motors(options.thruster)) {
  efficiency_.fill(1.0);
  const Eigen::Vector3d start = pipe.centre_world_m(options.start_station_m) +
                                Eigen::Vector3d(options.start_offset_x_m, 0.0, options.start_offset_z_m);
  state_.pose.head<3>() = ned_from_pipe(start);
  state_.pose[5] = options.start_yaw_rad;
}

void VehicleWorld::step(const std::array<double, kHeavyMotors>& pwm_us) {
  const double dt = step_s();
  for (int m = 0; m < kHeavyMotors; ++m) thrust_n_[m] = efficiency_[m] * motors_[m].step(pwm_us[m], dt);
  Vector6d wrench = heavy_wrench(thrust_n_);

  step_contacts_.clear();
  wrench += wall_.wrench(state_, t_s_, step_contacts_);
  if (!step_contacts_.empty())
    contacts_.push_back(*std::max_element(
        step_contacts_.begin(), step_contacts_.end(),
        [](const Contact& a, const Contact& b) { return a.penetration_m < b.penetration_m; }));

  const Eigen::Matrix3d world_body = rotation_world_body(state_.pose[3], state_.pose[4], state_.pose[5]);
  const Eigen::Vector3d axis = axis_direction_ned(pipe_, station_m());
  const double speed_along = (world_body * state_.velocity.head<3>()).dot(axis);
  const double current = current_.speed_m_s(t_s_);
  const Eigen::Vector3d pull_body =
      world_body.transpose() * tether_force_ned(options_.tether, station_m(), speed_along, current, axis);
  wrench.head<3>() += pull_body;
  wrench.tail<3>() += options_.tether.attachment_body_m.cross(pull_body);

  dynamics_.advance(state_, wrench, dt, current_.velocity_ned(t_s_, state_.pose.head<3>()));
  t_s_ += dt;
}

VehiclePose VehicleWorld::pose() const { return pose_in_pipe(state_, t_s_); }

void VehicleWorld::set_thruster_efficiency(int motor, double efficiency) {
  efficiency_.at(static_cast<std::size_t>(motor)) = std::clamp(efficiency, 0.0, 1.0);
}

VehiclePose pose_in_pipe(const RovState& state, double t_s) {
  VehiclePose p;
  p.t_s = t_s;
  p.position_world_m = pipe_from_ned(state.pose.head<3>());
  p.roll_rad = state.pose[3];
  p.pitch_rad = state.pose[4];
  p.yaw_rad = state.pose[5];
  p.rates_frd_rad_s = state.velocity.tail<3>();
  p.velocity_world_m_s = pipe_from_ned(rotation_world_body(state.pose[3], state.pose[4], state.pose[5]) *
                                       state.velocity.head<3>());
  return p;
}

}  // namespace pipescan::sim
