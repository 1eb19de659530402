#include "pipescan/sim/emulator/emulator_runner.h"

#include <algorithm>
#include <chrono>

#include "pipescan/io/transport/byte_link.h"

namespace pipescan::sim {
namespace {
constexpr double kMaxWait_s = 0.05;  // the stop flag is looked at least this often
}

double run_paced(Emulator& emulator, const RunnerOptions& options, const std::atomic<bool>& stop,
                 const std::function<void(const Emulator&)>& status) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  auto next_status = start;
  const double duration_s = emulator.options().duration_s;
  for (;;) {
    const auto now = Clock::now();
    double t_s = std::chrono::duration<double>(now - start).count() * options.speed;
    if (duration_s > 0.0) t_s = std::min(t_s, duration_s);
    emulator.receive(t_s);
    emulator.advance_to(t_s);
    if (status && options.status_interval_s > 0.0 && now >= next_status) {
      status(emulator);
      next_status = now + std::chrono::duration_cast<Clock::duration>(
                              std::chrono::duration<double>(options.status_interval_s));
    }
    if (stop.load() || (duration_s > 0.0 && t_s >= duration_s)) return t_s;
    const double wait_s = std::clamp((emulator.next_event_s() - t_s) / options.speed, 0.0, kMaxWait_s);
    io::wait_readable(emulator.fds(), std::chrono::microseconds(static_cast<long>(wait_s * 1e6)));
  }
}

}  // namespace pipescan::sim
