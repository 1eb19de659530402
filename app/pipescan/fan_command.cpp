// pipescan fan LOG --out PNG: the Ping360 polar image of one turn (or sector) of a log.
#include <QGuiApplication>
#include <QImage>
#include <cmath>
#include <iostream>
#include <numbers>

#include "cli_checks.h"
#include "commands.h"
#include "headless_gui.h"
#include "input_spool.h"
#include "pipescan/io/ping_protocol/ping360_device.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/viz/png_file.h"
#include "pipescan/viz/sonar_fan.h"

namespace pipescan::app {
namespace {
// The bounds of the options: a week of log, a million profiles, 1 km, a 16 k picture.
constexpr double kMaxElapsed_s = 7 * 24 * 3600.0, kMaxRange_m = 1000.0;
constexpr int kMaxPings = 1000000, kMinSize_px = 16, kMaxSize_px = 16384;
}  // namespace

Command add_fan_command(CLI::App& app) {
  struct Args {
    std::string log, out;
    double from_s = 0.0;
    int pings = static_cast<int>(io::ping::kPing360GradPerTurn);
    double speed_of_sound_m_s = io::ping::kDefaultSpeedOfSound_m_s;
    viz::SonarFanOptions fan;
    std::string colour_map = "ocean";
    SpoolLimits spool;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli =
      app.add_subcommand("fan", "Draw the Ping360 polar image (fan) of a log's profiles as a PNG.");
  cli->add_option("log", args->log, "Ping Viewer .bin log of a Ping360")->required()->check(log_input());
  cli->add_option("--out", args->out, "PNG file to write")->required();
  cli->add_option("--from", args->from_s, "Start at this elapsed time (s)")
      ->capture_default_str()
      ->check(finite_in(0.0, kMaxElapsed_s));
  cli->add_option("--pings", args->pings, "Profiles to draw (400 = a full turn at 1-gradian steps)")
      ->capture_default_str()
      ->check(CLI::Range(1, kMaxPings));
  cli->add_option("--max-range", args->fan.max_range_m,
                  "Range at the image edge (m); 0 = the profiles' range")
      ->capture_default_str()
      ->check(finite_in(0.0, kMaxRange_m));
  cli->add_option("--size", args->fan.size_px, "Image size (px)")
      ->capture_default_str()
      ->check(CLI::Range(kMinSize_px, kMaxSize_px));
  cli->add_option("--zero-hour", args->fan.zero_clock_hour, "Clock hour where head angle 0 is drawn")
      ->capture_default_str()
      ->check(finite_in(0.0, kHoursOnTheClock));
  cli->add_option("--colour-map", args->colour_map, "ocean, thermal, viridis, inferno or gray")
      ->capture_default_str();
  cli->add_option("--speed-of-sound", args->speed_of_sound_m_s, "m/s (not in the log)")
      ->capture_default_str()
      ->check(finite_in(io::ping::kMinSpeedOfSound_m_s, io::ping::kMaxSpeedOfSound_m_s));
  add_spool_options(*cli, args->spool);
  auto run = [args]() {
    InputSpool spool(args->spool);
    if (!spool.take_in_place(args->log, "pipescan fan: ")) return 1;
    if (!viz::parse(args->colour_map, args->fan.colour_map)) {
      std::cerr << "pipescan fan: --colour-map " << args->colour_map
                << ": not one of ocean, thermal, viridis, inferno, gray\n";
      return 2;
    }
    auto reader = io::pingviewer::LogReader::open(args->log);
    if (!reader) {
      std::cerr << "pipescan fan: " << io::to_string(reader.error()) << "\n";
      return 1;
    }
    const auto gui = make_headless_gui();
    viz::SonarFan fan(args->fan);
    int drawn = 0;
    std::optional<int> last_angle;
    while (auto item = (*reader)->next()) {
      if (!*item || drawn >= args->pings) continue;
      if ((*item)->t_s < args->from_s) continue;
      const auto ping = io::ping::ping360_ping((*item)->message, (*item)->t_s, args->speed_of_sound_m_s);
      if (!ping) continue;
      // The sector a profile fills is the head step since the previous one (1 gradian if unknown).
      const int angle = ping->angle_grad;
      const int step = last_angle ? std::max(1, io::ping::head_step_grad(*last_angle, angle)) : 1;
      last_angle = angle;
      fan.add_profile(ping->profile, io::ping::grad_to_rad(step));
      ++drawn;
    }
    if (drawn == 0) {
      std::cerr << "pipescan fan: " << args->log << ": no Ping360 profile after " << args->from_s << " s\n";
      return 1;
    }
    if (auto ok = viz::write_png(fan.render(), args->out); !ok) {
      std::cerr << "pipescan fan: " << io::to_string(ok.error()) << "\n";
      return 1;
    }
    std::cout << "wrote " << args->out << " (" << drawn << " profiles, range " << fan.max_range_m()
              << " m)\n";
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app
