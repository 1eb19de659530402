#pragma once
// The vehicle's acceleration in the level frame of the sections (x starboard, z up), from the
// accelerometer's specific force (FRD, m/s^2) and the attitude's roll and pitch (rad, NED): the
// force rotated level, gravity added back. Yaw does not enter: the frame turns with the heading.
// An attitude error leaks gravity into it (g x the error): the offline centre estimates that as bias.
#include <Eigen/Core>

namespace pipescan::core {

inline constexpr double kStandardGravity_m_s2 = 9.80665;

Eigen::Vector2d level_acceleration(const Eigen::Vector3d& specific_force_frd_m_s2, double roll_rad,
                                   double pitch_rad, double gravity_m_s2 = kStandardGravity_m_s2);

}  // namespace pipescan::core
