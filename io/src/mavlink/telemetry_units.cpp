#include "pipescan/io/mavlink/telemetry_units.h"

#include <cmath>
#include <stdexcept>
#include <type_traits>

namespace pipescan::io::mavlink {
namespace {

constexpr double kSPerMs = 1e-3;

struct Range {
  double lo, hi;
};
constexpr Range kDensityRange{900.0, 1100.0};
constexpr Range kGravityRange{9.7, 9.9};
constexpr Range kSurfacePressureRange{50e3, 120e3};

void check_range(std::vector<std::string>& problems, const char* field, double value, Range r) {
  if (!(value >= r.lo && value <= r.hi)) {
    problems.push_back(std::string("TelemetryUnitsOptions::") + field + " = " + std::to_string(value) +
                       ": must be in " + std::to_string(r.lo) + ".." + std::to_string(r.hi));
  }
}

template <class Imu>
Eigen::Vector3d gyro_of(const Imu& m) {
  return {mrad_s_to_rad_s(m.xgyro), mrad_s_to_rad_s(m.ygyro), mrad_s_to_rad_s(m.zgyro)};
}
template <class Imu>
Eigen::Vector3d accel_of(const Imu& m) {
  return {milli_g_to_m_s2(m.xacc), milli_g_to_m_s2(m.yacc), milli_g_to_m_s2(m.zacc)};
}

}  // namespace

std::string_view to_string(DepthSource source) {
  switch (source) {
    case DepthSource::ScaledPressure:
      return "scaled_pressure";
    case DepthSource::ScaledPressure2:
      return "scaled_pressure2";
    case DepthSource::ScaledPressure3:
      return "scaled_pressure3";
    case DepthSource::VfrHudAlt:
      return "vfr_hud_alt";
  }
  return "?";
}

std::optional<DepthSource> parse_depth_source(std::string_view text) {
  for (const DepthSource s : {DepthSource::ScaledPressure, DepthSource::ScaledPressure2,
                              DepthSource::ScaledPressure3, DepthSource::VfrHudAlt}) {
    if (text == to_string(s)) return s;
  }
  return std::nullopt;
}

std::vector<std::string> validate(const TelemetryUnitsOptions& options) {
  std::vector<std::string> problems;
  check_range(problems, "fluid_density_kg_m3", options.fluid_density_kg_m3, kDensityRange);
  check_range(problems, "gravity_m_s2", options.gravity_m_s2, kGravityRange);
  check_range(problems, "surface_pressure_pa", options.surface_pressure_pa, kSurfacePressureRange);
  return problems;
}

core::NavSample to_nav_sample(const TelemetrySample& sample) {
  core::NavSample nav;
  nav.t_s = sample.t_s;
  nav.depth_m = sample.depth_m;
  if (sample.attitude) {
    const AttitudeSample& a = *sample.attitude;
    nav.attitude_rpy_rad = Eigen::Vector3d(a.roll_rad, a.pitch_rad, a.yaw_rad);
    nav.rates_body_rad_s = Eigen::Vector3d(a.rollspeed_rad_s, a.pitchspeed_rad_s, a.yawspeed_rad_s);
  } else if (sample.gyro_body_rad_s) {
    nav.rates_body_rad_s = sample.gyro_body_rad_s;
  }
  return nav;
}

TelemetryConverter::TelemetryConverter(const TelemetryUnitsOptions& options) : options_(options) {
  const auto problems = validate(options_);
  if (!problems.empty()) {
    std::string what = "TelemetryConverter:";
    for (const auto& p : problems) what += " " + p + ";";
    throw std::invalid_argument(what);
  }
}

void TelemetryConverter::reset() { first_pressure_pa_.reset(); }

std::optional<double> TelemetryConverter::surface_pressure_pa() const {
  if (options_.surface_pressure_from_first_sample) return first_pressure_pa_;
  return options_.surface_pressure_pa;
}

std::optional<TelemetrySample> TelemetryConverter::convert(const FrameView& frame, const Message& message,
                                                           double t_s) {
  if (options_.source_sysid && frame.sysid != *options_.source_sysid) return std::nullopt;
  if (options_.source_compid && frame.compid != *options_.source_compid) return std::nullopt;
  TelemetrySample s;
  s.t_s = t_s;
  s.msgid = message_id(message);
  s.sysid = frame.sysid;
  s.compid = frame.compid;

  auto pressure = [&](const ScaledPressure& m, DepthSource source) -> bool {
    if (options_.depth_source != source) return false;
    const double p_pa = hpa_to_pa(static_cast<double>(m.press_abs));
    if (!std::isfinite(p_pa)) return false;
    if (options_.surface_pressure_from_first_sample && !first_pressure_pa_) first_pressure_pa_ = p_pa;
    const double surface_pa = *surface_pressure_pa();
    s.time_boot_s = m.time_boot_ms * kSPerMs;
    s.pressure_pa = p_pa;
    s.depth_m = depth_from_pressure_m(p_pa, surface_pa, options_.fluid_density_kg_m3, options_.gravity_m_s2);
    s.temperature_deg_c = cdeg_c_to_deg_c(m.temperature);
    return true;
  };

  const bool used = std::visit(
      [&](const auto& m) -> bool {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, ScaledPressure>) {
          return pressure(m, DepthSource::ScaledPressure);
        } else if constexpr (std::is_same_v<T, ScaledPressure2>) {
          return pressure(m, DepthSource::ScaledPressure2);
        } else if constexpr (std::is_same_v<T, ScaledPressure3>) {
          return pressure(m, DepthSource::ScaledPressure3);
        } else if constexpr (std::is_same_v<T, VfrHud>) {
          if (options_.depth_source != DepthSource::VfrHudAlt || !std::isfinite(m.alt)) return false;
          s.depth_m = -static_cast<double>(m.alt);
          return true;
        } else if constexpr (std::is_same_v<T, Attitude>) {
          s.time_boot_s = m.time_boot_ms * kSPerMs;
          s.attitude = AttitudeSample{m.roll, m.pitch, m.yaw, m.rollspeed, m.pitchspeed, m.yawspeed};
          return true;
        } else if constexpr (std::is_same_v<T, RawImu>) {
          if (!options_.raw_imu_is_scaled) return false;
          s.gyro_body_rad_s = gyro_of(m);
          s.accel_body_m_s2 = accel_of(m);
          s.imu_instance = m.id;
          if (m.temperature != 0) s.temperature_deg_c = cdeg_c_to_deg_c(m.temperature);
          return true;
        } else if constexpr (std::is_same_v<T, ScaledImu2>) {
          s.time_boot_s = m.time_boot_ms * kSPerMs;
          s.gyro_body_rad_s = gyro_of(m);
          s.accel_body_m_s2 = accel_of(m);
          s.imu_instance = 1;
          if (m.temperature != 0) s.temperature_deg_c = cdeg_c_to_deg_c(m.temperature);
          return true;
        } else {
          return false;
        }
      },
      message);
  if (!used) return std::nullopt;
  return s;
}

}  // namespace pipescan::io::mavlink
