#pragma once
// The table of pipescan subcommands: each add_* function declares its options on a CLI11
// subcommand and returns the function that runs it (exit status: 0 success, 1 input problems, 2 usage).
#include <CLI/CLI.hpp>
#include <functional>
#include <vector>

namespace pipescan::app {

inline constexpr const char* kVersion = "0.1.0";  // in --version and every report's stamp

struct Command {
  CLI::App* cli = nullptr;
  std::function<int()> run;
};

Command add_info_command(CLI::App& app);
Command add_fan_command(CLI::App& app);
Command add_simulate_command(CLI::App& app);
Command add_sim2d_command(CLI::App& app);
Command add_ranges_command(CLI::App& app);
Command add_evaluate_command(CLI::App& app);
Command add_track_command(CLI::App& app);
Command add_inspect_command(CLI::App& app);
Command add_report_command(CLI::App& app);
Command add_index_command(CLI::App& app);

inline std::vector<Command> all_commands(CLI::App& app) {
  return {add_info_command(app),  add_fan_command(app),     add_simulate_command(app),
          add_sim2d_command(app), add_ranges_command(app),  add_evaluate_command(app),
          add_track_command(app), add_inspect_command(app), add_report_command(app),
          add_index_command(app)};
}

}  // namespace pipescan::app
