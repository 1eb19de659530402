#pragma once
// The vehicle's motion through the simulated pipe: forward at a wandering speed, following the
// pipe axis with a first-order lag (so it drifts off-centre in bends), plus smooth seeded wander of
// the lateral and vertical offset and of roll, pitch and yaw (sums of sinusoids with random
// periods and phases). Offsets are bounded by max_offset_m. Precomputed on a fixed grid at
// construction and interpolated, so pose(t) is a pure, thread-safe function of t and the seed.
// Frames: world as in pipe_model.h; body x starboard, y forward, z up (the paper's robot frame).
// Angles (rad): roll + = starboard side down, pitch + = nose up, yaw + = nose to starboard (as an
// autopilot reports them); body rates are given in FRD (forward, right, down), as a gyro gives them.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pipescan/sim/pipe_model.h"

namespace pipescan::sim {

struct TrajectoryOptions {
  // Station of the body origin at t = 0 (m along the pipe).
  double start_station_m = 1.0;
  // Mean forward speed. The paper's traversals are slow; 0.25 m/s covers 7.5 m in 30 s.
  double forward_speed_m_s = 0.25;
  // Peak forward-speed wander (m/s) around the mean; must stay below the mean.
  double speed_wander_m_s = 0.03;
  // Initial offset of the body origin from the axis (m, world x and z); decays through the wander
  // terms only if the follow lag pulls it in, so use it for recovery-from-offset scenarios.
  double start_offset_x_m = 0.0;
  double start_offset_z_m = 0.0;
  // Peak wander of the offset from the axis (m). Raise for a sloppier controller.
  double lateral_wander_m = 0.04;
  double vertical_wander_m = 0.03;
  // Hard bound on the total offset from the axis (m); keeps the vehicle and its sonars inside.
  double max_offset_m = 0.08;
  // Periods of the wander sinusoids are drawn uniformly in [min, max] (s).
  double wander_min_period_s = 4.0;
  double wander_max_period_s = 20.0;
  // Number of sinusoids per wandering quantity; more gives a less periodic look.
  int wander_components = 4;
  // Peak attitude wander (rad) and the period band of its sinusoids (s).
  double roll_wander_rad = 0.03;
  double pitch_wander_rad = 0.03;
  double yaw_wander_rad = 0.05;
  double attitude_min_period_s = 2.0;
  double attitude_max_period_s = 10.0;
  // Time constant with which the vehicle follows the axis as it bends (s); 0 follows exactly.
  double follow_time_constant_s = 1.5;
  // The vehicle pitches and yaws with the axis slope (true) or keeps level and straight (false).
  bool align_with_axis = true;
  // Grid step of the precomputed trajectory (s); the pose is interpolated between grid points.
  double grid_step_s = 0.005;
};
std::vector<std::string> validate(const TrajectoryOptions& options);  // empty = valid

struct VehiclePose {
  double t_s = 0.0;
  Eigen::Vector3d position_world_m = Eigen::Vector3d::Zero();  // body origin
  double roll_rad = 0.0;
  double pitch_rad = 0.0;
  double yaw_rad = 0.0;
  Eigen::Vector3d rates_frd_rad_s = Eigen::Vector3d::Zero();  // body angular rate, FRD axes
  Eigen::Vector3d velocity_world_m_s = Eigen::Vector3d::Zero();
  // Rotation taking body (x starboard, y forward, z up) vectors to world vectors.
  Eigen::Matrix3d body_to_world() const;
  Eigen::Vector3d body_point_to_world(const Eigen::Vector3d& body_m) const {
    return position_world_m + body_to_world() * body_m;
  }
};

// Body-to-world rotation for the angle conventions above: Rz(-yaw) * Rx(pitch) * Ry(roll).
Eigen::Matrix3d body_to_world(double roll_rad, double pitch_rad, double yaw_rad);

class Trajectory {
 public:
  // Throws std::invalid_argument on invalid options; duration_s > 0.
  Trajectory(const TrajectoryOptions& options, const PipeModel& pipe, double duration_s, std::uint64_t seed);
  // Pose at t_s, clamped to [0, duration].
  VehiclePose pose(double t_s) const;
  double duration_s() const { return duration_s_; }

 private:
  struct Sample {
    Eigen::Vector3d position;
    Eigen::Vector3d attitude;  // roll, pitch, yaw
  };
  Sample sample_at(double t_s) const;
  TrajectoryOptions options_;
  double duration_s_ = 0.0;
  std::vector<Sample> grid_;
};

}  // namespace pipescan::sim
