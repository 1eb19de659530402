#pragma once
// What the live module may do at each instant: drive the controller's commands, hold neutral, or
// disarm. The operator starts, pauses, resumes and stops; watchdogs (a silent sensor or telemetry, an
// estimate without confidence, a wall too close, the depth excursion) hold neutral, naming the cause
// that holds now, until it has cleared for auto_resume_s or the operator resumes; the limits, a
// lost vehicle and no wall anywhere (the pipe's end) stop the run. A stop is neutral briefly, then a disarm;
// a second stop disarms at once.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/centre/centring_controller.h"

namespace pipescan::core {

struct LiveSupervisorOptions {
  double ping360_timeout_s = 1.0;     // no Ping360 profile for this long: neutral
  double wall_range_timeout_s = 1.5;  // profiles, but none with a wall range (a blind sonar): neutral
  double ping1d_timeout_s = 1.0;      // no Ping1D reading
  double telemetry_timeout_s = 0.5;   // no depth or attitude from the autopilot
  // The estimate's confidence w = 1 / (1 + sigma^2 / confidence_scale_m2), the smaller of x and z: 4e-4
  // m^2 gives 0.5 at a 2 cm sd, so the 0.2 floor is a 4 cm sd (the hull clears a 46 cm pipe by 19 mm;
  // the paper's scale, 1 m^2, never falls below 0.5 in a pipe). Below the floor for the grace: neutral.
  double confidence_scale_m2 = 4e-4;
  double confidence_floor = 0.2;
  double confidence_grace_s = 1.0;
  double wall_clearance_m =
      0.005;  // the nearest wall point closer to the hull than this (a centred Heavy in 46 cm: 19 mm)
  // Held for a close wall, back away from it until the clearance is this much beyond wall_clearance_m
  // or for back_off_s at most (the wall points are a turn old: the push must not cross the pipe),
  // then neutral; 0 holds neutral at once. >= 0.
  double back_off_margin_m = 0.01;
  double back_off_s = 0.5;
  double max_run_s = 600.0;
  double max_distance_m = 100.0;
  double max_depth_excursion_m = 0.5;  // from the depth at the start
  double stop_neutral_s = 0.1;         // neutral sticks for this long, then disarm
  // A watchdog hold whose cause has stayed clear this long resumes by itself; 0: only the operator
  // resumes. An operator's pause never resumes by itself.
  double auto_resume_s = 1.0;
  double vehicle_lost_s = 5.0;  // no heartbeat this long: the vehicle is lost and the run stops
  // No wall range in any profile this long: out of the pipe's end (or a sonar gone blind): the run
  // stops. Longer than wall_range_timeout_s, which holds first.
  double no_wall_stop_s = 5.0;
};
std::vector<std::string> validate(const LiveSupervisorOptions& options);  // empty = valid

enum class LiveState { Idle, Running, Paused, Holding, Stopping, Stopped };
enum class LiveReason {
  None,
  Operator,
  Ping360Silent,
  NoWallRange,
  Ping1dSilent,
  TelemetrySilent,
  LowConfidence,
  WallClose,
  RunTime,
  Distance,
  DepthExcursion,
  SecondStop,
  NotOurGcs,
  NoVehicle,
  VehicleLost,
  NoWallAnywhere
};
std::string_view to_string(LiveState state);
std::string_view to_string(LiveReason reason);

// What the loop knows at an instant; times in the loop's clock (s).
struct LiveReadings {
  double t_s = 0.0;
  std::optional<double> last_ping360_s, last_ping1d_s, last_telemetry_s;
  std::optional<double> last_wall_range_s;  // the last Ping360 profile with a wall range
  std::optional<double> last_heartbeat_s;   // the autopilot's last HEARTBEAT
  std::optional<double> confidence;         // min(w_x, w_z) of the latest estimate; none before the first one
  std::optional<double> wall_clearance_m;   // nearest wall point to the hull
  double distance_m = 0.0;                  // along the pipe since the start
  std::optional<double> depth_m;
};

struct LiveDecision {
  LiveState state = LiveState::Idle;
  LiveReason reason = LiveReason::None;  // why it is not Running (the first cause)
  bool drive = false;                    // send the controller's commands
  bool back_off = false;                 // held for a close wall: push away from it (back_off_command)
  bool disarm = false;                   // send a disarm now (once)
};

// The push away from the nearest wall point (body section: x starboard, z up, about the hull's
// centre): sway and heave of `effort` (a share of full thrust) along the direction from the wall to the
// hull, nothing else. A wall point at the hull's centre gives no push.
CentringCommand back_off_command(double wall_x_m, double wall_z_m, double effort);

class LiveSupervisor {
 public:
  explicit LiveSupervisor(const LiveSupervisorOptions& options = {});  // throws std::invalid_argument
  void start(double t_s);
  void pause(double t_s);
  void resume(double t_s);         // from Paused or Holding; the watchdogs are rechecked at once
  void stop(double t_s);           // a second stop while stopping disarms at once
  void refuse(LiveReason reason);  // never drive this run (the vehicle would not take our sticks)
  LiveDecision update(const LiveReadings& readings);
  LiveState state() const { return state_; }
  LiveReason reason() const { return reason_; }

 private:
  LiveReason tripped(const LiveReadings& r);
  LiveSupervisorOptions options_;
  LiveState state_ = LiveState::Idle;
  LiveReason reason_ = LiveReason::None;
  double start_s_ = 0.0, stop_s_ = 0.0;
  std::optional<double> start_depth_m_, low_confidence_since_s_;
  double held_s_ = 0.0;                  // when the last watchdog tripped
  std::optional<double> clear_since_s_;  // a watchdog hold's cause has been clear since then
  void hold_or_resume(const LiveReadings& r);
  bool disarm_pending_ = false, disarm_sent_ = false;
};

}  // namespace pipescan::core
