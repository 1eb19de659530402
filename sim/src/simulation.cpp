#include "pipescan/sim/simulation.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "detail/option_text.h"
#include "pipescan/core/options_check.h"

namespace pipescan::sim {

std::vector<std::string> validate(const SimulationOptions& o) {
  using detail::rule;
  std::vector<std::string> e;
  if (!(o.duration_s > 0.0 && o.duration_s <= 3600.0))
    e.push_back(rule("SimulationOptions::duration_s", o.duration_s, "must be in (0, 3600]"));
  if (!(o.speed_of_sound_m_s >= 1300.0 && o.speed_of_sound_m_s <= 1700.0))
    e.push_back(
        rule("SimulationOptions::speed_of_sound_m_s", o.speed_of_sound_m_s, "must be in [1300, 1700]"));
  if (!(o.seed >= 0)) e.push_back(rule("SimulationOptions::seed", o.seed, "must be >= 0"));
  auto append = [&](std::vector<std::string> more) { e.insert(e.end(), more.begin(), more.end()); };
  append(validate(o.pipe));
  append(validate(o.trajectory));
  append(validate(o.ping360));
  append(validate(o.ping1d));
  append(validate(o.nav));
  if (o.trajectory.max_offset_m >= 0.8 * o.pipe.radius_m)
    e.push_back(
        rule("TrajectoryOptions::max_offset_m", o.trajectory.max_offset_m, "must be < 0.8 * pipe.radius_m"));
  return e;
}

namespace {

constexpr double kNever = std::numeric_limits<double>::infinity();

const SimulationOptions& checked(const SimulationOptions& o) {
  const std::vector<std::string> errors = validate(o);
  core::detail::throw_if_invalid(errors);
  return o;
}

}  // namespace

Eigen::Vector2d centre_offset_body_m(const PipeModel& pipe, const VehiclePose& pose) {
  const Eigen::Vector3d centre = pipe.centre_world_m(pose.position_world_m.y());
  const Eigen::Vector3d body = pose.body_to_world().transpose() * (centre - pose.position_world_m);
  return {body.x(), body.z()};
}

Simulation::Simulation(const SimulationOptions& options)
    : options_(checked(options)),
      pipe_(options_.pipe),
      trajectory_(options_.trajectory, pipe_, options_.duration_s, static_cast<std::uint64_t>(options_.seed)),
      ping360_(options_.ping360, options_.speed_of_sound_m_s, static_cast<std::uint64_t>(options_.seed)),
      ping1d_(options_.ping1d, options_.speed_of_sound_m_s, static_cast<std::uint64_t>(options_.seed)),
      nav_(options_.nav, static_cast<std::uint64_t>(options_.seed)) {
  ping360_buffer_.assign(static_cast<std::size_t>(ping360_.settings().number_of_samples), 0);
  ping1d_buffer_.assign(static_cast<std::size_t>(options_.ping1d.profile_samples), 0);
}

void Simulation::reset() {
  const auto seed = static_cast<std::uint64_t>(options_.seed);
  ping360_ = Ping360Model(options_.ping360, options_.speed_of_sound_m_s, seed);
  ping1d_ = Ping1dModel(options_.ping1d, options_.speed_of_sound_m_s, seed);
  nav_ = NavModel(options_.nav, seed);
  next_ping360_ = next_ping1d_ = next_nav_ = 0;
  sweep_ = {};
}

std::size_t Simulation::count_for(double rate_hz) const {
  // Event k is at k / rate; the small tolerance keeps t = duration itself despite rounding.
  return static_cast<std::size_t>(std::floor(options_.duration_s * rate_hz + 1e-9)) + 1;
}

std::optional<SimEvent> Simulation::next() {
  // Times are k / rate exactly (no accumulated sums), so long runs do not drift.
  const double t360 = next_ping360_ < ping360_count()
                          ? static_cast<double>(next_ping360_) / options_.ping360.ping_rate_hz
                          : kNever;
  const double t1d = next_ping1d_ < ping1d_count()
                         ? static_cast<double>(next_ping1d_) / options_.ping1d.ping_rate_hz
                         : kNever;
  const double tnav =
      next_nav_ < nav_count() ? static_cast<double>(next_nav_) / options_.nav.rate_hz : kNever;
  if (std::isinf(t360) && std::isinf(t1d) && std::isinf(tnav)) return std::nullopt;

  if (t360 <= t1d && t360 <= tnav) {
    Ping360Event ev;
    ev.index = next_ping360_++;
    ev.t_s = t360;
    ev.pose = trajectory_.pose(t360);
    const Ping360Options& scan = ping360_.options();
    const int angle = io::ping::next_sweep_angle_grad(io::ping::SweepRule::PingViewer, scan.start_angle_grad,
                                                      scan.stop_angle_grad, scan.step_grad, sweep_);
    ev.truth = ping360_.render(pipe_, ev.pose, angle, ping360_buffer_);
    const Ping360Settings& s = ping360_.settings();
    ev.device.mode = 1;
    ev.device.gain_setting = static_cast<std::uint8_t>(s.gain_setting);
    ev.device.angle = static_cast<std::uint16_t>(angle);
    ev.device.transmit_duration = static_cast<std::uint16_t>(s.transmit_duration_us);
    ev.device.sample_period = static_cast<std::uint16_t>(s.sample_period_ticks);
    ev.device.transmit_frequency = static_cast<std::uint16_t>(s.transmit_frequency_khz);
    ev.device.number_of_samples = static_cast<std::uint16_t>(s.number_of_samples);
    ev.device.data = ping360_buffer_;
    ev.profile.t_s = t360;
    ev.profile.angle_rad = io::ping::grad_to_rad(angle);
    ev.profile.sample_period_s = s.sample_period_s();
    ev.profile.speed_of_sound_m_s = options_.ping360.assumed_speed_of_sound_m_s;
    ev.profile.transmit_duration_s = s.transmit_duration_us * 1e-6;
    ev.profile.frequency_hz = s.transmit_frequency_khz * 1e3;
    ev.profile.gain_setting = s.gain_setting;
    ev.profile.intensity = ping360_buffer_;
    ev.centre_body_m = centre_offset_body_m(pipe_, ev.pose);
    return ev;
  }
  if (t1d <= tnav) {
    Ping1dEvent ev;
    ev.index = next_ping1d_++;
    ev.t_s = t1d;
    ev.pose = trajectory_.pose(t1d);
    ev.truth = ping1d_.render(pipe_, ev.pose, ev.device.distance, ping1d_buffer_);
    ev.device.profile_data = ping1d_buffer_;
    return ev;
  }
  NavEvent ev;
  ev.index = next_nav_++;
  ev.t_s = tnav;
  ev.pose = trajectory_.pose(tnav);
  ev.sample = nav_.sample(ev.pose);
  return ev;
}

}  // namespace pipescan::sim
