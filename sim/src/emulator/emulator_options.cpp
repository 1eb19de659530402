#include "pipescan/sim/emulator/emulator_options.h"

#include <cmath>

#include "pipescan/core/options_check.h"

namespace pipescan::sim {

std::vector<std::string> validate(const EmulatorOptions& o) {
  core::detail::OptionsCheck check("EmulatorOptions");
  check.rule(
      "speed_of_sound_m_s", o.speed_of_sound_m_s,
      std::isfinite(o.speed_of_sound_m_s) && o.speed_of_sound_m_s >= 1300.0 && o.speed_of_sound_m_s <= 1700.0,
      "in [1300, 1700]");
  check.rule("duration_s", o.duration_s, std::isfinite(o.duration_s) && o.duration_s >= 0.0,
             ">= 0 (0 = until stopped)");
  check.add(validate(o.pipe));
  check.add(validate(o.nav));
  check.add(validate(o.vehicle));
  check.add(validate(o.autopilot));
  check.add(validate(o.telemetry));
  check.add(validate(o.ping360));
  check.add(validate(o.ping1d));
  for (const Fault& f : o.faults) check.add(validate(f));
  check.rule("ports.ping360_discovery", o.ports.ping360_discovery,
             !(o.ports.ping360_discovery && o.ports.ping360_pty),
             "not with ping360_pty: the Ping360 is on a pty");
  check.rule("ports.serial_baud", o.ports.serial_baud,
             o.ports.serial_baud >= 1200 && o.ports.serial_baud <= 3000000, "in [1200, 3000000]");
  return check.messages();
}

}  // namespace pipescan::sim
