#include "pipescan/pipeline/live_config.h"

#include <algorithm>
#include <array>
#include <string_view>

#include "pipescan/io/config/pipeline_config.h"
#include "pipescan/io/ping_protocol/ping360_device.h"

namespace pipescan::pipeline {
namespace {

// The [live...] tables (docs/live.md); the estimator's are the pipeline config's.
constexpr std::string_view kLive = "live", kLinks = "live.links", kControl = "live.control",
                           kSticks = "live.sticks", kWatchdog = "live.watchdog", kPing360 = "live.ping360",
                           kPing1d = "live.ping1d", kDiscovery = "live.ping360_discovery";
constexpr std::array<std::string_view, 8> kLiveTables{kLive,     kLinks,   kControl, kSticks,
                                                      kWatchdog, kPing360, kPing1d,  kDiscovery};

void read_link_section(const io::ConfigFile& config, LiveOptions& o, std::vector<std::string>& errors) {
  io::ConfigSection links = config.section(kLinks);
  links.read("mavlink", o.mavlink);
  links.read("ping360", o.ping360);
  links.read("ping1d", o.ping1d);
  links.append_errors_to(errors);
  io::ConfigSection s = config.section(kLive);
  s.read("radius_m", o.estimator.radius_m);
  s.read("speed_of_sound_m_s", o.estimator.timeline.speed_of_sound_m_s);
  s.read("command_rate_hz", o.command_rate_hz);
  s.read("rc_override", o.rc_override);
  int mode = static_cast<int>(o.mode);
  s.read("mode", mode);
  o.mode = static_cast<std::uint32_t>(std::max(0, mode));
  s.read("forward_speed_m_s", o.forward_speed_m_s);
  s.read("forward_time_constant_s", o.forward_time_constant_s);
  s.read("back_off_effort", o.back_off_effort);
  s.append_errors_to(errors);
}

void read_control(const io::ConfigFile& config, core::CentringControllerOptions& c,
                  std::vector<std::string>& errors) {
  io::ConfigSection s = config.section(kControl);
  for (const auto& [key, field] : {std::pair{"kp_x_per_m", &c.kp_x_per_m},
                                   {"kd_x_s_per_m", &c.kd_x_s_per_m},
                                   {"kp_z_per_m", &c.kp_z_per_m},
                                   {"kd_z_s_per_m", &c.kd_z_s_per_m},
                                   {"ki_x_per_m_s", &c.ki_x_per_m_s},
                                   {"ki_z_per_m_s", &c.ki_z_per_m_s},
                                   {"integral_limit", &c.integral_limit},
                                   {"max_command_rate_per_s", &c.max_command_rate_per_s},
                                   {"depth_confidence_threshold", &c.depth_confidence_threshold},
                                   {"forward_command", &c.forward_command},
                                   {"forward_tolerance_m", &c.forward_tolerance_m},
                                   {"forward_target_z_m", &c.forward_target_z_m},
                                   {"kp_yaw_per_rad", &c.kp_yaw_per_rad},
                                   {"kd_yaw_s_per_rad", &c.kd_yaw_s_per_rad},
                                   {"confidence_scale_m2", &c.confidence_scale_m2},
                                   {"derivative_filter_tau_s", &c.derivative_filter_tau_s},
                                   {"max_command", &c.max_command}})
    s.read(key, *field);
  s.add_errors(core::validate(c));
  s.append_errors_to(errors);
}

void read_sticks_and_watchdog(const io::ConfigFile& config, LiveOptions& o,
                              std::vector<std::string>& errors) {
  io::ConfigSection sticks = config.section(kSticks);
  sticks.read("pilot_gain", o.sticks.pilot_gain);
  sticks.read("send_yaw", o.sticks.send_yaw);
  sticks.read("send_heave", o.sticks.send_heave);
  sticks.read("deadband_axis", o.sticks.deadband_axis);
  sticks.add_errors(core::validate(o.sticks));
  sticks.append_errors_to(errors);
  io::ConfigSection w = config.section(kWatchdog);
  core::LiveSupervisorOptions& v = o.supervisor;
  for (const auto& [key, field] : {std::pair{"ping360_timeout_s", &v.ping360_timeout_s},
                                   {"wall_range_timeout_s", &v.wall_range_timeout_s},
                                   {"ping1d_timeout_s", &v.ping1d_timeout_s},
                                   {"telemetry_timeout_s", &v.telemetry_timeout_s},
                                   {"confidence_scale_m2", &v.confidence_scale_m2},
                                   {"confidence_floor", &v.confidence_floor},
                                   {"confidence_grace_s", &v.confidence_grace_s},
                                   {"wall_clearance_m", &v.wall_clearance_m},
                                   {"back_off_margin_m", &v.back_off_margin_m},
                                   {"back_off_s", &v.back_off_s},
                                   {"max_run_s", &v.max_run_s},
                                   {"max_distance_m", &v.max_distance_m},
                                   {"max_depth_excursion_m", &v.max_depth_excursion_m},
                                   {"stop_neutral_s", &v.stop_neutral_s},
                                   {"auto_resume_s", &v.auto_resume_s},
                                   {"vehicle_lost_s", &v.vehicle_lost_s},
                                   {"no_wall_stop_s", &v.no_wall_stop_s}})
    w.read(key, *field);
  w.add_errors(core::validate(v));
  w.append_errors_to(errors);
}

void read_sonars(const io::ConfigFile& config, LiveOptions& o, std::vector<std::string>& errors) {
  io::ConfigSection p = config.section(kPing360);
  auto& s = o.ping360_link.settings;
  p.read("auto_transmit", o.ping360_link.auto_transmit);
  p.read("request_timeout_s", o.ping360_link.request_timeout_s);
  int gain = s.gain_setting, duration = s.transmit_duration, period = s.sample_period,
      frequency = s.transmit_frequency, samples = s.number_of_samples, start = s.start_angle,
      stop = s.stop_angle, steps = s.num_steps, delay = s.delay;
  for (const auto& [key, field] : {std::pair{"gain_setting", &gain},
                                   {"transmit_duration_us", &duration},
                                   {"sample_period_ticks", &period},
                                   {"transmit_frequency_khz", &frequency},
                                   {"number_of_samples", &samples},
                                   {"start_angle_grad", &start},
                                   {"stop_angle_grad", &stop},
                                   {"step_grad", &steps},
                                   {"delay_ms", &delay}})
    p.read(key, *field);
  auto in = [&](const char* key, int v, int lo, int hi) {
    if (v < lo || v > hi)
      p.add_errors({std::string("live.ping360.") + key + " = " + std::to_string(v) + ": must be in [" +
                    std::to_string(lo) + ", " + std::to_string(hi) + "]"});
  };
  using L = io::ping::Ping360Limits;
  in("gain_setting", gain, 0, L::kMaxGain);
  in("transmit_duration_us", duration, L::kMinTransmit_us, L::kMaxTransmit_us);
  in("sample_period_ticks", period, L::kMinSamplePeriodTicks, L::kMaxSamplePeriodTicks);
  in("transmit_frequency_khz", frequency, L::kMinFrequency_kHz, L::kMaxFrequency_kHz);
  in("number_of_samples", samples, L::kMinSamples, L::kMaxSamples);
  in("start_angle_grad", start, 0, L::kMaxAngleGrad);
  in("stop_angle_grad", stop, start, L::kMaxAngleGrad);
  in("step_grad", steps, 1, L::kMaxAutoStepGrad);
  in("delay_ms", delay, 0, L::kMaxAutoDelay_ms);
  s = {1,
       static_cast<std::uint8_t>(gain),
       static_cast<std::uint16_t>(duration),
       static_cast<std::uint16_t>(period),
       static_cast<std::uint16_t>(frequency),
       static_cast<std::uint16_t>(samples),
       static_cast<std::uint16_t>(start),
       static_cast<std::uint16_t>(stop),
       static_cast<std::uint8_t>(steps),
       static_cast<std::uint8_t>(delay)};
  p.append_errors_to(errors);
  io::ConfigSection d = config.section(kPing1d);
  d.read("request_rate_hz", o.ping1d_link.request_rate_hz);
  if (!(o.ping1d_link.request_rate_hz > 0.0 && o.ping1d_link.request_rate_hz <= 50.0))
    d.add_errors({"live.ping1d.request_rate_hz = " + std::to_string(o.ping1d_link.request_rate_hz) +
                  ": must be in (0, 50]"});
  d.append_errors_to(errors);
  io::ConfigSection f = config.section(kDiscovery);
  int port = o.ping360_discovery.sonar_port;
  f.read("broadcast", o.ping360_discovery.broadcast);
  f.read("sonar_port", port);
  f.read("timeout_s", o.ping360_discovery.timeout_s);
  f.read("resend_s", o.ping360_discovery.resend_s);
  if (port < 1 || port > 65535)
    f.add_errors({"live.ping360_discovery.sonar_port = " + std::to_string(port) + ": must be in [1, 65535]"});
  o.ping360_discovery.sonar_port = static_cast<std::uint16_t>(std::clamp(port, 1, 65535));
  f.add_errors(io::validate(o.ping360_discovery));
  f.append_errors_to(errors);
}

}  // namespace

std::vector<std::string> read_live_options(const io::ConfigFile& config, LiveOptions& o) {
  std::vector<std::string> errors;
  read_link_section(config, o, errors);
  read_control(config, o.control, errors);
  read_sticks_and_watchdog(config, o, errors);
  read_sonars(config, o, errors);
  for (auto& e : io::read_pipeline_options(config, o.estimator.ranges, o.estimator.tracker,
                                           o.estimator.timeline.nav, kLiveTables))
    errors.push_back(std::move(e));
  if (errors.empty()) {
    o.estimator.config = config;
    for (const std::string& e : validate(o)) errors.push_back(config.file().string() + ": " + e);
  }
  return errors;
}

io::Result<LiveOptions> load_live_options(const std::filesystem::path& file) {
  auto config = io::ConfigFile::load(file);
  if (!config) return tl::unexpected(config.error());
  LiveOptions options;
  const auto errors = read_live_options(*config, options);
  if (errors.empty()) return options;
  io::IoError error{file, io::kWholeFile, std::nullopt, "live", {}};
  for (std::size_t i = 0; i < errors.size(); ++i) error.what += (i ? "\n" : "") + errors[i];
  return tl::unexpected(error);
}

}  // namespace pipescan::pipeline
