#include "pipescan/io/ping_protocol/ping360_device.h"

#include <algorithm>
#include <cstdlib>

namespace pipescan::io::ping {

int head_step_grad(int from_grad, int to_grad) {
  const int d = std::abs(to_grad - from_grad) % kGradPerTurn;
  return std::min(d, kGradPerTurn - d);
}

int signed_head_step_grad(int from_grad, int to_grad) {
  const int d = ((to_grad - from_grad) % kGradPerTurn + kGradPerTurn) % kGradPerTurn;
  return d >= kGradPerTurn / 2 ? d - kGradPerTurn : d;
}

int next_sweep_angle_grad(SweepRule rule, int start_grad, int stop_grad, int step_grad, SweepState& s) {
  const int start = start_grad % kGradPerTurn;
  const int stop = std::max(start, stop_grad % kGradPerTurn);
  if (s.first) {
    s.first = false;
    return s.angle_grad = start;
  }
  const int step = std::max(1, step_grad);
  const bool one_way = rule == SweepRule::Firmware ? stop - start > kGradPerTurn / 2
                                                  : start == 0 && stop == kGradPerTurn - 1;
  if (one_way) {
    const int a = s.angle_grad + step;
    return s.angle_grad = a > stop ? start + (a - stop - 1) % (stop - start + 1) : a;
  }
  int a = s.angle_grad + s.direction * step;
  if (a > stop || a < start) {
    s.direction = -s.direction;
    a = std::clamp(s.angle_grad + s.direction * step, start, stop);
  }
  return s.angle_grad = a;
}

}  // namespace pipescan::io::ping
