#pragma once
// Confidence-weighted centring and attitude control (paper: "Uncertainty-Aware Control Scaling",
// "Linear/Rotational Control Commands"). In: e_c = centre - robot in the body frame (m; x starboard, z up)
// with variances, height h = -depth (m), IMU attitude and rates. Out: commands in [-max, max] with
// ArduSub's RC senses (sway + starboard, surge + forward, heave + up, roll + starboard down, pitch + nose
// up, yaw + nose to starboard). Deterministic, noexcept, allocation-free, not thread-safe. The paper
// publishes no gains: ours are for a BlueROV2 Heavy and the sim2d experiment (docs/centre-estimation.md).
#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace pipescan::core {

struct CentringControllerOptions {
  // Lateral PD (Eq. u_x): K_Px per m, K_Dx per (m/s). 4 gives full sway at 25 cm off centre (half the
  // 46 cm pipe's radius is already close to the wall); K_D damps the vehicle's ~1 s lateral response.
  double kp_x_per_m = 4.0;
  double kd_x_s_per_m = 0.5;
  // Lateral integral (ours; the paper's is PD), per (m s): a steady side load without a steady error.
  // Anti-windup: it integrates only while the command is applied, the centre known and the output not
  // saturated towards the error, and its share of the command stays within integral_limit. >= 0.
  double ki_x_per_m_s = 0.0;
  // Depth-hold PD (Eq. u_z) on h* - h, same reasoning as lateral. >= 0.
  double kp_z_per_m = 4.0;
  double kd_z_s_per_m = 0.5;
  double ki_z_per_m_s = 0.0;    // depth integral, as the lateral one (ALT_HOLD has its own: keep 0). >= 0
  double integral_limit = 0.2;  // the most either integral adds to its command. [0, 1]
  // tau: h* <- h + e_z - h_trg only while w_z > tau (Eq. h*). With the paper's mixture (A = 1 m^2,
  // capped at 1 m^2) 0.5 holds the target only where sigma_z^2 is capped: the colinear peaks
  // themselves. The sim2d sweep: 0.55 costs 0.2-0.8 steps, 0.6 costs 0.5-1 step, 0.9 two steps
  // (withholding the depth target only delays a kinematic robot). [0, 1].
  double depth_confidence_threshold = 0.5;
  // Forward gating (Eq. u_y): surge = forward_command while ||e_c - (0, h_trg)|| < epsilon, else 0.
  double forward_command = 0.2;       // [-1, 1]; a gentle assist: the pipe is narrow
  double forward_tolerance_m = 0.05;  // epsilon, > 0; about the paper's convergence radius
  double forward_target_z_m = 0.0;    // h_trg: 0 for a point robot; also offsets the depth target (ours)
  // Roll and pitch PD (Eq. u_phi, u_theta), per rad and per (rad/s). >= 0.
  double kp_roll_per_rad = 2.0;
  double kd_roll_s_per_rad = 0.3;
  double kp_pitch_per_rad = 2.0;
  double kd_pitch_s_per_rad = 0.3;
  // Gyro-integrated yaw hold (Eq. psi_hat, u_psi), per rad and per (rad/s). >= 0.
  double kp_yaw_per_rad = 1.5;
  double kd_yaw_s_per_rad = 0.3;
  // Weight scale s in w = 1 / (1 + sigma^2 / s), m^2. 1 is the paper's formula (sigma^2 taken as a
  // plain number); cm-level variances then give w ~ 1, so ours uses a smaller s. > 0.
  double confidence_scale_m2 = 1.0;
  // Time constant of the first-order filter on differenced e_x and h (when no rate is supplied), s.
  // 0 = raw differences. >= 0.
  double derivative_filter_tau_s = 0.2;
  // Every command is clipped to [-max_command, max_command]. (0, 1].
  double max_command = 1.0;
  // Each command moves at most this much a second (a jerk-free thrust); 0 = no limit. >= 0.
  double max_command_rate_per_s = 0.0;
};

// Empty when valid; otherwise one "CentringControllerOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const CentringControllerOptions& options);

struct CentringInput {
  bool centre_valid = false;                                     // the estimator is initialised
  Eigen::Vector2d centre_body_m = Eigen::Vector2d::Zero();       // e_c = (e_x, e_z)
  Eigen::Vector2d centre_variance_m2 = Eigen::Vector2d::Ones();  // (sigma_x^2, sigma_z^2)
  std::optional<Eigen::Vector2d> centre_rate_body_m_s;           // d e_c / dt if known; else differenced
  double height_m = 0.0;                                         // h = -depth from the pressure sensor
  std::optional<double> vertical_rate_m_s;                       // dh/dt if known; else differenced
  bool applied = true;     // the last command reached the thrusters (false: held, paused: no integration)
  double roll_rad = 0.0;   // + = starboard down
  double pitch_rad = 0.0;  // + = nose up
  double roll_rate_rad_s = 0.0;
  double pitch_rate_rad_s = 0.0;
  double yaw_rate_rad_s = 0.0;  // gyro, + = nose to starboard
};

struct CentringCommand {
  double sway = 0.0;
  double surge = 0.0;
  double heave = 0.0;
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
  double weight_x = 0.0;  // w_x, w_z (Eq. conf-weights)
  double weight_z = 0.0;
  double height_target_m = 0.0;  // h*
  bool height_target_updated = false;
  bool forward_enabled = false;
  double yaw_estimate_rad = 0.0;  // psi_hat - psi_0
};

struct CentringControllerState {
  bool initialised = false;
  double height_target_m = 0.0;
  double yaw_estimate_rad = 0.0;
  bool has_last_centre = false;
  double last_centre_x_m = 0.0;
  double centre_rate_x_m_s = 0.0;
  bool has_last_height = false;
  double last_height_m = 0.0;
  double height_rate_m_s = 0.0;
  double integral_x_m_s = 0.0, integral_z_m_s = 0.0;  // of e_x and of h* - h
  std::array<double, 6> last_command{};  // sway, surge, heave, roll, pitch, yaw: the slew's start
};

class CentringController {
 public:
  // Throws std::invalid_argument when validate(options) is not empty.
  explicit CentringController(const CentringControllerOptions& options = {});

  // Forget everything; the next update takes its height as h* and its heading as psi_0.
  void reset();
  CentringCommand update(const CentringInput& input, double dt_s) noexcept;

  CentringControllerState state() const { return state_; }
  void restore(const CentringControllerState& state) { state_ = state; }
  const CentringControllerOptions& options() const { return options_; }

 private:
  // update()'s steps: the two attitude loops and yaw, the lateral loop and forward gate, depth, slew.
  void attitude(const CentringInput& input, double dt, CentringCommand& cmd) noexcept;
  void lateral(const CentringInput& input, double dt, CentringCommand& cmd) noexcept;
  void depth(const CentringInput& input, double height, double dt, CentringCommand& cmd) noexcept;
  void slew(bool applied, double dt, CentringCommand& cmd) noexcept;
  double clip(double v) const noexcept;  // to [-max_command, max_command]; non-finite -> 0
  // An integral's step with anti-windup; returns its share of the command.
  double integrate(double& integral, double error, double gain, double other, bool applied,
                   double dt) const noexcept;
  CentringControllerOptions options_;
  CentringControllerState state_;
};

}  // namespace pipescan::core
