#pragma once
// The scenario runner: SimulationOptions (pipe, trajectory, Ping360, Ping1D, nav; one seed) ->
// events in time order, one per next() call: a Ping360 ping (device fields ready for
// io::ping::Ping360DeviceData, its SI profile, and the truth), a Ping1D reading, a depth/IMU sample.
// Pings come at ping360.ping_rate_hz, readings at ping1d.ping_rate_hz, nav at nav.rate_hz, all from
// t = 0 while t <= duration_s; equal times come out as Ping360, Ping1D, nav. Event spans borrow the
// runner's buffers, reused without allocation, and stay valid until the next call. Deterministic:
// the same options give the same events. Not thread-safe.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <variant>
#include <vector>

#include "pipescan/core/sonar/sonar_profile.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/ping_protocol/ping360_device.h"
#include "pipescan/sim/nav_model.h"
#include "pipescan/sim/ping1d_model.h"
#include "pipescan/sim/ping360_model.h"
#include "pipescan/sim/pipe_model.h"
#include "pipescan/sim/trajectory.h"

namespace pipescan::sim {

struct SimulationOptions {
  // One seed for everything; each model draws from its own stream of it.
  int seed = 1;
  // Length of the run (s); the paper's traversals: tens of seconds.
  double duration_s = 30.0;
  // True speed of sound in the water (m/s); the devices assume their own (Ping360 host 1500).
  double speed_of_sound_m_s = 1500.0;
  PipeOptions pipe;
  TrajectoryOptions trajectory;
  Ping360Options ping360;
  Ping1dOptions ping1d;
  NavOptions nav;
};
// All sub-structs' rules too; empty = valid.
std::vector<std::string> validate(const SimulationOptions& options);

struct Ping360Event {
  std::size_t index = 0;  // ping number from 0
  double t_s = 0.0;
  io::ping::Ping360DeviceData device;  // data borrows the runner's buffer
  core::SonarProfile profile;          // the same ping in SI (speed of sound = the host's assumed one)
  VehiclePose pose;                    // true vehicle pose at the ping
  Ping360Truth truth;
  // True pipe-centre offset in the body frame (m): the axis at the body origin's station, minus
  // the body origin, rotated into the body; x starboard, z up. The paper's (x0, z0).
  Eigen::Vector2d centre_body_m = Eigen::Vector2d::Zero();
};

struct Ping1dEvent {
  std::size_t index = 0;
  double t_s = 0.0;
  io::ping::Ping1dProfile device;  // profile_data borrows the runner's buffer
  VehiclePose pose;
  Ping1dTruth truth;
};

struct NavEvent {
  std::size_t index = 0;
  double t_s = 0.0;
  NavSample sample;
  VehiclePose pose;
};

using SimEvent = std::variant<Ping360Event, Ping1dEvent, NavEvent>;

// Pipe-centre offset in the body frame at the pose (see Ping360Event::centre_body_m).
Eigen::Vector2d centre_offset_body_m(const PipeModel& pipe, const VehiclePose& pose);

class Simulation {
 public:
  explicit Simulation(const SimulationOptions& options);  // throws std::invalid_argument
  // The next event, or nullopt after the last one.
  std::optional<SimEvent> next();
  // Back to t = 0 with fresh noise streams (the same events again).
  void reset();

  const SimulationOptions& options() const { return options_; }
  const PipeModel& pipe() const { return pipe_; }
  const Trajectory& trajectory() const { return trajectory_; }
  const Ping360Settings& ping360_settings() const { return ping360_.settings(); }
  // Event counts the whole run will produce.
  std::size_t ping360_count() const { return count_for(options_.ping360.ping_rate_hz); }
  std::size_t ping1d_count() const { return count_for(options_.ping1d.ping_rate_hz); }
  std::size_t nav_count() const { return count_for(options_.nav.rate_hz); }

 private:
  std::size_t count_for(double rate_hz) const;
  SimulationOptions options_;
  PipeModel pipe_;
  Trajectory trajectory_;
  Ping360Model ping360_;
  Ping1dModel ping1d_;
  NavModel nav_;
  std::size_t next_ping360_ = 0, next_ping1d_ = 0, next_nav_ = 0;
  io::ping::SweepState sweep_;  // the head's sweep, Ping Viewer's rule
  std::vector<std::uint8_t> ping360_buffer_;
  std::vector<std::uint8_t> ping1d_buffer_;
};

}  // namespace pipescan::sim
