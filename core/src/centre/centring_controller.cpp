#include "pipescan/core/centre/centring_controller.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/centre/beam_covariance.h"
#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;

double finite_or_zero(double v) { return std::isfinite(v) ? v : 0.0; }

// First-order low-pass of a differenced signal; tau = 0 passes the raw difference.
double filtered_rate(double previous_rate, double raw_rate, double dt_s, double tau_s) {
  if (tau_s <= 0.0) return raw_rate;
  const double alpha = dt_s / (tau_s + dt_s);
  return previous_rate + alpha * (raw_rate - previous_rate);
}

}  // namespace

std::vector<std::string> validate(const CentringControllerOptions& o) {
  std::vector<std::string> errors;
  const std::pair<const char*, double> gains[] = {{"kp_x_per_m", o.kp_x_per_m},
                                                  {"kd_x_s_per_m", o.kd_x_s_per_m},
                                                  {"kp_z_per_m", o.kp_z_per_m},
                                                  {"kd_z_s_per_m", o.kd_z_s_per_m},
                                                  {"kp_roll_per_rad", o.kp_roll_per_rad},
                                                  {"kd_roll_s_per_rad", o.kd_roll_s_per_rad},
                                                  {"kp_pitch_per_rad", o.kp_pitch_per_rad},
                                                  {"kd_pitch_s_per_rad", o.kd_pitch_s_per_rad},
                                                  {"kp_yaw_per_rad", o.kp_yaw_per_rad},
                                                  {"kd_yaw_s_per_rad", o.kd_yaw_s_per_rad},
                                                  {"ki_x_per_m_s", o.ki_x_per_m_s},
                                                  {"ki_z_per_m_s", o.ki_z_per_m_s},
                                                  {"max_command_rate_per_s", o.max_command_rate_per_s},
                                                  {"derivative_filter_tau_s", o.derivative_filter_tau_s}};
  for (const auto& [name, value] : gains) {
    if (!(std::isfinite(value) && value >= 0.0))
      add_error(errors, "CentringControllerOptions", name, value, "must be finite and >= 0");
  }
  if (!(o.depth_confidence_threshold >= 0.0 && o.depth_confidence_threshold <= 1.0))
    add_error(errors, "CentringControllerOptions", "depth_confidence_threshold", o.depth_confidence_threshold,
              "must be in [0, 1]");
  if (!(o.forward_command >= -1.0 && o.forward_command <= 1.0))
    add_error(errors, "CentringControllerOptions", "forward_command", o.forward_command,
              "must be in [-1, 1]");
  if (!(std::isfinite(o.forward_tolerance_m) && o.forward_tolerance_m > 0.0))
    add_error(errors, "CentringControllerOptions", "forward_tolerance_m", o.forward_tolerance_m,
              "must be finite and > 0");
  if (!std::isfinite(o.forward_target_z_m))
    add_error(errors, "CentringControllerOptions", "forward_target_z_m", o.forward_target_z_m,
              "must be finite");
  if (!(std::isfinite(o.confidence_scale_m2) && o.confidence_scale_m2 > 0.0))
    add_error(errors, "CentringControllerOptions", "confidence_scale_m2", o.confidence_scale_m2,
              "must be finite and > 0");
  if (!(o.integral_limit >= 0.0 && o.integral_limit <= 1.0))
    add_error(errors, "CentringControllerOptions", "integral_limit", o.integral_limit, "must be in [0, 1]");
  if (!(o.max_command > 0.0 && o.max_command <= 1.0))
    add_error(errors, "CentringControllerOptions", "max_command", o.max_command, "must be in (0, 1]");
  return errors;
}

CentringController::CentringController(const CentringControllerOptions& options) : options_(options) {
  const auto errors = validate(options);
  detail::throw_if_invalid(errors);
}

void CentringController::reset() { state_ = CentringControllerState{}; }

double CentringController::clip(double v) const noexcept {
  return std::clamp(finite_or_zero(v), -options_.max_command, options_.max_command);
}

CentringCommand CentringController::update(const CentringInput& input, double dt_s) noexcept {
  CentringCommand cmd;
  const double dt = std::isfinite(dt_s) && dt_s > 0.0 ? dt_s : 0.0;
  const double height = finite_or_zero(input.height_m);
  if (!state_.initialised) {
    state_ = CentringControllerState{};
    state_.initialised = true;
    state_.height_target_m = height;
  }
  attitude(input, dt, cmd);
  lateral(input, dt, cmd);
  depth(input, height, dt, cmd);
  slew(input.applied, dt, cmd);
  return cmd;
}

// Gyro-integrated heading (Eq. psi_hat, psi_0 = 0 at the first update); roll and pitch towards level
// (Eq. u_phi, u_theta).
void CentringController::attitude(const CentringInput& input, double dt, CentringCommand& cmd) noexcept {
  const CentringControllerOptions& o = options_;
  const double yaw_rate = finite_or_zero(input.yaw_rate_rad_s);
  state_.yaw_estimate_rad += yaw_rate * dt;
  cmd.yaw_estimate_rad = state_.yaw_estimate_rad;
  cmd.yaw = clip(o.kp_yaw_per_rad * (0.0 - state_.yaw_estimate_rad) - o.kd_yaw_s_per_rad * yaw_rate);
  cmd.roll = clip(-o.kp_roll_per_rad * finite_or_zero(input.roll_rad) -
                  o.kd_roll_s_per_rad * finite_or_zero(input.roll_rate_rad_s));
  cmd.pitch = clip(-o.kp_pitch_per_rad * finite_or_zero(input.pitch_rad) -
                   o.kd_pitch_s_per_rad * finite_or_zero(input.pitch_rate_rad_s));
}

// Lateral (Eq. u_x): (K_P e_x + K_D e_x_dot + K_I int e_x) w_x; the depth target (Eq. h*) and the
// forward gate (Eq. u_y). Without a centre: no lateral or forward thrust, the derivative restarts.
void CentringController::lateral(const CentringInput& input, double dt, CentringCommand& cmd) noexcept {
  const CentringControllerOptions& o = options_;
  const double height = finite_or_zero(input.height_m);
  if (!(input.centre_valid && input.centre_body_m.allFinite())) {
    state_.has_last_centre = false;
    state_.centre_rate_x_m_s = 0.0;
    return;
  }
  const Eigen::Vector2d& e = input.centre_body_m;
  cmd.weight_x = confidence_weight(input.centre_variance_m2.x(), o.confidence_scale_m2);
  cmd.weight_z = confidence_weight(input.centre_variance_m2.y(), o.confidence_scale_m2);
  double rate_x = state_.centre_rate_x_m_s;
  if (input.centre_rate_body_m_s.has_value() && input.centre_rate_body_m_s->allFinite()) {
    rate_x = input.centre_rate_body_m_s->x();
  } else if (state_.has_last_centre && dt > 0.0) {
    rate_x = filtered_rate(state_.centre_rate_x_m_s, (e.x() - state_.last_centre_x_m) / dt, dt,
                           o.derivative_filter_tau_s);
  }
  state_.centre_rate_x_m_s = rate_x;
  state_.last_centre_x_m = e.x();
  state_.has_last_centre = true;
  const double pd = (o.kp_x_per_m * e.x() + o.kd_x_s_per_m * rate_x) * cmd.weight_x;
  const double i =
      integrate(state_.integral_x_m_s, e.x(), o.ki_x_per_m_s * cmd.weight_x, pd, input.applied, dt);
  cmd.sway = clip(pd + i);
  // h_trg offsets h* so that the forward gate and the depth hold aim at the same point (ours; the
  // paper's h* has no h_trg, i.e. h_trg = 0).
  if (cmd.weight_z > o.depth_confidence_threshold) {
    state_.height_target_m = height + e.y() - o.forward_target_z_m;
    cmd.height_target_updated = true;
  }
  const double gate = std::hypot(e.x(), e.y() - o.forward_target_z_m);
  cmd.forward_enabled = gate < o.forward_tolerance_m;
  cmd.surge = cmd.forward_enabled ? clip(o.forward_command) : 0.0;
}

// Depth hold (Eq. u_z) with derivative on the measurement: h* jumps when it is updated, and
// differentiating those jumps would kick the thrusters (the paper writes K_D (h*_dot - h_dot)).
void CentringController::depth(const CentringInput& input, double height, double dt,
                               CentringCommand& cmd) noexcept {
  const CentringControllerOptions& o = options_;
  double height_rate = state_.height_rate_m_s;
  if (input.vertical_rate_m_s.has_value() && std::isfinite(*input.vertical_rate_m_s)) {
    height_rate = *input.vertical_rate_m_s;
  } else if (state_.has_last_height && dt > 0.0) {
    height_rate = filtered_rate(state_.height_rate_m_s, (height - state_.last_height_m) / dt, dt,
                                o.derivative_filter_tau_s);
  }
  state_.height_rate_m_s = height_rate;
  state_.last_height_m = height;
  state_.has_last_height = true;
  cmd.height_target_m = state_.height_target_m;
  const double error = state_.height_target_m - height;
  const double pd = o.kp_z_per_m * error - o.kd_z_s_per_m * height_rate;
  cmd.heave = clip(pd + integrate(state_.integral_z_m_s, error, o.ki_z_per_m_s, pd, input.applied, dt));
}

// Anti-windup: no integration while the command does not reach the thrusters or while the output is
// saturated in the error's direction; the integral's share is clamped to integral_limit.
double CentringController::integrate(double& integral, double error, double gain, double other, bool applied,
                                     double dt) const noexcept {
  if (!(gain > 0.0)) return 0.0;
  const double limit = options_.integral_limit / gain;
  const bool saturated = std::abs(other + gain * integral) >= options_.max_command && other * error > 0.0;
  if (applied && !saturated && std::isfinite(error)) integral += error * dt;
  integral = std::clamp(integral, -limit, limit);
  return gain * integral;
}

// Each command within max_command_rate_per_s of the last one applied; a command that did not reach
// the thrusters (neutral was sent instead) starts the next from zero.
void CentringController::slew(bool applied, double dt, CentringCommand& cmd) noexcept {
  std::array<double*, 6> axes{&cmd.sway, &cmd.surge, &cmd.heave, &cmd.roll, &cmd.pitch, &cmd.yaw};
  const double step = options_.max_command_rate_per_s * dt;
  for (std::size_t k = 0; k < axes.size(); ++k) {
    double& last = state_.last_command[k];
    if (!applied) last = 0.0;
    if (options_.max_command_rate_per_s > 0.0) *axes[k] = std::clamp(*axes[k], last - step, last + step);
    last = applied ? *axes[k] : 0.0;  // held: neutral went out, the next step starts from it
  }
}

}  // namespace pipescan::core
