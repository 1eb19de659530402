#include "terminal_ui.h"

#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <iostream>

#include "pipescan/io/mavlink/messages.h"

namespace pipescan::app {

struct TerminalUi::Saved {
  termios mode{};
};

TerminalUi::TerminalUi() : tty_in_(::isatty(STDIN_FILENO) != 0), tty_out_(::isatty(STDERR_FILENO) != 0) {
  if (!tty_in_) return;
  saved_ = new Saved;
  if (::tcgetattr(STDIN_FILENO, &saved_->mode) != 0) return;
  termios raw = saved_->mode;
  raw.c_lflag &= static_cast<tcflag_t>(~(ICANON | ECHO));
  raw.c_cc[VMIN] = 0;
  raw.c_cc[VTIME] = 0;
  raw_ = ::tcsetattr(STDIN_FILENO, TCSANOW, &raw) == 0;
}

TerminalUi::~TerminalUi() {
  if (raw_) ::tcsetattr(STDIN_FILENO, TCSANOW, &saved_->mode);
  if (tty_out_) std::cerr << "\n";
  delete saved_;
}

std::optional<char> TerminalUi::key() {
  if (!raw_) return std::nullopt;
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return std::nullopt;
  char c = 0;
  return ::read(STDIN_FILENO, &c, 1) == 1 ? std::optional(c) : std::nullopt;
}

namespace {

std::string format(const char* pattern, auto... values) {
  char text[256];
  std::snprintf(text, sizeof text, pattern, values...);
  return text;
}

std::string age(double now_s, const std::optional<double>& last_s) {
  return last_s ? format("%.2f s ago", now_s - *last_s) : std::string("never");
}

std::string mode_name(std::uint32_t mode) {
  namespace m = io::mavlink::sub_mode;
  switch (mode) {
    case m::kStabilize:
      return "STABILIZE";
    case m::kAltHold:
      return "ALT_HOLD";
    case m::kManual:
      return "MANUAL";
    default:
      return "mode " + std::to_string(mode);
  }
}

std::string link_row(const char* name, const std::string& spec, bool up, double hz, const char* what,
                     const std::string& ago) {
  return format("  %-8s %-34s %-5s %5.1f %s/s  last %s", name, spec.c_str(), up ? "up" : "DOWN", hz, what,
                ago.c_str());
}

// The watchdogs' word: ok, or the one that holds the vehicle (the operator and the limits are not theirs).
std::string watchdog_text(const core::LiveDecision& d, bool auto_resume) {
  using R = core::LiveReason;
  switch (d.reason) {
    case R::Ping360Silent:
    case R::Ping1dSilent:
    case R::NoWallRange:
    case R::TelemetrySilent:
    case R::LowConfidence:
    case R::WallClose:
    case R::DepthExcursion:
      return "HOLDING: " + std::string(core::to_string(d.reason)) +
             (auto_resume ? " (resumes once clear; r now)" : " (r resumes)");
    default:
      return "ok";
  }
}

}  // namespace

RateMeter::Rates RateMeter::add(const pipeline::LiveStatus& s) {
  const Sample now{s.t_s, {s.profiles, s.readings, s.telemetry, s.commands_sent}};
  const Sample& oldest = filled_ < kSamples ? ring_[0] : ring_[next_];
  Rates r;
  if (filled_ > 0 && now.t_s > oldest.t_s) {
    const double dt = now.t_s - oldest.t_s;
    auto rate = [&](std::size_t k) { return static_cast<double>(now.counts[k] - oldest.counts[k]) / dt; };
    r = {rate(0), rate(1), rate(2), rate(3)};
  }
  ring_[next_] = now;
  next_ = (next_ + 1) % kSamples;
  filled_ = std::min(filled_ + 1, kSamples);
  return r;
}

std::vector<std::string> status_screen(const pipeline::LiveStatus& s, const RateMeter::Rates& rates,
                                       bool dry_run) {
  const auto& v = s.vehicle;
  const auto& d = s.decision;
  const bool est = s.estimate && s.estimate->track.output.estimate.initialised;
  const Eigen::Vector2d e = est ? s.estimate->track.output.estimate.centre_body_m : Eigen::Vector2d::Zero();
  const std::string reason =
      d.reason == core::LiveReason::None ? "" : " (" + std::string(core::to_string(d.reason)) + ")";
  std::vector<std::string> lines;
  lines.push_back(format("pipescan-live%s %8.1f s   %s%s   %.1f m along the pipe", dry_run ? " DRY RUN" : "",
                         s.t_s, std::string(core::to_string(d.state)).c_str(), reason.c_str(), s.distance_m));
  lines.push_back("links");
  lines.push_back(link_row("MAVLink", s.mavlink_link, s.mavlink_up, rates.telemetry_hz, "telemetry",
                           age(s.t_s, s.inputs.last_telemetry_s)));
  lines.push_back(link_row("Ping360", s.ping360_link, s.ping360_up, rates.profiles_hz, "profiles",
                           age(s.t_s, s.inputs.last_ping360_s)));
  lines.push_back(link_row("Ping1D", s.ping1d_link, s.ping1d_up, rates.readings_hz, "readings",
                           age(s.t_s, s.inputs.last_ping1d_s)));
  if (!v.heartbeat_s)
    lines.push_back("vehicle  no heartbeat");
  else if (!s.mavlink_up)  // its last state is no longer news: say how old it is
    lines.push_back(format("vehicle  LOST: no heartbeat for %.0f s (last seen %s)", s.t_s - *v.heartbeat_s,
                           v.armed ? "armed" : "disarmed"));
  else
    lines.push_back(format("vehicle  %s  %s  depth %.2f m", v.armed ? "ARMED" : "disarmed",
                           mode_name(v.mode).c_str(), v.depth_m.value_or(0.0)));
  const Eigen::Vector2d sd = est ? Eigen::Vector2d(s.estimate->track.output.control_variance_m2.cwiseSqrt())
                                 : Eigen::Vector2d::Zero();
  lines.push_back(est ? format("centre   x %+6.3f m  z %+6.3f m  sd %.0f/%.0f mm  confidence %.2f", e.x(),
                               e.y(), 1000 * sd.x(), 1000 * sd.y(), s.inputs.confidence.value_or(0.0))
                      : std::string("centre   not yet estimated"));
  const auto& c = s.command;
  lines.push_back(
      format("command  sway %+5.2f surge %+5.2f heave %+5.2f yaw %+5.2f%s  sticks x %d y %d z %d r %d  "
             "(%.0f/s)",
             c.sway, c.surge, c.heave, c.yaw, s.backing_off ? "  BACKING OFF" : "", s.sticks.x, s.sticks.y,
             s.sticks.z, s.sticks.r, rates.commands_hz));
  lines.push_back(
      format("watchdog %s  wall clearance %s", watchdog_text(d, s.auto_resume).c_str(),
             s.wall_clearance_m ? format("%.0f mm", 1000 * *s.wall_clearance_m).c_str() : "unknown"));
  lines.push_back("keys     s stop   p pause   r resume");
  return lines;
}

std::string status_line(const pipeline::LiveStatus& s, bool dry_run) {
  char text[320];
  const auto& v = s.vehicle;
  const bool est = s.estimate && s.estimate->track.output.estimate.initialised;
  const Eigen::Vector2d e = est ? s.estimate->track.output.estimate.centre_body_m : Eigen::Vector2d::Zero();
  std::snprintf(text, sizeof text,
                "%7.1f s %s%-8s %-26s | %s %s depth %5.2f m | centre %s x %+6.3f z %+6.3f w %.2f/%.2f | "
                "sticks x %4d y %4d z %4d r %4d | %5.1f m | pings %zu p1d %zu cmds %zu",
                s.t_s, dry_run ? "DRY " : "", std::string(core::to_string(s.decision.state)).c_str(),
                s.decision.reason == core::LiveReason::None
                    ? ""
                    : std::string(core::to_string(s.decision.reason)).c_str(),
                !v.heartbeat_s  ? "no vehicle"
                : !s.mavlink_up ? "LOST"
                : v.armed       ? "ARMED"
                                : "disarmed",
                v.heartbeat_s ? std::to_string(v.mode).c_str() : "-", v.depth_m.value_or(0.0),
                est ? "ok" : "--", e.x(), e.y(), s.command.weight_x, s.command.weight_z, s.sticks.x,
                s.sticks.y, s.sticks.z, s.sticks.r, s.distance_m, s.profiles, s.readings, s.commands_sent);
  return text;
}

void TerminalUi::show(const pipeline::LiveStatus& status, bool dry_run) {
  const RateMeter::Rates rates = rates_.add(status);
  if (!tty_out_) {
    std::cerr << status_line(status, dry_run) << "\n";
    return;
  }
  const auto lines = status_screen(status, rates, dry_run);
  winsize w{};
  const std::size_t columns = ::ioctl(STDERR_FILENO, TIOCGWINSZ, &w) == 0 && w.ws_col > 1 ? w.ws_col - 1 : 0;
  if (drawn_lines_ > 0) std::cerr << "\033[" << drawn_lines_ << "F";  // back to the screen's first line
  // A line a row: one that wrapped would make the next redraw climb too few rows.
  for (const auto& l : lines) std::cerr << (columns ? l.substr(0, columns) : l) << "\033[K\n";
  std::cerr << std::flush;
  drawn_lines_ = lines.size();
}

void TerminalUi::message(const std::string& line) {
  if (tty_out_ && drawn_lines_ > 0) std::cerr << "\033[" << drawn_lines_ << "F\033[J";  // the screen goes
  drawn_lines_ = 0;
  std::cerr << line << "\n";
}

}  // namespace pipescan::app
