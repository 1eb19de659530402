#pragma once
// What a Ping360 is, written once: its head's gradians, the range of every setting it accepts, the
// step between two head angles, and the order its firmware sweeps a sector in. The live link, the
// emulator's device, the acoustic model, `fan`, the viewer and the config checks all use these.
// Sources: ping-protocol's message definitions and the firmware's behaviour (docs/emulator.md).
#include <cstdint>

namespace pipescan::io::ping {

inline constexpr int kGradPerTurn = 400;  // head angles 0..399

// The settings a Ping360 accepts (inclusive).
struct Ping360Limits {
  static constexpr int kMinSamples = 200, kMaxSamples = 1200;
  static constexpr int kMinSamplePeriodTicks = 80, kMaxSamplePeriodTicks = 40000;
  static constexpr int kMinTransmit_us = 1, kMaxTransmit_us = 1000;
  static constexpr int kMinFrequency_kHz = 500, kMaxFrequency_kHz = 1000;
  static constexpr int kMaxGain = 2;  // 0 low, 1 normal, 2 high
  static constexpr int kMaxAngleGrad = kGradPerTurn - 1;
  static constexpr int kMaxAutoStepGrad = 10;  // auto_transmit's num_steps
  static constexpr int kMaxAutoDelay_ms = 100;
};

// The step from head angle a to b the short way round (gradians, 0..200): 399 -> 0 is 1, not 399.
int head_step_grad(int from_grad, int to_grad);
// The same with its sense, in [-200, 200): 399 -> 0 is +1, 0 -> 399 is -1.
int signed_head_step_grad(int from_grad, int to_grad);

// The order a sector is swept in, start first. One way round wraps from past stop to the sector's
// start; back and forth turns at the last angle it reaches. Firmware (auto_transmit, docs/emulator.md):
// one way when the sector is wider than half a turn. PingViewer (Ping Viewer's transducer requests):
// one way only for the whole turn 0..399.
enum class SweepRule { Firmware, PingViewer };
struct SweepState {
  int angle_grad = 0;
  int direction = +1;
  bool first = true;
};
int next_sweep_angle_grad(SweepRule rule, int start_grad, int stop_grad, int step_grad, SweepState& state);

}  // namespace pipescan::io::ping
