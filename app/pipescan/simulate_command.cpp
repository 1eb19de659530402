// pipescan simulate CONFIG --out DIR: a simulated traversal as Ping Viewer logs plus ground truth.
#include <iostream>

#include "commands.h"
#include "pipescan/sim/dataset_writer.h"
#include "pipescan/sim/simulation_config.h"

namespace pipescan::app {

Command add_simulate_command(CLI::App& app) {
  struct Args {
    std::string config, out;
    std::optional<int> seed;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli = app.add_subcommand(
      "simulate",
      "Simulate a traversal of a pipe (geometry, deformations, vehicle motion, Ping360 and Ping1D "
      "acoustics,\n"
      "depth and IMU) from a TOML scenario, and write ping360.bin and ping1d.bin (Ping Viewer logs) with "
      "the\n"
      "ground truth (truth_pings.csv, truth_ping1d.csv, truth_nav.csv, defects.csv/json, scenario.json).\n"
      "Seeded: the same scenario gives byte-identical files. Keys and columns: docs/simulator.md.");
  cli->add_option("config", args->config, "Scenario file (TOML, [sim.*] sections)")
      ->required()
      ->check(CLI::ExistingFile);
  cli->add_option("--out", args->out, "Folder to write (created if needed)")->required();
  cli->add_option("--seed", args->seed, "Override the scenario's seed");
  auto run = [args]() {
    auto options = sim::load_simulation_options(args->config);
    if (!options) {
      std::cerr << "pipescan simulate: " << args->config << ":\n" << options.error().what << "\n";
      return 1;
    }
    if (args->seed) options->seed = *args->seed;
    auto summary = sim::write_dataset(*options, args->out);
    if (!summary) {
      std::cerr << "pipescan simulate: " << io::to_string(summary.error()) << "\n";
      return 1;
    }
    std::cout << "wrote " << args->out << ": " << summary->ping360_pings << " Ping360 pings, "
              << summary->ping1d_readings << " Ping1D readings, " << summary->nav_samples << " nav samples\n";
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app
