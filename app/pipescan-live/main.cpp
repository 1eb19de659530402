// pipescan-live: centres a BlueROV2 in a flooded pipe from its Ping360 and Ping1D through ArduSub, and
// records the run as a session folder. With no config it talks to pipescan-emulator's default ports.
#include <CLI/CLI.hpp>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <iostream>

#include "cli_main.h"
#include "pipescan/io/transport/byte_link.h"
#include "pipescan/pipeline/live_config.h"
#include "pipescan/pipeline/live_loop.h"
#include "terminal_ui.h"

namespace {

namespace pl = pipescan::pipeline;
constexpr int kUsageError = pipescan::app::kExitUsage, kFailure = pipescan::app::kExitFailure;
constexpr double kUiInterval_s = 0.25, kMaxWait_s = 0.01, kDisarmGrace_s = 0.5;
std::atomic<int> g_signals{0};

extern "C" void on_signal(int) { g_signals.fetch_add(1); }

struct Args {
  std::string config, record, stop_file, mavlink, ping360, ping1d;
  bool arm = false, dry_run = false, no_record = false;
  double max_time_s = 0.0;
};

std::string default_record_folder() {
  const std::time_t now = std::time(nullptr);
  char text[64];
  std::strftime(text, sizeof text, "pipescan-live-%Y%m%d-%H%M%S", std::localtime(&now));
  return text;
}

std::optional<pl::LiveOptions> options_from(const Args& a) {
  pl::LiveOptions o;
  if (!a.config.empty()) {
    auto loaded = pl::load_live_options(a.config);
    if (!loaded) {
      std::cerr << "pipescan-live: " << pipescan::io::to_string(loaded.error()) << "\n";
      return std::nullopt;
    }
    o = *loaded;
  }
  if (!a.mavlink.empty()) o.mavlink = a.mavlink;
  if (!a.ping360.empty()) o.ping360 = a.ping360;
  if (!a.ping1d.empty()) o.ping1d = a.ping1d;
  o.arm = a.arm;
  o.dry_run = a.dry_run;
  if (a.max_time_s > 0.0) o.supervisor.max_run_s = a.max_time_s;
  return o;
}

// The operator's inputs: keys, signals (a second one disarms at once), the stop file (one press,
// however long it stays).
void operator_inputs(pl::LiveLoop& loop, pipescan::app::TerminalUi& ui, const Args& a, double t,
                     int& signals_seen, bool& stop_file_seen) {
  if (const auto k = ui.key()) {
    if (*k == 's' || *k == ' ' || *k == 'q') loop.stop(t);
    if (*k == 'p') loop.pause(t);
    if (*k == 'r') loop.resume(t);
  }
  for (const int n = g_signals.load(); signals_seen < n; ++signals_seen) {
    if (loop.status().decision.state == pipescan::core::LiveState::Stopped)
      std::exit(kFailure);  // a third: now
    loop.stop(t);
  }
  std::error_code ec;
  if (!stop_file_seen && !a.stop_file.empty() && std::filesystem::exists(a.stop_file, ec)) {
    stop_file_seen = true;
    loop.stop(t);
  }
}

int run(const Args& a) {
  auto options = options_from(a);
  if (!options) return kFailure;
  const std::string folder = a.record.empty() ? default_record_folder() : a.record;
  const double start_unix_s =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  std::unique_ptr<pl::LiveRecorder> recorder;
  if (!a.no_record) {
    auto r = pl::LiveRecorder::create({folder, start_unix_s, 2.0 * options->estimator.radius_m,
                                       options->estimator.timeline.speed_of_sound_m_s});
    if (!r) {
      std::cerr << "pipescan-live: " << pipescan::io::to_string(r.error()) << "\n";
      return kFailure;
    }
    recorder = std::move(*r);
  }
  auto loop = pl::LiveLoop::create(*options, recorder.get());
  if (!loop) {
    std::cerr << "pipescan-live: " << pipescan::io::to_string(loop.error()) << "\n";
    return kUsageError;
  }
  pipescan::app::TerminalUi ui;
  const pl::LiveStatus& links = (*loop)->status();
  ui.message("pipescan-live: MAVLink " + options->mavlink + ", Ping360 " + links.ping360_link + ", Ping1D " +
             links.ping1d_link + (a.arm ? "; will arm" : "; not arming (--arm)") +
             (a.dry_run ? "; dry run" : "") + (a.no_record ? "" : "; recording into " + folder) +
             ". Keys: s stop, p pause, r resume.");
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  auto now = [&] { return std::chrono::duration<double>(Clock::now() - t0).count(); };
  (*loop)->start(0.0);
  double next_ui = 0.0;
  std::optional<double> finished_at;
  int signals_seen = 0;
  bool stop_file_seen = false;
  for (;;) {
    const double t = now();
    operator_inputs(**loop, ui, a, t, signals_seen, stop_file_seen);
    (*loop)->poll(t);
    if (t >= next_ui) {
      ui.show((*loop)->status(), a.dry_run);
      next_ui = t + kUiInterval_s;
    }
    if ((*loop)->finished() && !finished_at) finished_at = t;
    if (finished_at && t - *finished_at > kDisarmGrace_s) break;  // the disarm and its ack had time
    const double wait_s = std::clamp((*loop)->next_command_s() - now(), 0.0, kMaxWait_s);
    pipescan::io::wait_readable((*loop)->fds(), std::chrono::microseconds(static_cast<long>(wait_s * 1e6)));
  }
  ui.show((*loop)->status(), a.dry_run);  // the last state stays on the screen
  ui.keep();
  const pipescan::core::LiveReason why = (*loop)->status().decision.reason;
  ui.message("pipescan-live: stopped (" + std::string(pipescan::core::to_string(why)) + ")");
  if (recorder) {
    if (auto ok = recorder->close(); !ok) {
      std::cerr << "pipescan-live: recording failed: " << pipescan::io::to_string(ok.error()) << "\n";
      return kFailure;
    }
  }
  using R = pipescan::core::LiveReason;  // a run the vehicle ended (never ours, or lost) has failed
  return why == R::NotOurGcs || why == R::NoVehicle || why == R::VehicleLost ? kFailure : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pipescan-live: centres a BlueROV2 in a pipe from its Ping360 and Ping1D, through ArduSub"};
  Args a;
  app.add_option("--config", a.config, "TOML config: links, gains, limits, sonar settings (docs/live.md)")
      ->check(CLI::ExistingFile);
  app.add_flag("--arm", a.arm, "Arm the vehicle (never without this flag)");
  app.add_flag("--dry-run", a.dry_run, "Compute and record every command, send none");
  app.add_option("--record", a.record, "Session folder to record into (default pipescan-live-DATE-TIME)");
  app.add_flag("--no-record", a.no_record, "Record nothing");
  app.add_option("--max-time", a.max_time_s, "Stop driving after this many seconds")
      ->check(CLI::Range(0.1, 86400.0));
  app.add_option("--stop-file", a.stop_file, "Stop when this file appears");
  app.add_option("--mavlink", a.mavlink,
                 "MAVLink link: udpout:HOST:PORT or udpin:ADDR:PORT (default udpout:127.0.0.1:14550)");
  app.add_option("--ping360", a.ping360,
                 "Ping360 link: udpout:HOST:PORT, udpin:ADDR:PORT, serial:PATH[:BAUD] or discover "
                 "(default udpout:127.0.0.1:9092)");
  app.add_option("--ping1d", a.ping1d,
                 "Ping1D link: udpout:HOST:PORT, udpin:ADDR:PORT or serial:PATH[:BAUD] "
                 "(default udpout:127.0.0.1:9090)");
  return pipescan::app::cli_main(app, argc, argv, "pipescan-live", [&] { return run(a); });
}
