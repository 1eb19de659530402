#pragma once
// Acoustic model of a nose-mounted Ping360 in the simulated pipe: one 8-bit intensity profile per
// head angle, shaped like the real device's (calibration: docs/simulator.md). Per ping: transducer
// ring-down; the wall echo integrated over the beam (rays across a 2 x 25 deg cone, Gaussian beam
// pattern), each ray's echo the transmit pulse convolved with the receiver response, scaled by
// spreading, absorption and a Lambert + specular backscatter law; later, weaker multipath copies
// (wall-vehicle-wall double bounce, specular bounce to the far wall); correlated Rayleigh speckle,
// complex receiver noise, the device's baseline subtraction, gain and uint8 saturation; dropout and
// interference pings. Device settings (samples, 25 ns ticks, us, kHz, gradians) are the wire's, as
// this is an emulator of the device; the truth is SI. Deterministic per seed; not thread-safe.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/sim/pipe_model.h"
#include "pipescan/sim/random.h"
#include "pipescan/sim/trajectory.h"

namespace pipescan::sim {

struct Ping360Options {
  // --- Device settings (what the host sends in `transducer`) ---
  // Range the settings are chosen for (m, at assumed_speed_of_sound_m_s). Paper: 1 m.
  double range_m = 1.0;
  // 0 = Ping Viewer's rule for range_m (1 m -> 666 samples, 80 ticks; 2 m -> 1200, 88).
  int number_of_samples = 0;
  int sample_period_ticks = 0;       // 25 ns ticks; 0 = Ping Viewer's rule
  int transmit_duration_us = 0;      // 0 = the firmware's auto rule (1 m -> 5 us)
  int gain_setting = 0;              // 0 low, 1 normal, 2 high (paper: 0)
  int transmit_frequency_khz = 750;  // the transducer is tuned to 750 kHz
  // Speed of sound the host assumes when choosing settings (Ping Viewer's 1500 m/s).
  double assumed_speed_of_sound_m_s = 1500.0;
  // --- Scanning ---
  // Head step between pings (gradians; 10 grad = 9 deg as in the paper's experiments).
  int step_grad = 10;
  // Sector: 0..399 is a continuous full turn; anything else sweeps back and forth (Ping Viewer).
  int start_angle_grad = 0;
  int stop_angle_grad = 399;
  // Pings per second (paper: 15 Hz; real logs at 1 m show ~26/s). 40 steps of 10 grad at 15 Hz
  // is a 2.7 s turn; the paper's 4.5 s turn corresponds to ~9 Hz.
  double ping_rate_hz = 15.0;
  // --- Mounting (body frame: x starboard, y forward, z up) ---
  double mount_x_m = 0.0;
  // The body origin is the Ping360's acoustic centre by default (issue 4's mounting convention), so
  // the truth's centre offsets are those the estimator reports with its default mounting.
  double mount_y_m = 0.0;
  double mount_z_m = 0.0;
  // Clock direction in the body cross-section of head angle 0 (12 = up, the estimator's default
  // mounting; 6 reproduces Ping Viewer's convention, where raw 200 is drawn at the top); and whether
  // increasing angles turn clockwise seen from behind.
  double head_zero_clock_h = 12.0;
  bool head_clockwise = true;
  // --- Beam ---
  // Two-way -3 dB widths: 2 deg in the scan plane, 25 deg across it (Ping360 datasheet).
  double beam_width_in_plane_rad = 0.0349;
  double beam_width_out_of_plane_rad = 0.436;
  // Rays sampled across the beam (odd numbers keep the beam centre); more is smoother and slower.
  int rays_in_plane = 3;
  int rays_out_of_plane = 9;
  // Rays are traced this far (m); echoes beyond the last sample are dropped anyway.
  double max_ray_range_m = 3.0;
  // --- Echo strength (amplitudes in gain-0 counts before baseline subtraction) ---
  // Backscatter amplitude of a wall at 1 m, normal incidence, full beam (before speckle).
  double echo_level = 40.0;
  // Amplitude spreading loss (r / 1 m)^-n. A point target gives n = 2 (1/r^4 in power), a
  // beam-filling wall n = 1; a wall that fills the beam only across the scan plane lies between.
  double spreading_exponent = 1.5;
  // Absorption, two-way path (dB/m one way). ~0.2 dB/m at 750 kHz in fresh water.
  double absorption_db_per_m = 0.2;
  // Backscatter law, as an echo *amplitude*: lambert_weight * cos(incidence) (Lambert's law is
  // mu cos^2 in intensity, so cos in amplitude) + specular_weight * exp(-(incidence/width)^2).
  // A rough fabric, concrete or corrugated wall is mostly diffuse (the default: 0.8 / 0.2, 1.0 at
  // normal incidence); a smooth plastic pipe is specular (specular_close: 0.15 / 1.0).
  double lambert_weight = 0.8;
  double specular_weight = 0.2;
  double specular_width_rad = 0.15;
  // Receiver impulse response (Gaussian sigma, s); widens the echo beyond the pulse length.
  double receiver_sigma_s = 2.5e-6;
  // --- Multipath ---
  // Amplitude ratio of the wall-vehicle-wall double bounce (at twice the range) to the specular
  // part of the first echo; a second bounce (three times) gets its square. 0 disables.
  double vehicle_multipath_gain = 0.35;
  // Fraction of the incident amplitude the wall reflects specularly on to the far wall.
  double wall_reflection_coefficient = 0.3;
  // --- Device response (calibrated on real 1 m / 2 m Ping360 logs, docs/simulator.md) ---
  // Ring-down: amplitude * exp(-t/tau) * (1 - 0.8 exp(-t/rise)); saturated for ~80 us at gain 0,
  // below 20 counts after ~450 us.
  double ringdown_amplitude = 420.0;
  double ringdown_tau_s = 190e-6;
  double ringdown_rise_s = 10e-6;
  // Receiver noise: complex Gaussian with this per-component sigma (gain-0 counts), then the
  // device subtracts a baseline; together they give the real floor (median 0, p90 ~7, p99 ~20).
  double noise_sigma = 11.4;
  double baseline_offset = 17.4;
  // Output scale of gains 1 and 2 relative to gain 0 (gain 2 measured: x4.4; gain 1 interpolated).
  double gain_1_scale = 2.2;
  double gain_2_scale = 4.4;
  // Speckle: 0 = none, 1 = fully developed (Rayleigh) fading of the echo amplitude.
  double speckle = 0.8;
  // Speckle correlation length in samples (about the pulse length).
  double speckle_correlation_samples = 3.0;
  // --- Bad pings ---
  double dropout_rate = 0.0;       // probability a ping has no echo (ring-down and noise only)
  double interference_rate = 0.0;  // probability a ping carries interference spikes
  int interference_spikes = 8;     // spikes per interfered ping (1..3 samples wide, random height)
};
std::vector<std::string> validate(const Ping360Options& options);  // empty = valid

// The device settings actually used (after the auto rules).
struct Ping360Settings {
  int number_of_samples = 0;
  int sample_period_ticks = 0;
  int transmit_duration_us = 0;
  int gain_setting = 0;
  int transmit_frequency_khz = 0;
  double sample_period_s() const {
    return io::ping::sample_period_s(static_cast<std::uint16_t>(sample_period_ticks));
  }
};
// Ping Viewer's choice of N and sample period for a range, and the firmware's transmit rule.
Ping360Settings ping360_settings_for_range(double range_m, double speed_of_sound_m_s);
// The settings for options (explicit fields override the auto rules).
Ping360Settings ping360_settings(const Ping360Options& options);

// What the simulator knows about a ping that the device does not report.
struct Ping360Truth {
  Eigen::Vector3d sonar_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d beam_world = Eigen::Vector3d::UnitZ();  // unit beam-centre direction
  double beam_body_clock_rad = 0.0;     // beam direction in the body cross-section (0 up, + starboard)
  std::optional<double> wall_range_m;   // along the beam centre; nullopt if no wall within max_ray_range_m
  std::optional<double> incidence_rad;  // at that point, between the beam and the wall normal (0 = head-on)
  bool dropout = false;
  bool interference = false;
};

class Ping360Model {
 public:
  // Throws std::invalid_argument on invalid options. speed_of_sound_m_s is the true one of the water.
  Ping360Model(const Ping360Options& options, double speed_of_sound_m_s, std::uint64_t seed);

  const Ping360Settings& settings() const { return settings_; }
  const Ping360Options& options() const { return options_; }

  // Beam-centre direction in the body frame for a head angle.
  Eigen::Vector3d beam_body(double angle_grad) const;

  // Renders one ping into out (out.size() must be settings().number_of_samples). Allocates nothing.
  Ping360Truth render(const PipeModel& pipe, const VehiclePose& pose, int angle_grad,
                      std::span<std::uint8_t> out);

 private:
  double head_to_body_clock_rad(double angle_grad) const;
  void add_echo(double delay_s, double amplitude);
  Ping360Options options_;
  Ping360Settings settings_;
  double speed_of_sound_m_s_;
  Rng rng_;
  struct Ray {
    double in_plane_rad, out_of_plane_rad, weight;
  };
  std::vector<Ray> rays_;
  // Per-sample buffers sized once at construction (render allocates nothing).
  std::vector<double> envelope_;
  std::vector<double> white_i_, white_q_, speckle_i_, speckle_q_;
};

}  // namespace pipescan::sim
