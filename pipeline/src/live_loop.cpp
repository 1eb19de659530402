#include "pipescan/pipeline/live_loop.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

#include "pipescan/core/centre/beam_covariance.h"
#include "pipescan/core/options_check.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/timeline/ping1d_track.h"
#include "pipescan/pipeline/live_estimator.h"

namespace pipescan::pipeline {
namespace {

namespace mav = io::mavlink;
namespace ping = io::ping;

constexpr double kArmDelay_s = 0.5;      // neutral sticks flow this long before the arm
constexpr double kHeartbeatAge_s = 3.0;  // a link shows DOWN after this long without a message
// Full thrust from rest in 0.2 s at the most; the 50 seeds' commands never step faster (same results).
constexpr double kLiveCommandRate_per_s = 5.0;
// Lateral gains well under the estimate's rate: it learns the sides twice a 3.8 s turn, a turn late.
// Ten seeds: K_P 1.0 / 0.8 / 0.6 / 0.4 / 0.2 per m gave 1691 / 1212 / 830 / 565 / 814 contact steps.
constexpr double kLiveKpX_per_m = 0.4, kLiveKdX_s_per_m = 0.1;
constexpr double kClearanceWindow_s = 5.0;  // wall points this recent count for the clearance
constexpr std::size_t kClearanceBins = 40;
constexpr double kAttitudeRate_hz = 20.0, kDepthRate_hz = 10.0;
constexpr double kParamRetry_s = 1.0, kParamWait_s = 3.0;  // SYSID_MYGCS asked again, then given up
constexpr const char* kGcsParam = "SYSID_MYGCS";
constexpr const char* kGainParam = "JS_GAIN_DEFAULT";

// Distance from a wall point to the hull's box in the body section (0 inside it).
double clearance_to_box(const Eigen::Vector2d& p, const Eigen::Vector2d& half) {
  return (p.cwiseAbs() - half).cwiseMax(0.0).norm();
}

std::string num(double v, int decimals = 4) {
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", decimals, v);
  return text;
}

}  // namespace

core::CentringControllerOptions live_control_defaults() {
  core::CentringControllerOptions o;
  o.kp_x_per_m = kLiveKpX_per_m;
  o.kd_x_s_per_m = kLiveKdX_s_per_m;
  o.max_command_rate_per_s = kLiveCommandRate_per_s;
  return o;
}

std::vector<std::string> validate(const LiveOptions& o) {
  core::detail::OptionsCheck check("LiveOptions");
  check.add(core::validate(o.control));
  check.add(core::validate(o.sticks));
  check.add(core::validate(o.supervisor));
  check.rule("command_rate_hz", o.command_rate_hz, o.command_rate_hz >= 5.0 && o.command_rate_hz <= 50.0,
             "in [5, 50] (ArduSub's pilot failsafe wants a steady stream)");
  check.rule("forward_speed_m_s", o.forward_speed_m_s, o.forward_speed_m_s > 0.0 && o.forward_speed_m_s < 3.0,
             "in (0, 3)");
  check.rule("forward_time_constant_s", o.forward_time_constant_s,
             o.forward_time_constant_s >= 0.0 && o.forward_time_constant_s < 10.0, "in [0, 10)");
  check.rule("back_off_effort", o.back_off_effort, o.back_off_effort > 0.0 && o.back_off_effort <= 1.0,
             "in (0, 1]");
  check.rule("mode", o.mode,
             o.mode == mav::sub_mode::kAltHold || o.mode == mav::sub_mode::kStabilize ||
                 o.mode == mav::sub_mode::kManual,
             "ALT_HOLD (2), STABILIZE (0) or MANUAL (19): modes that need no position");
  if (auto s = io::parse_udp_link(o.mavlink); !s) check.rule("mavlink", o.mavlink, false, s.error().what);
  if (o.ping360 == kDiscover)
    check.add(io::validate(o.ping360_discovery));
  else if (auto s = io::parse_sonar_link(o.ping360); !s)
    check.rule("ping360", o.ping360, false, s.error().what + " or discover");
  if (auto s = io::parse_sonar_link(o.ping1d); !s) check.rule("ping1d", o.ping1d, false, s.error().what);
  return check.messages();
}

struct LiveLoop::Impl {
  LiveOptions options;
  io::AutopilotLink mav;
  io::Ping360Link p360;
  io::Ping1dLink p1d;
  LiveEstimator estimator;
  core::CentringController controller;
  core::LiveSupervisor supervisor;
  LiveRecorder* recorder = nullptr;
  LiveStatus status;
  std::optional<double> last_ping360_s, last_wall_range_s, last_ping1d_s, depth_s, attitude_s, arm_at_s,
      last_command_s;
  double next_param_request_s = 0.0;
  double ping1d_speed_of_sound_m_s = ping::kDefaultSpeedOfSound_m_s;
  double next_command_s = 0.0;
  double speed_m_s = 0.0;  // the dead reckoning's along-pipe speed
  bool started = false, disarm_due = false, disarm_sent = false, sonar_stopped = false;
  // The latest wall point per clock bin of the beam, and its clearance to the hull.
  struct WallBin {
    std::optional<double> t_s;
    double clearance_m = 0.0;
    Eigen::Vector2d wall_body_m = Eigen::Vector2d::Zero();
  };
  std::array<WallBin, kClearanceBins> clearance{};

  Impl(const LiveOptions& o, io::AutopilotLink m, io::Ping360Link p, io::Ping1dLink d, LiveEstimator e)
      : options(o),
        mav(std::move(m)),
        p360(std::move(p)),
        p1d(std::move(d)),
        estimator(std::move(e)),
        controller(o.control),
        supervisor(o.supervisor) {}

  void on_ping360(double t_s, const ping::Message& m);
  void arm_when_ours(double t_s);
  void on_ping1d(double t_s, const ping::Message& m);
  void take_telemetry();
  std::optional<double> wall_clearance(double t_s) const;
  std::optional<Eigen::Vector2d> nearest_wall(double t_s) const;  // the point of that clearance
  core::CentringCommand control(double dt_s);
  void command(double t_s);
  void record(double t_s, bool sent);
};

io::Result<std::unique_ptr<LiveLoop>> LiveLoop::create(const LiveOptions& o, LiveRecorder* recorder) {
  if (const auto errors = validate(o); !errors.empty())
    return tl::unexpected(io::located_message(errors.front()));
  auto mav = io::AutopilotLink::open(*io::parse_udp_link(o.mavlink), o.autopilot);
  if (!mav) return tl::unexpected(mav.error());
  std::string ping360 = o.ping360;
  if (ping360 == kDiscover) {
    auto found = io::discover_ping360(o.ping360_discovery);
    if (!found) return tl::unexpected(found.error());
    ping360 = "udpout:" + io::to_string(found->endpoint);
  }
  auto p360 = io::Ping360Link::open(ping360, o.ping360_link);
  if (!p360) return tl::unexpected(p360.error());
  auto p1d = io::Ping1dLink::open(o.ping1d, o.ping1d_link);
  if (!p1d) return tl::unexpected(p1d.error());
  auto estimator = LiveEstimator::create(o.estimator);
  if (!estimator) return tl::unexpected(estimator.error());
  auto impl =
      std::make_unique<Impl>(o, std::move(*mav), std::move(*p360), std::move(*p1d), std::move(*estimator));
  impl->recorder = recorder;
  Impl* s = impl.get();
  s->status.mavlink_link = s->mav.link().name();
  s->status.auto_resume = o.supervisor.auto_resume_s > 0.0;
  s->status.ping360_link = s->p360.link().name();
  s->status.ping1d_link = s->p1d.link().name();
  s->p360.on_message = [s](double t, const ping::Message& m) { s->on_ping360(t, m); };
  s->p1d.on_message = [s](double t, const ping::Message& m) { s->on_ping1d(t, m); };
  if (recorder) {
    s->p360.on_frame = [recorder](double t, std::span<const std::uint8_t> f) {
      recorder->ping360_frame(t, f);
    };
    s->p1d.on_frame = [recorder](double t, std::span<const std::uint8_t> f) { recorder->ping1d_frame(t, f); };
    s->mav.on_frame = [recorder](double t, std::span<const std::uint8_t> f, bool) {
      recorder->mavlink_frame(t, f);
    };
  }
  return std::unique_ptr<LiveLoop>(new LiveLoop(std::move(impl)));
}

LiveLoop::LiveLoop(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
LiveLoop::~LiveLoop() = default;

void LiveLoop::Impl::on_ping360(double t_s, const ping::Message& m) {
  const PingOutput* out = nullptr;
  if (const auto* d = std::get_if<ping::Ping360DeviceData>(&m)) out = estimator.add_ping360(t_s, *d);
  if (const auto* a = std::get_if<ping::Ping360AutoDeviceData>(&m)) out = estimator.add_ping360(t_s, *a);
  if (!out) return;
  last_ping360_s = t_s;
  if (out->track_range_m) last_wall_range_s = t_s;
  ++status.profiles;
  if (out->wall_body_m) {
    const double turn = out->beam_clock_rad / (2.0 * M_PI);
    const auto bin =
        static_cast<std::size_t>(std::clamp(turn - std::floor(turn), 0.0, 0.999999) * kClearanceBins);
    clearance[bin] = {t_s, clearance_to_box(*out->wall_body_m, options.hull_half_size_m), *out->wall_body_m};
  }
}

// Read as the timeline reads a Ping1D log: its distance fields, rescaled from the device's own
// speed of sound (its speed_of_sound messages; 1500 m/s until one came) to the water's.
void LiveLoop::Impl::on_ping1d(double t_s, const ping::Message& m) {
  if (const auto c = io::timeline::ping1d_speed_of_sound_m_s(m)) ping1d_speed_of_sound_m_s = *c;
  const auto reading = io::timeline::ping1d_distance_fields(m);
  if (!reading) return;
  last_ping1d_s = t_s;
  ++status.readings;
  estimator.add_ping1d(
      t_s,
      io::timeline::ping1d_distance_m(reading->distance_mm, options.estimator.timeline.speed_of_sound_m_s,
                                      ping1d_speed_of_sound_m_s),
      reading->confidence_pct);
}

void LiveLoop::Impl::take_telemetry() {
  const io::AutopilotState& v = mav.state();
  if (v.depth_s && v.depth_s != depth_s) {
    depth_s = v.depth_s;
    ++status.telemetry;
    estimator.add_depth(*v.depth_s, *v.depth_m);
  }
  if (v.attitude_s && v.attitude_s != attitude_s) {
    attitude_s = v.attitude_s;
    ++status.telemetry;
    estimator.add_attitude(*v.attitude_s, *v.roll_rad, *v.pitch_rad, *v.yaw_rad);
  }
}

std::optional<double> LiveLoop::Impl::wall_clearance(double t_s) const {
  std::optional<double> nearest;
  for (const auto& c : clearance)
    if (c.t_s && t_s - *c.t_s <= kClearanceWindow_s)
      nearest = std::min(nearest.value_or(c.clearance_m), c.clearance_m);
  return nearest;
}

std::optional<Eigen::Vector2d> LiveLoop::Impl::nearest_wall(double t_s) const {
  const WallBin* nearest = nullptr;
  for (const auto& c : clearance)
    if (c.t_s && t_s - *c.t_s <= kClearanceWindow_s && (!nearest || c.clearance_m < nearest->clearance_m))
      nearest = &c;
  return nearest ? std::optional<Eigen::Vector2d>(nearest->wall_body_m) : std::nullopt;
}

core::CentringCommand LiveLoop::Impl::control(double dt_s) {
  core::CentringInput in;
  const io::AutopilotState& v = mav.state();
  if (const auto& e = estimator.last()) {
    in.centre_valid = e->track.output.estimate.initialised;
    in.centre_body_m = e->track.output.estimate.centre_body_m;
    in.centre_variance_m2 = e->track.output.control_variance_m2;
  }
  in.height_m = -v.depth_m.value_or(0.0);
  in.roll_rad = v.roll_rad.value_or(0.0);
  in.pitch_rad = v.pitch_rad.value_or(0.0);
  in.yaw_rate_rad_s = v.yaw_rate_rad_s;
  in.applied = status.decision.drive;  // held or paused, neutral goes out: the integrals wait
  return controller.update(in, dt_s);
}

void LiveLoop::Impl::command(double t_s) {
  const double dt_s = last_command_s ? t_s - *last_command_s : 1.0 / options.command_rate_hz;
  last_command_s = t_s;
  status.command = control(dt_s);
  const auto wall = nearest_wall(t_s);
  status.backing_off = status.decision.back_off && wall;
  if (status.backing_off)
    status.command = core::back_off_command(wall->x(), wall->y(), options.back_off_effort);
  const bool drive = status.decision.drive || status.backing_off;
  status.sticks = drive ? core::to_sticks(status.command, options.sticks) : core::kNeutralSticks;
  const double target_m_s = drive && status.command.forward_enabled ? options.forward_speed_m_s : 0.0;
  const double tau_s = options.forward_time_constant_s;
  const double before_m_s = speed_m_s;
  speed_m_s = tau_s > 0.0 ? target_m_s + (speed_m_s - target_m_s) * std::exp(-dt_s / tau_s) : target_m_s;
  status.distance_m += 0.5 * (before_m_s + speed_m_s) * dt_s;  // the lag's speed, trapezoid in time
  const bool send = started && !options.dry_run;
  if (send) {
    if (options.rc_override) {
      core::CentringCommand neutral;
      mav.send_rc_override(t_s, core::to_rc_override_us(drive ? status.command : neutral, options.sticks));
    } else {
      mav.send_sticks(t_s, status.sticks.x, status.sticks.y, status.sticks.z, status.sticks.r);
    }
    ++status.commands_sent;
  }
  if (disarm_due && !disarm_sent) {
    if (!options.dry_run) mav.arm(t_s, false);
    disarm_sent = true;
  }
  record(t_s, send);
}

void LiveLoop::Impl::record(double t_s, bool sent) {
  if (!recorder) return;
  const core::CentringCommand& c = status.command;
  const io::AutopilotState& v = mav.state();
  std::string row = num(t_s) + "," + std::string(core::to_string(status.decision.state)) + ",\"" +
                    std::string(core::to_string(status.decision.reason)) + "\"," + (v.armed ? "1" : "0") +
                    "," + std::to_string(v.mode) + ",";
  if (const auto& e = estimator.last()) {
    const auto& est = e->track.output;
    row += std::string(est.estimate.initialised ? "1" : "0") + "," + num(est.estimate.centre_body_m.x(), 5) +
           "," + num(est.estimate.centre_body_m.y(), 5) + "," + num(est.control_variance_m2.x(), 7) + "," +
           num(est.control_variance_m2.y(), 7);
  } else {
    row += "0,,,,";
  }
  auto age = [&](const std::optional<double>& last) { return last ? num(t_s - *last, 3) : std::string(); };
  row += "," + num(c.weight_x) + "," + num(c.weight_z) + "," + (v.depth_m ? num(*v.depth_m) : std::string()) +
         "," + num(c.height_target_m) + "," + (c.forward_enabled ? "1" : "0") + "," + num(c.sway) + "," +
         num(c.surge) + "," + num(c.heave) + "," + num(c.yaw) + "," + std::to_string(status.sticks.x) + "," +
         std::to_string(status.sticks.y) + "," + std::to_string(status.sticks.z) + "," +
         std::to_string(status.sticks.r) + "," + (sent ? "1" : "0") + "," + num(status.distance_m, 3) + "," +
         age(last_ping360_s) + "," + age(last_ping1d_s) + "," + age(attitude_s);
  recorder->controller_row(row);
}

// Drives only a vehicle whose SYSID_MYGCS is our sysid (ArduSub would drop our sticks in silence).
void LiveLoop::Impl::arm_when_ours(double t_s) {
  const auto& params = mav.state().params;
  if (const auto gain = params.find(kGainParam); gain != params.end())
    options.sticks.pilot_gain = std::clamp(static_cast<double>(gain->second), 0.25, 1.0);
  const auto gcs = params.find(kGcsParam);
  if (gcs == params.end() && t_s < *arm_at_s + kParamWait_s) {
    if (t_s >= next_param_request_s) {
      mav.request_param(t_s, kGcsParam);
      mav.request_param(t_s, kGainParam);
      next_param_request_s = t_s + kParamRetry_s;
    }
    return;
  }
  arm_at_s.reset();
  if (gcs == params.end() || std::lround(gcs->second) != options.autopilot.sysid) {
    const bool heard = mav.state().heartbeat_s.has_value() || gcs != params.end();
    supervisor.refuse(heard ? core::LiveReason::NotOurGcs : core::LiveReason::NoVehicle);
    return;
  }
  if (options.arm && !options.dry_run) mav.arm(t_s, true);
  supervisor.start(t_s);
}

void LiveLoop::start(double t_s) {
  Impl& s = *impl_;
  s.started = true;
  s.p360.start(t_s);
  if (!s.options.dry_run) {
    s.mav.request_interval(t_s, mav::msgid::kAttitude, kAttitudeRate_hz);
    s.mav.request_interval(t_s, mav::msgid::kScaledPressure2, kDepthRate_hz);
    s.mav.set_mode(t_s, s.options.mode);
  }
  s.arm_at_s = t_s + kArmDelay_s;
  s.mav.request_param(t_s, kGcsParam);
  s.mav.request_param(t_s, kGainParam);
  s.next_param_request_s = t_s + kParamRetry_s;
  s.next_command_s = t_s;
}

void LiveLoop::poll(double t_s) {
  Impl& s = *impl_;
  s.mav.poll(t_s);
  s.take_telemetry();  // before the sonars: a replay takes telemetry at a ping's time as before it
  s.p360.poll(t_s);
  s.p1d.poll(t_s);
  if (s.arm_at_s && t_s >= *s.arm_at_s) s.arm_when_ours(t_s);
  core::LiveReadings r;
  r.t_s = t_s;
  r.last_ping360_s = s.last_ping360_s;
  r.last_ping1d_s = s.last_ping1d_s;
  r.last_wall_range_s = s.last_wall_range_s;
  r.last_heartbeat_s = s.mav.state().heartbeat_s;
  r.last_telemetry_s =
      s.attitude_s && s.depth_s ? std::optional(std::min(*s.attitude_s, *s.depth_s)) : std::nullopt;
  if (const auto& e = s.estimator.last(); e && e->track.output.estimate.initialised) {
    const Eigen::Vector2d& var = e->track.output.control_variance_m2;
    const double scale = s.options.supervisor.confidence_scale_m2;
    r.confidence = std::min(core::confidence_weight(var.x(), scale), core::confidence_weight(var.y(), scale));
  }
  r.wall_clearance_m = s.status.wall_clearance_m = s.wall_clearance(t_s);
  r.distance_m = s.status.distance_m;
  r.depth_m = s.mav.state().depth_m;
  s.status.decision = s.supervisor.update(r);
  s.status.inputs = r;
  const auto& heartbeat_s = s.mav.state().heartbeat_s;  // ArduSub's come at 1 Hz
  s.status.mavlink_up = s.mav.link().connected() && heartbeat_s && t_s - *heartbeat_s <= kHeartbeatAge_s;
  // A link is up while its device speaks: a udpout link is always "connected", a dead sonar is not up.
  auto speaking = [&](const std::optional<double>& last) { return last && t_s - *last <= kHeartbeatAge_s; };
  s.status.ping360_up = s.p360.link().connected() && speaking(s.last_ping360_s);
  s.status.ping1d_up = s.p1d.link().connected() && speaking(s.last_ping1d_s);
  const core::LiveState state = s.status.decision.state;
  if ((state == core::LiveState::Stopping || state == core::LiveState::Stopped) && !s.sonar_stopped) {
    s.p360.stop(t_s);
    s.sonar_stopped = true;
  }
  if (s.status.decision.disarm) {
    s.disarm_due = true;
    s.next_command_s = t_s;  // neutral and the disarm go out now, not at the next cycle
  }
  s.status.t_s = t_s;
  s.status.vehicle = s.mav.state();
  s.status.estimate = s.estimator.last();
  if (s.started && t_s >= s.next_command_s) {
    s.command(t_s);
    s.next_command_s += 1.0 / s.options.command_rate_hz;
    if (s.next_command_s < t_s) s.next_command_s = t_s;
  }
  if (s.recorder) s.recorder->tick(t_s);
}

void LiveLoop::stop(double t_s) { impl_->supervisor.stop(t_s); }
void LiveLoop::pause(double t_s) { impl_->supervisor.pause(t_s); }
void LiveLoop::resume(double t_s) { impl_->supervisor.resume(t_s); }
bool LiveLoop::finished() const {
  return impl_->supervisor.state() == core::LiveState::Stopped && impl_->disarm_sent;
}
const LiveStatus& LiveLoop::status() const { return impl_->status; }
double LiveLoop::next_command_s() const { return impl_->next_command_s; }
std::array<int, 3> LiveLoop::fds() {
  return {impl_->mav.link().fd(), impl_->p360.link().fd(), impl_->p1d.link().fd()};
}

}  // namespace pipescan::pipeline
