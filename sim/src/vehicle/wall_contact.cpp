#include "pipescan/sim/vehicle/wall_contact.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::sim {
namespace {

// The 26 points of a 3 x 3 x 3 grid on the box, less its centre: corners, edge midpoints, faces.
std::vector<Eigen::Vector3d> box_points(const Eigen::Vector3d& size_m) {
  std::vector<Eigen::Vector3d> points;
  for (int i = -1; i <= 1; ++i)
    for (int j = -1; j <= 1; ++j)
      for (int k = -1; k <= 1; ++k)
        if (i != 0 || j != 0 || k != 0) points.push_back(0.5 * size_m.cwiseProduct(Eigen::Vector3d(i, j, k)));
  return points;
}

}  // namespace

std::vector<std::string> validate(const WallContactOptions& o) {
  core::detail::OptionsCheck check("WallContactOptions");
  check.rule("hull_size_m", o.hull_size_m.transpose(),
             o.hull_size_m.allFinite() && (o.hull_size_m.array() > 0.0).all(), "each > 0");
  check.rule("stiffness_n_m", o.stiffness_n_m, std::isfinite(o.stiffness_n_m) && o.stiffness_n_m > 0.0,
             "> 0");
  check.rule("damping_n_s_m", o.damping_n_s_m, std::isfinite(o.damping_n_s_m) && o.damping_n_s_m >= 0.0,
             ">= 0");
  check.rule("friction", o.friction, std::isfinite(o.friction) && o.friction >= 0.0, ">= 0");
  check.rule("friction_slip_m_s", o.friction_slip_m_s,
             std::isfinite(o.friction_slip_m_s) && o.friction_slip_m_s > 0.0, "> 0");
  return check.messages();
}

Eigen::Vector3d pipe_from_ned(const Eigen::Vector3d& ned_m) { return {ned_m.y(), ned_m.x(), -ned_m.z()}; }
Eigen::Vector3d ned_from_pipe(const Eigen::Vector3d& pipe_m) { return {pipe_m.y(), pipe_m.x(), -pipe_m.z()}; }

WallContact::WallContact(const PipeModel& pipe, const WallContactOptions& options)
    : pipe_(pipe), options_(options), points_(box_points(options.hull_size_m)) {
  if (const auto errors = validate(options); !errors.empty()) throw std::invalid_argument(errors.front());
}

Vector6d WallContact::wrench(const RovState& s, double t_s, std::vector<Contact>& contacts) const {
  const Eigen::Matrix3d world_body = rotation_world_body(s.pose[3], s.pose[4], s.pose[5]);
  const Eigen::Vector3d position = s.pose.head<3>();
  const Eigen::Vector3d v = s.velocity.head<3>(), w = s.velocity.tail<3>();
  Vector6d total = Vector6d::Zero();
  for (const Eigen::Vector3d& p : points_) {
    const Eigen::Vector3d at_pipe = pipe_from_ned(position + world_body * p);
    const double penetration = pipe_.implicit_m(at_pipe);
    if (!(penetration > 0.0)) continue;
    const Eigen::Vector3d normal = ned_from_pipe(pipe_.normal_at(at_pipe));  // out of the water, NED
    const Eigen::Vector3d velocity = world_body * (v + w.cross(p));
    const double into = velocity.dot(normal);
    // Push back along the normal, never pull; friction against the slip along the wall.
    const double push = std::max(0.0, options_.stiffness_n_m * penetration + options_.damping_n_s_m * into);
    const Eigen::Vector3d slip = velocity - into * normal;
    const double slip_speed = slip.norm();
    const Eigen::Vector3d friction =
        slip_speed > 0.0
            ? Eigen::Vector3d(-options_.friction * push *
                              std::min(1.0, slip_speed / options_.friction_slip_m_s) * slip / slip_speed)
            : Eigen::Vector3d::Zero();
    const Eigen::Vector3d force_body = world_body.transpose() * (-push * normal + friction);
    total.head<3>() += force_body;
    total.tail<3>() += p.cross(force_body);
    contacts.push_back({t_s, at_pipe.y(), penetration, at_pipe});
  }
  return total;
}

}  // namespace pipescan::sim
