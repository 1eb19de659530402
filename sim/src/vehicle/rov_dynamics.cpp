#include "pipescan/sim/vehicle/rov_dynamics.h"

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::sim {
namespace {

// A step shorter than this is left out: rounding of the caller's durations, not motion.
constexpr double kNegligibleStep_s = 1e-12;

bool all_non_negative(const Vector6d& v) { return v.allFinite() && (v.array() >= 0.0).all(); }

// Fossen's C(nu) nu for a diagonal M with the centre of gravity at the origin:
// [w x a ; v x a + w x b] with a = M11 v, b = M22 w.
Vector6d coriolis_of(const Vector6d& mass, const Eigen::Vector3d& v, const Eigen::Vector3d& w) {
  const Eigen::Vector3d a = mass.head<3>().cwiseProduct(v), b = mass.tail<3>().cwiseProduct(w);
  Vector6d c;
  c << w.cross(a), v.cross(a) + w.cross(b);
  return c;
}

}  // namespace

std::vector<std::string> validate(const RovDynamicsOptions& o) {
  core::detail::OptionsCheck check("RovDynamicsOptions");
  check.rule("mass_kg", o.mass_kg, std::isfinite(o.mass_kg) && o.mass_kg > 0.0, "> 0");
  check.rule("inertia_kg_m2", o.inertia_kg_m2.transpose(),
             o.inertia_kg_m2.allFinite() && (o.inertia_kg_m2.array() > 0.0).all(), "each > 0");
  check.rule("added_mass", o.added_mass.transpose(), all_non_negative(o.added_mass), "each >= 0");
  check.rule("linear_damping", o.linear_damping.transpose(), all_non_negative(o.linear_damping), "each >= 0");
  check.rule("quadratic_damping", o.quadratic_damping.transpose(), all_non_negative(o.quadratic_damping),
             "each >= 0");
  check.rule("weight_n", o.weight_n, std::isfinite(o.weight_n) && o.weight_n >= 0.0, ">= 0");
  check.rule("buoyancy_n", o.buoyancy_n, std::isfinite(o.buoyancy_n) && o.buoyancy_n >= 0.0, ">= 0");
  check.rule("buoyancy_above_gravity_m", o.buoyancy_above_gravity_m,
             std::isfinite(o.buoyancy_above_gravity_m), "finite");
  check.rule("step_s", o.step_s, std::isfinite(o.step_s) && o.step_s > 0.0 && o.step_s <= 0.005,
             "in (0, 0.005]: at least 200 Hz");
  return check.messages();
}

Eigen::Matrix3d rotation_world_body(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

RovDynamics::RovDynamics(const RovDynamicsOptions& options) : options_(options) {
  if (const auto errors = validate(options); !errors.empty()) throw std::invalid_argument(errors.front());
  mass_ << options.mass_kg, options.mass_kg, options.mass_kg, options.inertia_kg_m2;
  mass_ += options.added_mass;
}

Vector6d RovDynamics::restoring(const Vector6d& pose) const {
  const Eigen::Matrix3d body_world = rotation_world_body(pose[3], pose[4], pose[5]).transpose();
  const Eigen::Vector3d weight = body_world * Eigen::Vector3d(0.0, 0.0, options_.weight_n);
  const Eigen::Vector3d buoyancy = body_world * Eigen::Vector3d(0.0, 0.0, -options_.buoyancy_n);
  const Eigen::Vector3d centre_of_buoyancy(0.0, 0.0, -options_.buoyancy_above_gravity_m);  // up is -z
  Vector6d w;
  w << weight + buoyancy, centre_of_buoyancy.cross(buoyancy);
  return w;
}

// The rigid body's Coriolis terms on the velocity; the added mass's and the damping on the velocity
// through the water (Fossen 2011, ch. 10.3), so a uniform current alone turns nothing (no Munk
// moment). The current's own acceleration in the body frame is left out (second order here).
Vector6d RovDynamics::acceleration(const RovState& s, const Vector6d& wrench_body,
                                   const Eigen::Vector3d& current_ned_m_s) const {
  Vector6d relative = s.velocity;
  relative.head<3>() -= rotation_world_body(s.pose[3], s.pose[4], s.pose[5]).transpose() * current_ned_m_s;
  const Eigen::Vector3d w = s.velocity.tail<3>();
  const Vector6d coriolis = coriolis_of(mass_ - options_.added_mass, s.velocity.head<3>(), w) +
                            coriolis_of(options_.added_mass, relative.head<3>(), w);
  const Vector6d damping =
      (options_.linear_damping.array() + options_.quadratic_damping.array() * relative.array().abs())
          .matrix()
          .cwiseProduct(relative);
  return (wrench_body + restoring(s.pose) - coriolis - damping).cwiseQuotient(mass_);
}

RovState RovDynamics::derivative(const RovState& s, const Vector6d& wrench_body,
                                 const Eigen::Vector3d& current) const {
  const double roll = s.pose[3], pitch = s.pose[4], yaw = s.pose[5];
  const double cr = std::cos(roll), sr = std::sin(roll), cp = std::cos(pitch), tp = std::tan(pitch);
  Eigen::Matrix3d euler_rates;  // Euler ZYX rates from body rates (singular at pitch +-90 deg)
  euler_rates << 1.0, sr * tp, cr * tp, 0.0, cr, -sr, 0.0, sr / cp, cr / cp;
  RovState d;
  d.pose << rotation_world_body(roll, pitch, yaw) * s.velocity.head<3>(), euler_rates * s.velocity.tail<3>();
  d.velocity = acceleration(s, wrench_body, current);
  return d;
}

void RovDynamics::rk4(RovState& s, const Vector6d& wrench_body, const Eigen::Vector3d& current,
                      double h) const {
  auto plus = [](const RovState& x, const RovState& dx, double k) {
    return RovState{x.pose + k * dx.pose, x.velocity + k * dx.velocity};
  };
  const RovState k1 = derivative(s, wrench_body, current);
  const RovState k2 = derivative(plus(s, k1, h / 2), wrench_body, current);
  const RovState k3 = derivative(plus(s, k2, h / 2), wrench_body, current);
  const RovState k4 = derivative(plus(s, k3, h), wrench_body, current);
  s.pose += h / 6 * (k1.pose + 2 * k2.pose + 2 * k3.pose + k4.pose);
  s.velocity += h / 6 * (k1.velocity + 2 * k2.velocity + 2 * k3.velocity + k4.velocity);
}

void RovDynamics::advance(RovState& state, const Vector6d& wrench_body, double duration_s,
                          const Eigen::Vector3d& current_ned_m_s) const {
  if (!(duration_s > 0.0)) return;
  const double steps = std::floor(duration_s / options_.step_s);
  for (double k = 0; k < steps; ++k) rk4(state, wrench_body, current_ned_m_s, options_.step_s);
  const double rest = duration_s - steps * options_.step_s;
  if (rest > kNegligibleStep_s) rk4(state, wrench_body, current_ned_m_s, rest);
}

}  // namespace pipescan::sim
