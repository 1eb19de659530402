#include "pipescan/core/centre/mounting.h"

#include <cmath>
#include <numbers>
#include <sstream>

namespace pipescan::core {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kRadPerClockHour = kTwoPi / 12.0;

double wrap_two_pi(double angle_rad) {
  double wrapped = std::fmod(angle_rad, kTwoPi);
  if (wrapped < 0.0) wrapped += kTwoPi;
  // fmod of a value just below 0 can round the sum up to exactly 2 pi.
  return wrapped >= kTwoPi ? 0.0 : wrapped;
}

void check_finite(std::vector<std::string>& errors, const char* field, double value) {
  if (!std::isfinite(value)) {
    std::ostringstream out;
    out << "SensorMountingOptions::" << field << " = " << value << ": must be finite";
    errors.push_back(out.str());
  }
}

}  // namespace

std::vector<std::string> validate(const SensorMountingOptions& options) {
  std::vector<std::string> errors;
  check_finite(errors, "ping360.x_m", options.ping360.x_m);
  check_finite(errors, "ping360.y_m", options.ping360.y_m);
  check_finite(errors, "ping360.z_m", options.ping360.z_m);
  check_finite(errors, "ping1d.x_m", options.ping1d.x_m);
  check_finite(errors, "ping1d.y_m", options.ping1d.y_m);
  check_finite(errors, "ping1d.z_m", options.ping1d.z_m);
  const double hour = options.ping360.zero_clock_hour;
  if (!(hour >= 0.0 && hour <= 12.0)) {
    std::ostringstream out;
    out << "SensorMountingOptions::ping360.zero_clock_hour = " << hour << ": must be in [0, 12]";
    errors.push_back(out.str());
  }
  return errors;
}

double ping360_beam_clock_angle_rad(const Ping360MountingOptions& mounting, double head_angle_rad) {
  const double sense = mounting.counter_clockwise ? -1.0 : 1.0;
  return wrap_two_pi(mounting.zero_clock_hour * kRadPerClockHour + sense * head_angle_rad);
}

Eigen::Vector2d clock_direction(double clock_angle_rad) {
  return {std::sin(clock_angle_rad), std::cos(clock_angle_rad)};
}

double clock_angle_of(const Eigen::Vector2d& point_m) {
  return wrap_two_pi(std::atan2(point_m.x(), point_m.y()));
}

std::optional<Eigen::Vector2d> ping360_wall_point(const Ping360MountingOptions& mounting,
                                                  double head_angle_rad, double range_m) {
  if (!std::isfinite(head_angle_rad) || !std::isfinite(range_m) || range_m < 0.0) return std::nullopt;
  const Eigen::Vector2d head(mounting.x_m, mounting.z_m);
  return head + range_m * clock_direction(ping360_beam_clock_angle_rad(mounting, head_angle_rad));
}

std::optional<Eigen::Vector2d> ping1d_wall_point(const Ping1dMountingOptions& mounting, double range_m) {
  if (!std::isfinite(range_m) || range_m < 0.0) return std::nullopt;
  return Eigen::Vector2d(mounting.x_m, mounting.z_m - range_m);
}

}  // namespace pipescan::core
