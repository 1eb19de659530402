#pragma once
// Model of the downward Ping1D echosounder in the simulated pipe: the range to the pipe bottom
// straight down from its mounting (body -z, so it tilts with roll and pitch), reported the way the
// device does (distance in mm at the device's own speed of sound, confidence %, a 200-sample
// profile over the scan window), with range noise and occasional zero-confidence readings whose
// distance is garbage. Device fields are the wire's (io::ping::Ping1dDistance); truth is SI.
// Deterministic per seed; not thread-safe.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/sim/pipe_model.h"
#include "pipescan/sim/random.h"
#include "pipescan/sim/trajectory.h"

namespace pipescan::sim {

struct Ping1dOptions {
  // Readings per second (paper: 30 Hz).
  double ping_rate_hz = 30.0;
  // Scan window (m): the paper's driver used 0..1 m.
  double scan_start_m = 0.0;
  double scan_length_m = 1.0;
  int profile_samples = 200;  // Ping1D profiles have 200 points in practice
  int transmit_duration_us = 50;
  int gain_setting = 0;  // index 0..6 (0.6x .. 144x receiver gain); recorded only
  // Speed of sound the device converts time with (m/s); sent as speed_of_sound (1203).
  double device_speed_of_sound_m_s = 1500.0;
  // Mounting (body frame, m): under the vehicle, looking down (body -z).
  double mount_x_m = 0.0;
  // Straight below the body origin by default, as the estimator assumes (--ping1d-offset moves it).
  double mount_y_m = 0.0;
  double mount_z_m = 0.0;
  // Gaussian range noise of the reported distance (m, 1 sigma).
  double distance_noise_m = 0.004;
  // Probability of a reading with confidence 0 and a random distance in the scan window.
  double zero_confidence_rate = 0.02;
  // Confidence of a good reading is drawn uniformly in [min, 100] (%).
  int min_confidence = 90;
  // Profile look: echo peak level (counts), noise floor level (counts), near-field ring-down
  // length (m) over which the profile decays from saturation.
  double echo_peak = 220.0;
  double noise_floor = 12.0;
  double ringdown_m = 0.05;
  // Rays are traced this far (m).
  double max_ray_range_m = 3.0;
};
std::vector<std::string> validate(const Ping1dOptions& options);  // empty = valid

struct Ping1dTruth {
  Eigen::Vector3d sonar_world_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d beam_world = -Eigen::Vector3d::UnitZ();
  std::optional<double> range_m;  // to the wall along the beam; nullopt if none within max_ray_range_m
  bool zero_confidence = false;
};

class Ping1dModel {
 public:
  // Throws std::invalid_argument on invalid options. speed_of_sound_m_s: the water's true one.
  Ping1dModel(const Ping1dOptions& options, double speed_of_sound_m_s, std::uint64_t seed);
  const Ping1dOptions& options() const { return options_; }
  // Fills reading (device units) and profile (size profile_samples); allocates nothing.
  Ping1dTruth render(const PipeModel& pipe, const VehiclePose& pose, io::ping::Ping1dDistance& reading,
                     std::span<std::uint8_t> profile);

 private:
  Ping1dOptions options_;
  double speed_of_sound_m_s_;
  Rng rng_;
  std::uint32_t ping_number_ = 0;
};

}  // namespace pipescan::sim
