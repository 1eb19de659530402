#pragma once
// One Ping360 intensity profile in SI units: what a wall extractor consumes.
// The intensities are a borrowed view (8-bit echo strength, sample 0 nearest the transducer);
// the owner (a log reader, the simulator, the live link) keeps them alive for the call.
// Sample i lies at range i * range_step_m() (two-way time i * sample_period_s at the speed of sound).
// Plain value, no heap; io converts device units (gradians, 25 ns ticks) into this once.
#include <cstdint>
#include <span>

namespace pipescan::core {

struct SonarProfile {
  double t_s = 0.0;                  // time of the ping on the caller's clock
  double angle_rad = 0.0;            // head angle, device zero, device sense (0..2*pi)
  double sample_period_s = 0.0;      // time between samples
  double speed_of_sound_m_s = 1500;  // one-way speed used to turn time into range
  double transmit_duration_s = 0.0;  // pulse length
  double frequency_hz = 0.0;         // transmit frequency
  int gain_setting = 0;              // device gain index (Ping360: 0 low, 1 normal, 2 high)
  std::span<const std::uint8_t> intensity;  // echo strength per sample

  // Range step between samples, one way (m).
  double range_step_m() const { return 0.5 * speed_of_sound_m_s * sample_period_s; }
  // Range of sample i (m): sample 0 at the transducer, as Ping Viewer draws it.
  double sample_range_m(double i) const { return i * range_step_m(); }
  // Farthest range covered: number of samples times the range step (m).
  double max_range_m() const { return static_cast<double>(intensity.size()) * range_step_m(); }
};

}  // namespace pipescan::core
