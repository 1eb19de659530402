#include "pipescan/core/control/live_supervisor.h"

#include <cmath>

#include "pipescan/core/options_check.h"

namespace pipescan::core {
namespace {
constexpr double kMinVehicleLost_s = 2.0;  // two of ArduSub's 1 Hz heartbeats
}  // namespace

std::vector<std::string> validate(const LiveSupervisorOptions& o) {
  detail::OptionsCheck check("LiveSupervisorOptions");
  for (const auto& [name, v] : {std::pair{"ping360_timeout_s", o.ping360_timeout_s},
                                {"wall_range_timeout_s", o.wall_range_timeout_s},
                                {"ping1d_timeout_s", o.ping1d_timeout_s},
                                {"telemetry_timeout_s", o.telemetry_timeout_s},
                                {"confidence_grace_s", o.confidence_grace_s},
                                {"confidence_scale_m2", o.confidence_scale_m2},
                                {"max_run_s", o.max_run_s},
                                {"max_distance_m", o.max_distance_m},
                                {"max_depth_excursion_m", o.max_depth_excursion_m},
                                {"stop_neutral_s", o.stop_neutral_s}})
    check.rule(name, v, std::isfinite(v) && v > 0.0, "> 0");
  check.rule("vehicle_lost_s", o.vehicle_lost_s,
             std::isfinite(o.vehicle_lost_s) && o.vehicle_lost_s >= kMinVehicleLost_s,
             ">= 2 (ArduSub's heartbeat comes at 1 Hz)");
  check.rule("no_wall_stop_s", o.no_wall_stop_s,
             std::isfinite(o.no_wall_stop_s) && o.no_wall_stop_s > o.wall_range_timeout_s,
             "> wall_range_timeout_s (the hold comes first)");
  check.rule("auto_resume_s", o.auto_resume_s, std::isfinite(o.auto_resume_s) && o.auto_resume_s >= 0.0,
             ">= 0 (0: only the operator resumes)");
  check.rule("confidence_floor", o.confidence_floor,
             std::isfinite(o.confidence_floor) && o.confidence_floor >= 0.0 && o.confidence_floor < 1.0,
             "in [0, 1)");
  check.rule("wall_clearance_m", o.wall_clearance_m,
             std::isfinite(o.wall_clearance_m) && o.wall_clearance_m >= 0.0, ">= 0");
  check.rule("back_off_margin_m", o.back_off_margin_m,
             std::isfinite(o.back_off_margin_m) && o.back_off_margin_m >= 0.0, ">= 0");
  check.rule("back_off_s", o.back_off_s, std::isfinite(o.back_off_s) && o.back_off_s >= 0.0, ">= 0");
  return check.messages();
}

std::string_view to_string(LiveState s) {
  switch (s) {
    case LiveState::Idle:
      return "idle";
    case LiveState::Running:
      return "running";
    case LiveState::Paused:
      return "paused";
    case LiveState::Holding:
      return "holding";
    case LiveState::Stopping:
      return "stopping";
    case LiveState::Stopped:
      return "stopped";
  }
  return "?";
}

std::string_view to_string(LiveReason r) {
  switch (r) {
    case LiveReason::None:
      return "none";
    case LiveReason::Operator:
      return "operator";
    case LiveReason::Ping360Silent:
      return "no Ping360 profile";
    case LiveReason::NoWallRange:
      return "no wall range in the Ping360 profiles";
    case LiveReason::Ping1dSilent:
      return "no Ping1D reading";
    case LiveReason::TelemetrySilent:
      return "no telemetry";
    case LiveReason::LowConfidence:
      return "estimate confidence below the floor";
    case LiveReason::WallClose:
      return "wall within the clearance";
    case LiveReason::RunTime:
      return "run time limit";
    case LiveReason::Distance:
      return "distance limit";
    case LiveReason::DepthExcursion:
      return "depth excursion limit";
    case LiveReason::SecondStop:
      return "second stop";
    case LiveReason::NotOurGcs:
      return "SYSID_MYGCS is not our sysid";
    case LiveReason::NoVehicle:
      return "no autopilot answered";
    case LiveReason::VehicleLost:
      return "vehicle lost: no heartbeat";
    case LiveReason::NoWallAnywhere:
      return "no wall in any beam: the pipe's end, or a blind sonar";
  }
  return "?";
}

LiveSupervisor::LiveSupervisor(const LiveSupervisorOptions& options) : options_(options) {
  detail::throw_if_invalid(validate(options));
}

void LiveSupervisor::start(double t_s) {
  if (state_ != LiveState::Idle) return;
  state_ = LiveState::Running;
  reason_ = LiveReason::None;
  start_s_ = t_s;
}

void LiveSupervisor::pause(double) {  // from a hold too: then it never resumes by itself
  if (state_ != LiveState::Running && state_ != LiveState::Holding) return;
  state_ = LiveState::Paused;
  reason_ = LiveReason::Operator;
}

void LiveSupervisor::resume(double) {
  if (state_ != LiveState::Paused && state_ != LiveState::Holding) return;
  state_ = LiveState::Running;
  reason_ = LiveReason::None;
  low_confidence_since_s_.reset();
}

void LiveSupervisor::refuse(LiveReason reason) {
  state_ = LiveState::Stopped;
  reason_ = reason;
  disarm_pending_ = true;  // ours never armed it; the disarm ends the run as every stop does
}

void LiveSupervisor::stop(double t_s) {
  if (state_ == LiveState::Stopped) return;
  if (state_ == LiveState::Stopping) {
    reason_ = LiveReason::SecondStop;
    disarm_pending_ = true;
    return;
  }
  state_ = LiveState::Stopping;
  reason_ = LiveReason::Operator;
  stop_s_ = t_s;
}

CentringCommand back_off_command(double wall_x_m, double wall_z_m, double effort) {
  CentringCommand c;
  const double n = std::hypot(wall_x_m, wall_z_m);
  if (n <= 0.0) return c;
  c.sway = -effort * wall_x_m / n;
  c.heave = -effort * wall_z_m / n;
  return c;
}

LiveReason LiveSupervisor::tripped(const LiveReadings& r) {
  const LiveSupervisorOptions& o = options_;
  auto silent = [&](const std::optional<double>& last, double timeout) {
    return r.t_s - last.value_or(start_s_) > timeout;
  };
  if (silent(r.last_telemetry_s, o.telemetry_timeout_s)) return LiveReason::TelemetrySilent;
  if (silent(r.last_ping360_s, o.ping360_timeout_s)) return LiveReason::Ping360Silent;
  if (silent(r.last_ping1d_s, o.ping1d_timeout_s)) return LiveReason::Ping1dSilent;
  if (silent(r.last_wall_range_s, o.wall_range_timeout_s)) return LiveReason::NoWallRange;
  if (r.wall_clearance_m && *r.wall_clearance_m < o.wall_clearance_m) return LiveReason::WallClose;
  if (r.confidence && *r.confidence < o.confidence_floor) {  // none yet: no estimate to judge
    if (!low_confidence_since_s_) low_confidence_since_s_ = r.t_s;
    if (r.t_s - *low_confidence_since_s_ > o.confidence_grace_s) return LiveReason::LowConfidence;
  } else {
    low_confidence_since_s_.reset();
  }
  if (r.depth_m) {
    if (!start_depth_m_) start_depth_m_ = r.depth_m;
    if (std::abs(*r.depth_m - *start_depth_m_) > o.max_depth_excursion_m) return LiveReason::DepthExcursion;
  }
  return LiveReason::None;
}

// A watchdog hold names the cause that holds now, and ends once that has been clear for
// auto_resume_s (the sensors may come back one after another).
void LiveSupervisor::hold_or_resume(const LiveReadings& r) {
  const LiveReason why = tripped(r);
  // An estimate under the floor is no clear cause, whatever its grace (which only delays a trip).
  const bool low = r.confidence && *r.confidence < options_.confidence_floor;
  if (why != LiveReason::None || low) {
    if (why == LiveReason::WallClose && reason_ != LiveReason::WallClose) held_s_ = r.t_s;  // back off anew
    if (why != LiveReason::None) reason_ = why;
    clear_since_s_.reset();
    return;
  }
  if (!clear_since_s_) clear_since_s_ = r.t_s;
  if (options_.auto_resume_s > 0.0 && r.t_s - *clear_since_s_ >= options_.auto_resume_s) {
    state_ = LiveState::Running;
    reason_ = LiveReason::None;
  }
}

LiveDecision LiveSupervisor::update(const LiveReadings& r) {
  // The limits end the run from any driving or held state: neutral, then disarm.
  const bool started =
      state_ == LiveState::Running || state_ == LiveState::Paused || state_ == LiveState::Holding;
  if (started &&
      (r.t_s - start_s_ > options_.max_run_s || std::abs(r.distance_m) > options_.max_distance_m)) {
    stop(r.t_s);
    reason_ = r.t_s - start_s_ > options_.max_run_s ? LiveReason::RunTime : LiveReason::Distance;
  }
  const bool still = state_ != LiveState::Stopping;  // one stop a cycle: its neutral comes first
  if (started && still && r.last_heartbeat_s && r.t_s - *r.last_heartbeat_s > options_.vehicle_lost_s) {
    stop(r.t_s);
    reason_ = LiveReason::VehicleLost;
  } else if (started && still && r.t_s - r.last_wall_range_s.value_or(start_s_) > options_.no_wall_stop_s) {
    stop(r.t_s);
    reason_ = LiveReason::NoWallAnywhere;
  }
  if (state_ == LiveState::Holding) hold_or_resume(r);
  if (state_ == LiveState::Running) {
    if (const LiveReason why = tripped(r); why != LiveReason::None) {
      state_ = LiveState::Holding;
      reason_ = why;
      held_s_ = r.t_s;
      clear_since_s_.reset();
    }
  }
  if (state_ == LiveState::Stopping && (disarm_pending_ || r.t_s - stop_s_ >= options_.stop_neutral_s)) {
    state_ = LiveState::Stopped;
    disarm_pending_ = true;
  }
  LiveDecision d{state_, reason_, state_ == LiveState::Running, false, false};
  d.back_off = state_ == LiveState::Holding && reason_ == LiveReason::WallClose && r.wall_clearance_m &&
               *r.wall_clearance_m < options_.wall_clearance_m + options_.back_off_margin_m &&
               r.t_s - held_s_ < options_.back_off_s;
  if (disarm_pending_ && !disarm_sent_) {
    d.disarm = true;
    disarm_sent_ = true;
  }
  return d;
}

}  // namespace pipescan::core
