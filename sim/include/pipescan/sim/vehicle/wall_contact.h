#pragma once
// The hull against the deformed pipe wall: points on the vehicle's bounding box that leave the water
// push back with a spring-damper along the wall's normal and a regularised Coulomb friction; every
// such point is a recorded contact (time, station, penetration). The pipe world of pipe_model.h maps
// to the vehicle's NED as north = along the pipe (y), east = starboard (x), down = -z.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "pipescan/sim/pipe_model.h"
#include "pipescan/sim/vehicle/rov_dynamics.h"

namespace pipescan::sim {

struct WallContactOptions {
  Eigen::Vector3d hull_size_m{0.457, 0.338, 0.254};  // length, width, height (ArduSub SITL's frame)
  double stiffness_n_m = 2000.0;                     // per hull point in contact
  double damping_n_s_m = 50.0;                       // per point, on the speed into the wall
  double friction = 0.3;                             // tangential / normal force
  double friction_slip_m_s = 0.01;                   // below this slip the friction ramps linearly
};
std::vector<std::string> validate(const WallContactOptions& options);  // empty = valid

struct Contact {
  double t_s = 0.0;
  double station_m = 0.0;
  double penetration_m = 0.0;    // how far the hull point is beyond the wall
  Eigen::Vector3d point_pipe_m;  // the hull point, pipe world
};

Eigen::Vector3d pipe_from_ned(const Eigen::Vector3d& ned_m);
Eigen::Vector3d ned_from_pipe(const Eigen::Vector3d& pipe_m);

class WallContact {
 public:
  WallContact(const PipeModel& pipe, const WallContactOptions& options = {});  // throws std::invalid_argument
  // The wall's wrench on the body (FRD, about the origin) in this state; the contacts are appended.
  Vector6d wrench(const RovState& state, double t_s, std::vector<Contact>& contacts) const;
  const std::vector<Eigen::Vector3d>& hull_points_body_m() const { return points_; }

 private:
  const PipeModel& pipe_;
  WallContactOptions options_;
  std::vector<Eigen::Vector3d> points_;  // the box's corners, edge midpoints and face centres
};

}  // namespace pipescan::sim
