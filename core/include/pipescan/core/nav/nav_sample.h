#pragma once
// One navigation sample from the vehicle's own sensors, in SI: what the centre estimator and the
// timeline consume beside sonar profiles. Depth is positive down (m) from the surface pressure the
// io layer was configured with; attitude is roll, pitch, yaw (rad) of the body in NED, yaw from
// north (MAVLink ATTITUDE convention); rates are body angular rates about x, y, z (rad/s). Each
// part is present only when the message behind the sample carried it. Plain value, no heap.
#include <Eigen/Core>
#include <optional>

namespace pipescan::core {

struct NavSample {
  double t_s = 0.0;                                 // time on the caller's clock
  std::optional<double> depth_m;                    // positive down
  std::optional<Eigen::Vector3d> attitude_rpy_rad;  // roll, pitch, yaw
  std::optional<Eigen::Vector3d> rates_body_rad_s;  // p, q, r about body x, y, z
};

}  // namespace pipescan::core
