#pragma once
// MAVLink telemetry in SI at the io edge: depth (m, down) = (p - p_surface) / (rho g) from a pressure
// message (or -VFR_HUD.alt), attitude (rad, NED) and body rates (rad/s) from ATTITUDE, gyro (rad/s) and
// accel (m/s^2) from RAW_IMU / SCALED_IMU2. ArduSub itself uses rho g = 9800 Pa/m x BARO_SPEC_GRAV
// (live-control.md §2.6); our default 997 kg/m^3 x g reads 0.23 % deeper (999.32 matches ArduSub).
// Free functions are pure; TelemetryConverter remembers the first pressure sample and is not
// thread-safe. Bad options throw std::invalid_argument.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/nav/nav_sample.h"
#include "pipescan/io/mavlink/frame.h"
#include "pipescan/io/mavlink/messages.h"

namespace pipescan::io::mavlink {

// Which message carries the depth sensor.
enum class DepthSource {
  ScaledPressure,   // baro instance 0: the water baro in ArduSub SITL, the enclosure baro on hardware
  ScaledPressure2,  // baro instance 1: the external Bar30 on a BlueROV2 (Pixhawk or Navigator)
  ScaledPressure3,  // baro instance 2 (ArduSub may report a temperature sensor here instead)
  VfrHudAlt,        // -VFR_HUD.alt: the EKF's altitude, = -depth only when the origin is at the surface
};
std::string_view to_string(DepthSource source);  // "scaled_pressure", ..., "vfr_hud_alt"
std::optional<DepthSource> parse_depth_source(std::string_view text);

struct TelemetryUnitsOptions {
  // The depth sensor. Hardware BlueROV2: SCALED_PRESSURE2 (the Bar30); ArduSub SITL makes every baro
  // a water baro, so SCALED_PRESSURE works there too.
  DepthSource depth_source = DepthSource::ScaledPressure2;
  // rho (kg/m^3): 997 is fresh water at 25 degC; sea water ~1025. A 1 % error in rho is a 1 % depth
  // error. ArduSub's own figure is 999.32 (9800 Pa/m / g). Valid 900..1100.
  double fluid_density_kg_m3 = 997.0;
  // g (m/s^2): standard gravity; local g varies by +-0.3 %. Valid 9.7..9.9.
  double gravity_m_s2 = 9.80665;
  // p_surface (Pa): the pressure read at the surface. 101325 is one standard atmosphere; weather
  // moves it by +-3 kPa (+-0.3 m of depth), so prefer surface_pressure_from_first_sample when the
  // log starts at the surface. Valid 50 kPa..120 kPa.
  double surface_pressure_pa = 101325.0;
  // Take p_surface from the first depth-source sample instead (like ArduSub's ground pressure at
  // boot). Wrong if the recording starts under water: depths then read relative to that point.
  bool surface_pressure_from_first_sample = false;
  // Only messages from this system / component become samples; nullopt = any. ArduSub's autopilot is
  // compid 1; BlueOS services on the same link are 191-194 and may send look-alike messages.
  std::optional<std::uint8_t> source_sysid;
  std::optional<std::uint8_t> source_compid = mav_component::kAutopilot1;
  // ArduPilot fills RAW_IMU with scaled values (mG, mrad/s, mgauss; §2.7). Other autopilots send
  // sensor counts, which cannot be converted without the sensor's scale: false makes RAW_IMU yield
  // no sample.
  bool raw_imu_is_scaled = true;

  bool operator==(const TelemetryUnitsOptions&) const = default;
};
// Empty when valid; otherwise one "TelemetryUnitsOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const TelemetryUnitsOptions& options);

// Conversions (the MAVLink unit is in each name).
inline constexpr double kPaPerHpa = 100.0;
inline constexpr double kStandardGravity_m_s2 = 9.80665;
constexpr double hpa_to_pa(double pressure_hpa) { return pressure_hpa * kPaPerHpa; }
constexpr double mrad_s_to_rad_s(double rate_mrad_s) { return rate_mrad_s * 1e-3; }
constexpr double milli_g_to_m_s2(double accel_mg) { return accel_mg * 1e-3 * kStandardGravity_m_s2; }
constexpr double cdeg_c_to_deg_c(double temperature_cdeg_c) { return temperature_cdeg_c * 1e-2; }
// (p - p_surface) / (rho g): metres below the surface, negative above it.
constexpr double depth_from_pressure_m(double pressure_pa, double surface_pressure_pa,
                                       double fluid_density_kg_m3, double gravity_m_s2) {
  return (pressure_pa - surface_pressure_pa) / (fluid_density_kg_m3 * gravity_m_s2);
}

// Roll, pitch, yaw of the body in NED (rad) and body rates (rad/s), from ATTITUDE.
struct AttitudeSample {
  double roll_rad = 0.0, pitch_rad = 0.0, yaw_rad = 0.0;
  double rollspeed_rad_s = 0.0, pitchspeed_rad_s = 0.0, yawspeed_rad_s = 0.0;
};

// What one telemetry message says, in SI. Only the parts its message carries are set.
struct TelemetrySample {
  double t_s = 0.0;         // the caller's clock (a tlog: seconds since the Unix epoch)
  std::uint32_t msgid = 0;  // the message behind the sample
  std::uint8_t sysid = 0, compid = 0;
  std::optional<double> time_boot_s;  // the autopilot's clock (time_boot_ms), when carried
  std::optional<double> depth_m;      // positive down
  std::optional<double> pressure_pa;  // absolute pressure behind depth_m
  std::optional<double> temperature_deg_c;
  std::optional<AttitudeSample> attitude;
  std::optional<Eigen::Vector3d> gyro_body_rad_s;  // RAW_IMU (IMU 0) or SCALED_IMU2 (IMU 1)
  std::optional<Eigen::Vector3d> accel_body_m_s2;  // specific force, ~(0, 0, -9.8) at rest
  std::optional<int> imu_instance;                 // 0 or 1 with gyro/accel
};

// The core-facing part: depth, attitude, body rates (ATTITUDE's rates, else the gyro's).
core::NavSample to_nav_sample(const TelemetrySample& sample);

class TelemetryConverter {
 public:
  explicit TelemetryConverter(const TelemetryUnitsOptions& options = {});  // throws std::invalid_argument
  // The sample a message gives, or nullopt when it carries no telemetry pipescan uses, comes from
  // another source, or is a pressure message other than the depth source.
  std::optional<TelemetrySample> convert(const FrameView& frame, const Message& message, double t_s);
  // p_surface in use: the option, or the first sample once seen (nullopt before it).
  std::optional<double> surface_pressure_pa() const;
  void reset();
  const TelemetryUnitsOptions& options() const { return options_; }

 private:
  TelemetryUnitsOptions options_;
  std::optional<double> first_pressure_pa_;
};

}  // namespace pipescan::io::mavlink
