#include "pipescan/core/nav/level_acceleration.h"

#include <cmath>

namespace pipescan::core {

Eigen::Vector2d level_acceleration(const Eigen::Vector3d& f, double roll_rad, double pitch_rad,
                                   double gravity_m_s2) {
  const double cr = std::cos(roll_rad), sr = std::sin(roll_rad);
  const double cp = std::cos(pitch_rad), sp = std::sin(pitch_rad);
  // f_ned = Ry(pitch) Rx(roll) f (ZYX Euler without the yaw): only its east and down parts are needed.
  const double roll_y = cr * f.y() - sr * f.z(), roll_z = sr * f.y() + cr * f.z();
  const double down = -sp * f.x() + cp * roll_z;
  return {roll_y, -(down + gravity_m_s2)};
}

}  // namespace pipescan::core
