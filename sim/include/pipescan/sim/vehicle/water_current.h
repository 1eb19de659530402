#pragma once
// The water's flow in the pipe: a steady speed along the axis (it follows the bends), seeded gusts
// (a sum of sinusoids of random periods and phases) and surges (a speed added over an interval, with
// smooth ramps), and a steady cross flow. Velocity in the vehicle's NED. Pure function of time and
// position; thread-safe.
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "pipescan/sim/pipe_model.h"

namespace pipescan::sim {

struct CurrentSurge {
  double start_s = 10.0;
  double duration_s = 5.0;
  double speed_m_s = 0.3;  // added along the axis; ramps in and out over ramp_s
  double ramp_s = 1.0;
};

struct WaterCurrentOptions {
  double along_pipe_m_s = 0.0;  // + flows from the entry (station 0) towards higher stations
  double gust_m_s = 0.0;        // peak of the gusts' sum, along the axis
  double cross_m_s = 0.0;       // a steady flow across the pipe, to starboard of the axis (a side load)
  double gust_min_period_s = 2.0, gust_max_period_s = 12.0;
  int gust_components = 3;
  std::vector<CurrentSurge> surge;
};
std::vector<std::string> validate(const WaterCurrentOptions& options);  // empty = valid

class WaterCurrent {
 public:
  WaterCurrent(const PipeModel& pipe, const WaterCurrentOptions& options, std::uint64_t seed);
  // Speed along the axis at t_s (m/s).
  double speed_m_s(double t_s) const;
  // The flow's velocity (NED) at a point given in NED.
  Eigen::Vector3d velocity_ned(double t_s, const Eigen::Vector3d& point_ned_m) const;

 private:
  const PipeModel& pipe_;
  WaterCurrentOptions options_;
  struct Gust {
    double amplitude_m_s, angular_rate_rad_s, phase_rad;
  };
  std::vector<Gust> gusts_;
};

// Unit tangent of the pipe's axis at a station, NED.
Eigen::Vector3d axis_direction_ned(const PipeModel& pipe, double station_m);

}  // namespace pipescan::sim
