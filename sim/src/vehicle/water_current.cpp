#include "pipescan/sim/vehicle/water_current.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "pipescan/core/options_check.h"
#include "pipescan/sim/random.h"
#include "pipescan/sim/vehicle/wall_contact.h"

namespace pipescan::sim {
namespace {

constexpr std::uint64_t kGustStream = 41;
constexpr double kTangentStep_m = 0.05;

// 0 before 0, 1 after 1, smooth (C1) between.
double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

}  // namespace

std::vector<std::string> validate(const WaterCurrentOptions& o) {
  core::detail::OptionsCheck check("WaterCurrentOptions");
  check.rule("along_pipe_m_s", o.along_pipe_m_s,
             std::isfinite(o.along_pipe_m_s) && std::abs(o.along_pipe_m_s) <= 5.0, "within +-5 m/s");
  check.rule("gust_m_s", o.gust_m_s, std::isfinite(o.gust_m_s) && o.gust_m_s >= 0.0 && o.gust_m_s <= 5.0,
             "in [0, 5]");
  check.rule("cross_m_s", o.cross_m_s, std::isfinite(o.cross_m_s) && std::abs(o.cross_m_s) <= 1.0, "within +-1 m/s");
  check.rule("gust_min_period_s", o.gust_min_period_s,
             std::isfinite(o.gust_min_period_s) && o.gust_min_period_s > 0.0, "> 0");
  check.rule("gust_max_period_s", o.gust_max_period_s,
             std::isfinite(o.gust_max_period_s) && o.gust_max_period_s >= o.gust_min_period_s,
             ">= gust_min_period_s");
  check.rule("gust_components", o.gust_components, o.gust_components >= 1 && o.gust_components <= 16,
             "in [1, 16]");
  for (const CurrentSurge& s : o.surge) {
    check.rule("surge.start_s", s.start_s, std::isfinite(s.start_s) && s.start_s >= 0.0, ">= 0");
    check.rule("surge.duration_s", s.duration_s, std::isfinite(s.duration_s) && s.duration_s > 0.0, "> 0");
    check.rule("surge.speed_m_s", s.speed_m_s, std::isfinite(s.speed_m_s) && std::abs(s.speed_m_s) <= 5.0,
               "within +-5 m/s");
    check.rule("surge.ramp_s", s.ramp_s,
               std::isfinite(s.ramp_s) && s.ramp_s >= 0.0 && 2.0 * s.ramp_s <= s.duration_s,
               "in [0, duration_s / 2]");
  }
  return check.messages();
}

WaterCurrent::WaterCurrent(const PipeModel& pipe, const WaterCurrentOptions& options, std::uint64_t seed)
    : pipe_(pipe), options_(options) {
  core::detail::throw_if_invalid(validate(options));
  Rng rng(seed, kGustStream);
  for (int i = 0; i < options.gust_components; ++i) {
    const double period = rng.uniform(options.gust_min_period_s, options.gust_max_period_s);
    gusts_.push_back({options.gust_m_s / options.gust_components, 2.0 * std::numbers::pi / period,
                      rng.uniform(0.0, 2.0 * std::numbers::pi)});
  }
}

double WaterCurrent::speed_m_s(double t_s) const {
  double speed = options_.along_pipe_m_s;
  for (const Gust& g : gusts_) speed += g.amplitude_m_s * std::sin(g.angular_rate_rad_s * t_s + g.phase_rad);
  for (const CurrentSurge& s : options_.surge) {
    const double in =
        s.ramp_s > 0.0 ? smoothstep((t_s - s.start_s) / s.ramp_s) : (t_s >= s.start_s ? 1.0 : 0.0);
    const double end = s.start_s + s.duration_s;
    const double out = s.ramp_s > 0.0 ? smoothstep((end - t_s) / s.ramp_s) : (t_s < end ? 1.0 : 0.0);
    speed += s.speed_m_s * std::min(in, out);
  }
  return speed;
}

Eigen::Vector3d WaterCurrent::velocity_ned(double t_s, const Eigen::Vector3d& point_ned_m) const {
  const Eigen::Vector3d axis = axis_direction_ned(pipe_, pipe_from_ned(point_ned_m).y());
  const Eigen::Vector3d starboard = Eigen::Vector3d(-axis.y(), axis.x(), 0.0).normalized();  // NED: right of it
  return speed_m_s(t_s) * axis + options_.cross_m_s * starboard;
}

Eigen::Vector3d axis_direction_ned(const PipeModel& pipe, double station_m) {
  const Eigen::Vector3d ahead = pipe.centre_world_m(station_m + kTangentStep_m);
  const Eigen::Vector3d behind = pipe.centre_world_m(station_m - kTangentStep_m);
  return ned_from_pipe(ahead - behind).normalized();
}

}  // namespace pipescan::sim
