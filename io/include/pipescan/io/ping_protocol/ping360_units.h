#pragma once
// The one place where Ping360 device units become SI: gradians to radians, 25 ns sample-period
// ticks to seconds, microseconds to seconds, kHz to Hz. The speed of sound is not in any Ping360
// message or log: it comes from a setting (Ping Viewer's default 1500 m/s) and travels with the
// profile. A device_data whose number_of_samples disagrees with its data length is reported,
// not guessed at. Pure functions, thread-safe.
#include <optional>
#include <string>

#include "pipescan/core/sonar/sonar_profile.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/ping_protocol/ping360_device.h"

namespace pipescan::io::ping {

inline constexpr double kPing360GradPerTurn = kGradPerTurn;
inline constexpr double kSamplePeriodTick_s = 25e-9;
inline constexpr double kDefaultSpeedOfSound_m_s = 1500.0;
// Water of any salinity and temperature a pipe holds lies well inside these bounds; outside them
// a value is a typo or a unit slip (km/s, ft/s).
inline constexpr double kMinSpeedOfSound_m_s = 1000.0, kMaxSpeedOfSound_m_s = 2000.0;

double grad_to_rad(double angle_grad);
double rad_to_grad(double angle_rad);
double sample_period_s(std::uint16_t sample_period_ticks);

// Implied one-way range of a ping: number_of_samples * sample_period * c / 2 (m).
double ping360_range_m(std::uint16_t number_of_samples, std::uint16_t sample_period_ticks,
                       double speed_of_sound_m_s = kDefaultSpeedOfSound_m_s);

// Why a device_data cannot be a profile ("number_of_samples = 1200 but data_length = 1198", "angle
// 65535 is not a head angle"), or nullopt when it can. An empty data array (a "move only" reply) is
// not a profile either.
std::optional<std::string> ping360_profile_problem(std::uint16_t angle_grad, std::uint16_t number_of_samples,
                                                   std::size_t data_length);

// The profile view of a device_data (intensity borrows m.data).
core::SonarProfile to_sonar_profile(const Ping360DeviceData& m, double t_s,
                                    double speed_of_sound_m_s = kDefaultSpeedOfSound_m_s);
core::SonarProfile to_sonar_profile(const Ping360AutoDeviceData& m, double t_s,
                                    double speed_of_sound_m_s = kDefaultSpeedOfSound_m_s);

// A Ping360 ping of either profile message, device_data (2300) or auto_device_data (2301, what
// auto-transmit firmware sends): the profile view (intensity borrows the message) and the device
// fields the readers print.
struct Ping360Ping {
  core::SonarProfile profile;
  std::uint16_t angle_grad = 0;
  std::uint16_t number_of_samples = 0;
  std::uint16_t sample_period_ticks = 0;
};

// The ping of message m; nullopt for any other message, or for a profile message that cannot be a
// profile (then *problem, if given, says why: ping360_profile_problem). Every reader of Ping360
// profiles goes through this.
std::optional<Ping360Ping> ping360_ping(const Message& m, double t_s,
                                        double speed_of_sound_m_s = kDefaultSpeedOfSound_m_s,
                                        std::string* problem = nullptr);

}  // namespace pipescan::io::ping
