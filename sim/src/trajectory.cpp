#include "pipescan/sim/trajectory.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "detail/option_text.h"
#include "pipescan/core/options_check.h"
#include "pipescan/sim/random.h"

namespace pipescan::sim {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Time step of the finite differences that give velocity and body rates (s).
constexpr double kDifferenceStep_s = 1e-3;

// A bounded smooth random signal: peak * sum_k w_k sin(2 pi t / T_k + phi_k) with sum w_k = 1.
struct Wander {
  std::vector<double> weight, omega, phase;
  double peak = 0.0;
  Wander(Rng& rng, int components, double peak_value, double min_period_s, double max_period_s)
      : peak(peak_value) {
    double total = 0.0;
    for (int k = 0; k < components; ++k) {
      weight.push_back(rng.uniform(0.5, 1.0));
      omega.push_back(kTwoPi / rng.uniform(min_period_s, max_period_s));
      phase.push_back(rng.uniform(0.0, kTwoPi));
      total += weight.back();
    }
    for (double& w : weight) w /= total;
  }
  double operator()(double t) const {
    double v = 0.0;
    for (std::size_t k = 0; k < weight.size(); ++k) v += weight[k] * std::sin(omega[k] * t + phase[k]);
    return peak * v;
  }
};

}  // namespace

Eigen::Matrix3d body_to_world(double roll_rad, double pitch_rad, double yaw_rad) {
  using Eigen::AngleAxisd;
  return (AngleAxisd(-yaw_rad, Eigen::Vector3d::UnitZ()) * AngleAxisd(pitch_rad, Eigen::Vector3d::UnitX()) *
          AngleAxisd(roll_rad, Eigen::Vector3d::UnitY()))
      .toRotationMatrix();
}

Eigen::Matrix3d VehiclePose::body_to_world() const {
  return sim::body_to_world(roll_rad, pitch_rad, yaw_rad);
}

std::vector<std::string> validate(const TrajectoryOptions& o) {
  using detail::rule;
  std::vector<std::string> e;
  if (!(o.forward_speed_m_s >= 0.0 && o.forward_speed_m_s <= 2.0))
    e.push_back(rule("TrajectoryOptions::forward_speed_m_s", o.forward_speed_m_s, "must be in [0, 2]"));
  if (!(o.speed_wander_m_s >= 0.0 && o.speed_wander_m_s <= o.forward_speed_m_s))
    e.push_back(
        rule("TrajectoryOptions::speed_wander_m_s", o.speed_wander_m_s, "must be in [0, forward_speed_m_s]"));
  if (!(o.lateral_wander_m >= 0.0))
    e.push_back(rule("TrajectoryOptions::lateral_wander_m", o.lateral_wander_m, "must be >= 0"));
  if (!(o.vertical_wander_m >= 0.0))
    e.push_back(rule("TrajectoryOptions::vertical_wander_m", o.vertical_wander_m, "must be >= 0"));
  if (!(o.max_offset_m > 0.0 && o.max_offset_m <= 0.2))
    e.push_back(rule("TrajectoryOptions::max_offset_m", o.max_offset_m, "must be in (0, 0.2]"));
  if (!(o.wander_min_period_s > 0.0))
    e.push_back(rule("TrajectoryOptions::wander_min_period_s", o.wander_min_period_s, "must be > 0"));
  if (!(o.wander_max_period_s >= o.wander_min_period_s))
    e.push_back(rule("TrajectoryOptions::wander_max_period_s", o.wander_max_period_s,
                     "must be >= wander_min_period_s"));
  if (!(o.wander_components >= 1 && o.wander_components <= 16))
    e.push_back(rule("TrajectoryOptions::wander_components", o.wander_components, "must be in [1, 16]"));
  for (auto [name, v] :
       {std::pair{"roll_wander_rad", o.roll_wander_rad}, std::pair{"pitch_wander_rad", o.pitch_wander_rad},
        std::pair{"yaw_wander_rad", o.yaw_wander_rad}})
    if (!(v >= 0.0 && v <= 0.5))
      e.push_back(rule(std::string("TrajectoryOptions::") + name, v, "must be in [0, 0.5]"));
  if (!(o.attitude_min_period_s > 0.0))
    e.push_back(rule("TrajectoryOptions::attitude_min_period_s", o.attitude_min_period_s, "must be > 0"));
  if (!(o.attitude_max_period_s >= o.attitude_min_period_s))
    e.push_back(rule("TrajectoryOptions::attitude_max_period_s", o.attitude_max_period_s,
                     "must be >= attitude_min_period_s"));
  if (!(o.follow_time_constant_s >= 0.0))
    e.push_back(rule("TrajectoryOptions::follow_time_constant_s", o.follow_time_constant_s, "must be >= 0"));
  if (!(o.grid_step_s > 0.0 && o.grid_step_s <= 0.05))
    e.push_back(rule("TrajectoryOptions::grid_step_s", o.grid_step_s, "must be in (0, 0.05]"));
  return e;
}

Trajectory::Trajectory(const TrajectoryOptions& options, const PipeModel& pipe, double duration_s,
                       std::uint64_t seed)
    : options_(options), duration_s_(duration_s) {
  std::vector<std::string> errors = validate(options);
  if (!(duration_s > 0.0)) errors.push_back(detail::rule("Trajectory duration_s", duration_s, "must be > 0"));
  core::detail::throw_if_invalid(errors);

  Rng rng(seed, kStreamTrajectory);
  const int k = options.wander_components;
  const Wander speed(rng, k, options.speed_wander_m_s, options.wander_min_period_s,
                     options.wander_max_period_s);
  const Wander lateral(rng, k, options.lateral_wander_m, options.wander_min_period_s,
                       options.wander_max_period_s);
  const Wander vertical(rng, k, options.vertical_wander_m, options.wander_min_period_s,
                        options.wander_max_period_s);
  const Wander roll(rng, k, options.roll_wander_rad, options.attitude_min_period_s,
                    options.attitude_max_period_s);
  const Wander pitch(rng, k, options.pitch_wander_rad, options.attitude_min_period_s,
                     options.attitude_max_period_s);
  const Wander yaw(rng, k, options.yaw_wander_rad, options.attitude_min_period_s,
                   options.attitude_max_period_s);

  const double dt = options.grid_step_s;
  // Two extra grid points past the end so interpolation and differences at t = duration stay inside.
  const std::size_t n = static_cast<std::size_t>(std::ceil(duration_s / dt)) + 3;
  grid_.reserve(n);
  double station = options.start_station_m;
  Eigen::Vector2d follow =
      pipe.centreline_m(station) + Eigen::Vector2d(options.start_offset_x_m, options.start_offset_z_m);
  const double alpha =
      options.follow_time_constant_s > 0.0 ? 1.0 - std::exp(-dt / options.follow_time_constant_s) : 1.0;
  constexpr double kSlopeStep_m = 0.01;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * dt;
    if (i > 0) {
      const double t_prev = t - dt;
      station += 0.5 * dt * (2.0 * options.forward_speed_m_s + speed(t_prev) + speed(t));
      const Eigen::Vector2d axis = pipe.centreline_m(station);
      // The initial offset decays with the same lag (a recovery); with no lag it is kept.
      if (options.follow_time_constant_s > 0.0) follow += alpha * (axis - follow);
    }
    const Eigen::Vector2d axis = pipe.centreline_m(station);
    Eigen::Vector2d offset = (options.follow_time_constant_s > 0.0
                                  ? follow - axis
                                  : Eigen::Vector2d(options.start_offset_x_m, options.start_offset_z_m)) +
                             Eigen::Vector2d(lateral(t), vertical(t));
    const double r = offset.norm();
    if (r > 0.0) offset *= options.max_offset_m * std::tanh(r / options.max_offset_m) / r;
    Sample s;
    s.position = Eigen::Vector3d(axis.x() + offset.x(), station, axis.y() + offset.y());
    double axis_yaw = 0.0, axis_pitch = 0.0;
    if (options.align_with_axis) {
      const Eigen::Vector2d slope =
          (pipe.centreline_m(station + kSlopeStep_m) - pipe.centreline_m(station - kSlopeStep_m)) /
          (2.0 * kSlopeStep_m);
      axis_yaw = std::atan(slope.x());
      axis_pitch = std::atan(slope.y());
    }
    s.attitude = Eigen::Vector3d(roll(t), axis_pitch + pitch(t), axis_yaw + yaw(t));
    grid_.push_back(s);
  }
}

Trajectory::Sample Trajectory::sample_at(double t_s) const {
  const double u = std::clamp(t_s, 0.0, duration_s_ + kDifferenceStep_s) / options_.grid_step_s;
  const std::size_t i = std::min(static_cast<std::size_t>(u), grid_.size() - 2);
  const double f = u - static_cast<double>(i);
  Sample s;
  s.position = (1.0 - f) * grid_[i].position + f * grid_[i + 1].position;
  s.attitude = (1.0 - f) * grid_[i].attitude + f * grid_[i + 1].attitude;
  return s;
}

VehiclePose Trajectory::pose(double t_s) const {
  const double t = std::clamp(t_s, 0.0, duration_s_);
  const Sample a = sample_at(t);
  const Sample b = sample_at(t + kDifferenceStep_s);
  VehiclePose p;
  p.t_s = t;
  p.position_world_m = a.position;
  p.roll_rad = a.attitude.x();
  p.pitch_rad = a.attitude.y();
  p.yaw_rad = a.attitude.z();
  p.velocity_world_m_s = (b.position - a.position) / kDifferenceStep_s;
  const Eigen::Matrix3d ra = sim::body_to_world(a.attitude.x(), a.attitude.y(), a.attitude.z());
  const Eigen::Matrix3d rb = sim::body_to_world(b.attitude.x(), b.attitude.y(), b.attitude.z());
  const Eigen::AngleAxisd delta(ra.transpose() * rb);                              // body-frame increment
  const Eigen::Vector3d w_flu = delta.axis() * delta.angle() / kDifferenceStep_s;  // x starboard, y fwd, z up
  p.rates_frd_rad_s = Eigen::Vector3d(w_flu.y(), w_flu.x(), -w_flu.z());
  return p;
}

}  // namespace pipescan::sim
