#include "pipescan/sim/emulator/fault_plan.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "pipescan/core/options_check.h"

namespace pipescan::sim {
namespace {

constexpr double kMsPerS = 1000.0;

io::Result<Fault> spec_error(std::string_view spec, const std::string& what) {
  return tl::unexpected(io::located_message("--fault '" + std::string(spec) + "': " + what));
}

bool parse_double(std::string_view text, double& value) {
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  return ec == std::errc() && end == text.data() + text.size() && std::isfinite(value);
}

bool parse_kind(std::string_view s, FaultKind& k) {
  for (FaultKind c :
       {FaultKind::Dropout, FaultKind::Frozen, FaultKind::Blind, FaultKind::Unplug, FaultKind::Loss,
        FaultKind::Delay, FaultKind::Corrupt, FaultKind::Thruster, FaultKind::Surge})
    if (to_string(c) == s) return k = c, true;
  return false;
}

bool parse_target(std::string_view s, FaultTarget& t) {
  for (FaultTarget c :
       {FaultTarget::Ping360, FaultTarget::Ping1d, FaultTarget::Mavlink, FaultTarget::Current})
    if (to_string(c) == s) return t = c, true;
  return false;
}

// The key=value settings after the target; false (with the key in `bad`) on an unknown key.
bool apply_setting(Fault& f, std::string_view key, double v) {
  if (key == "start")
    f.start_s = v;
  else if (key == "duration")
    f.duration_s = v;
  else if (key == "probability")
    f.probability = v;
  else if (key == "delay_ms")
    f.delay_ms = v;
  else if (key == "jitter_ms")
    f.jitter_ms = v;
  else if (key == "efficiency")
    f.efficiency = v;
  else if (key == "speed")
    f.speed_m_s = v;
  else if (key == "ramp")
    f.ramp_s = v;
  else
    return false;
  return true;
}

}  // namespace

std::string to_string(FaultKind k) {
  switch (k) {
    case FaultKind::Dropout:
      return "dropout";
    case FaultKind::Frozen:
      return "frozen";
    case FaultKind::Unplug:
      return "unplug";
    case FaultKind::Blind:
      return "blind";
    case FaultKind::Loss:
      return "loss";
    case FaultKind::Delay:
      return "delay";
    case FaultKind::Corrupt:
      return "corrupt";
    case FaultKind::Thruster:
      return "thruster";
    case FaultKind::Surge:
      return "surge";
  }
  return "?";
}

std::string to_string(FaultTarget t) {
  switch (t) {
    case FaultTarget::Ping360:
      return "ping360";
    case FaultTarget::Ping1d:
      return "ping1d";
    case FaultTarget::Mavlink:
      return "mavlink";
    case FaultTarget::Thruster:
      return "thruster";
    case FaultTarget::Current:
      return "current";
  }
  return "?";
}

std::vector<std::string> validate(const Fault& f) {
  core::detail::OptionsCheck check("Fault");
  check.rule("start_s", f.start_s, std::isfinite(f.start_s) && f.start_s >= 0.0, ">= 0");
  check.rule("duration_s", f.duration_s, f.duration_s > 0.0, "> 0");
  const bool sensor = f.target == FaultTarget::Ping360 || f.target == FaultTarget::Ping1d;
  const bool link = sensor || f.target == FaultTarget::Mavlink;
  switch (f.kind) {
    case FaultKind::Dropout:
    case FaultKind::Frozen:
    case FaultKind::Unplug:
      check.rule("target", to_string(f.target), sensor, "ping360 or ping1d");
      break;
    case FaultKind::Blind:
      check.rule("target", to_string(f.target), f.target == FaultTarget::Ping360, "ping360");
      break;
    case FaultKind::Loss:
    case FaultKind::Corrupt:
      check.rule("target", to_string(f.target), link, "ping360, ping1d or mavlink");
      check.rule("probability", f.probability, f.probability >= 0.0 && f.probability <= 1.0, "in [0, 1]");
      break;
    case FaultKind::Delay:
      check.rule("target", to_string(f.target), link, "ping360, ping1d or mavlink");
      check.rule("delay_ms", f.delay_ms, f.delay_ms >= 0.0 && f.delay_ms <= 10000.0, "in [0, 10000]");
      check.rule("jitter_ms", f.jitter_ms, f.jitter_ms >= 0.0 && f.jitter_ms <= 10000.0, "in [0, 10000]");
      break;
    case FaultKind::Thruster:
      check.rule("motor", f.motor, f.target == FaultTarget::Thruster && f.motor >= 1 && f.motor <= 8, "1..8");
      check.rule("efficiency", f.efficiency, f.efficiency >= 0.0 && f.efficiency <= 1.0, "in [0, 1]");
      break;
    case FaultKind::Surge:
      check.rule("target", to_string(f.target), f.target == FaultTarget::Current, "current");
      check.rule("duration_s", f.duration_s, std::isfinite(f.duration_s), "finite for a surge");
      break;
  }
  return check.messages();
}

std::string make_fault(std::string_view kind, std::string_view target,
                       const std::vector<std::pair<std::string, double>>& settings, Fault& f) {
  if (!parse_kind(kind, f.kind))
    return "kind must be dropout, frozen, blind, unplug, loss, delay, corrupt, thruster or surge";
  double motor = 0;
  if (f.kind == FaultKind::Thruster && parse_double(target, motor)) {
    f.target = FaultTarget::Thruster;
    f.motor = static_cast<int>(motor);
  } else if (!parse_target(target, f.target)) {
    return "target '" + std::string(target) + "' must be ping360, ping1d, mavlink, current or a motor 1..8";
  }
  for (const auto& [key, value] : settings)
    if (!apply_setting(f, key, value))
      return "unknown key '" + key +
             "' (start, duration, probability, delay_ms, jitter_ms, efficiency, speed, ramp)";
  const auto errors = validate(f);
  return errors.empty() ? std::string() : errors.front();
}

io::Result<Fault> parse_fault(std::string_view spec) {
  const auto colon = spec.find(':');
  if (colon == std::string_view::npos) return spec_error(spec, "expected KIND:TARGET[,key=value...]");
  std::string_view rest = spec.substr(colon + 1);
  const auto comma = rest.find(',');
  const std::string_view target = rest.substr(0, comma);
  rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
  std::vector<std::pair<std::string, double>> settings;
  while (!rest.empty()) {
    const auto next = rest.find(',');
    const std::string_view item = rest.substr(0, next);
    rest = next == std::string_view::npos ? std::string_view() : rest.substr(next + 1);
    const auto eq = item.find('=');
    double v = 0;
    if (eq == std::string_view::npos || !parse_double(item.substr(eq + 1), v))
      return spec_error(spec, "'" + std::string(item) + "' is not key=number");
    settings.emplace_back(std::string(item.substr(0, eq)), v);
  }
  Fault f;
  if (const std::string problem = make_fault(spec.substr(0, colon), target, settings, f); !problem.empty())
    return spec_error(spec, problem);
  return f;
}

LinkFaults link_faults(const std::vector<Fault>& faults, FaultTarget link, double t_s) {
  LinkFaults l;
  for (const Fault& f : faults) {
    if (f.target != link || !f.active(t_s)) continue;
    if (f.kind == FaultKind::Loss) l.loss_probability = std::max(l.loss_probability, f.probability);
    if (f.kind == FaultKind::Corrupt) l.corrupt_probability = std::max(l.corrupt_probability, f.probability);
    if (f.kind == FaultKind::Delay) {
      l.delay_s += f.delay_ms / kMsPerS;
      l.jitter_s += f.jitter_ms / kMsPerS;
    }
  }
  return l;
}

bool sensor_silent(const std::vector<Fault>& faults, FaultTarget sensor, double t_s) {
  return std::any_of(faults.begin(), faults.end(), [&](const Fault& f) {
    return (f.kind == FaultKind::Dropout || f.kind == FaultKind::Unplug) && f.target == sensor &&
           f.active(t_s);
  });
}

bool sensor_blind(const std::vector<Fault>& faults, FaultTarget sensor, double t_s) {
  return std::any_of(faults.begin(), faults.end(), [&](const Fault& f) {
    return f.kind == FaultKind::Blind && f.target == sensor && f.active(t_s);
  });
}

bool sensor_unplugged(const std::vector<Fault>& faults, FaultTarget sensor, double t_s) {
  return std::any_of(faults.begin(), faults.end(), [&](const Fault& f) {
    return f.kind == FaultKind::Unplug && f.target == sensor && f.active(t_s);
  });
}

bool sensor_frozen(const std::vector<Fault>& faults, FaultTarget sensor, double t_s) {
  return std::any_of(faults.begin(), faults.end(), [&](const Fault& f) {
    return f.kind == FaultKind::Frozen && f.target == sensor && f.active(t_s);
  });
}

}  // namespace pipescan::sim
