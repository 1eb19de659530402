#pragma once
// pipescan-live's terminal: on a terminal, a status screen redrawn in place a few times a second
// (links with their state, rate and age, vehicle, centre and confidence, commands, watchdogs, time,
// distance, keys); on a pipe or a file one line each time. Single keys without Enter: s, Space or q
// stop, p pause, r resume. Restores the terminal's mode when destroyed. Not thread-safe.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/pipeline/live_loop.h"

namespace pipescan::app {

// Messages a second over the last few seconds, from the status's running counts.
class RateMeter {
 public:
  struct Rates {
    double profiles_hz = 0.0, readings_hz = 0.0, telemetry_hz = 0.0, commands_hz = 0.0;
  };
  Rates add(const pipeline::LiveStatus& status);

 private:
  struct Sample {
    double t_s;
    std::array<std::size_t, 4> counts;
  };
  static constexpr std::size_t kSamples = 12;  // 3 s at the screen's 4 Hz
  std::array<Sample, kSamples> ring_{};
  std::size_t next_ = 0, filled_ = 0;
};

class TerminalUi {
 public:
  TerminalUi();
  ~TerminalUi();
  TerminalUi(const TerminalUi&) = delete;
  TerminalUi& operator=(const TerminalUi&) = delete;
  // A key pressed since the last call, if any.
  std::optional<char> key();
  void show(const pipeline::LiveStatus& status, bool dry_run);
  void message(const std::string& line);
  // The screen as it is now stays on the terminal; what follows is written below it.
  void keep() { drawn_lines_ = 0; }

 private:
  bool tty_in_ = false, tty_out_ = false, raw_ = false;
  struct Saved;
  Saved* saved_ = nullptr;
  RateMeter rates_;
  std::size_t drawn_lines_ = 0;  // the screen's height on the terminal now
};

std::vector<std::string> status_screen(const pipeline::LiveStatus& status, const RateMeter::Rates& rates,
                                       bool dry_run);
std::string status_line(const pipeline::LiveStatus& status, bool dry_run);

}  // namespace pipescan::app
