#include "pipescan/io/ping_protocol/ping360_units.h"

#include <numbers>

namespace pipescan::io::ping {
namespace {

constexpr double kMicro = 1e-6;
constexpr double kKilo = 1e3;

template <class M>
core::SonarProfile profile_of(const M& m, double t_s, double speed_of_sound_m_s) {
  core::SonarProfile p;
  p.t_s = t_s;
  p.angle_rad = grad_to_rad(m.angle % static_cast<int>(kPing360GradPerTurn));
  p.sample_period_s = sample_period_s(m.sample_period);
  p.speed_of_sound_m_s = speed_of_sound_m_s;
  p.transmit_duration_s = m.transmit_duration * kMicro;
  p.frequency_hz = m.transmit_frequency * kKilo;
  p.gain_setting = m.gain_setting;
  p.intensity = m.data;
  return p;
}

}  // namespace

double grad_to_rad(double angle_grad) { return angle_grad * (2.0 * std::numbers::pi / kPing360GradPerTurn); }
double rad_to_grad(double angle_rad) { return angle_rad * (kPing360GradPerTurn / (2.0 * std::numbers::pi)); }
double sample_period_s(std::uint16_t ticks) { return ticks * kSamplePeriodTick_s; }

double ping360_range_m(std::uint16_t number_of_samples, std::uint16_t sample_period_ticks,
                       double speed_of_sound_m_s) {
  return number_of_samples * sample_period_s(sample_period_ticks) * speed_of_sound_m_s / 2.0;
}

std::optional<std::string> ping360_profile_problem(std::uint16_t angle_grad, std::uint16_t number_of_samples,
                                                   std::size_t data_length) {
  if (angle_grad >= kPing360GradPerTurn)
    return "angle " + std::to_string(angle_grad) + " is not a head angle (0 to 399 gradians)";
  if (data_length == 0) return std::string("no samples (a move-only reply)");
  if (data_length != number_of_samples) {
    return "number_of_samples = " + std::to_string(number_of_samples) +
           " but data_length = " + std::to_string(data_length);
  }
  return std::nullopt;
}

core::SonarProfile to_sonar_profile(const Ping360DeviceData& m, double t_s, double c) {
  return profile_of(m, t_s, c);
}
core::SonarProfile to_sonar_profile(const Ping360AutoDeviceData& m, double t_s, double c) {
  return profile_of(m, t_s, c);
}

std::optional<Ping360Ping> ping360_ping(const Message& m, double t_s, double c, std::string* problem) {
  auto ping_of = [&](const auto& d) -> std::optional<Ping360Ping> {
    if (auto why = ping360_profile_problem(d.angle, d.number_of_samples, d.data.size())) {
      if (problem) *problem = std::move(*why);
      return std::nullopt;
    }
    return Ping360Ping{profile_of(d, t_s, c), d.angle, d.number_of_samples, d.sample_period};
  };
  if (const auto* d = std::get_if<Ping360DeviceData>(&m)) return ping_of(*d);
  if (const auto* a = std::get_if<Ping360AutoDeviceData>(&m)) return ping_of(*a);
  return std::nullopt;
}

}  // namespace pipescan::io::ping
