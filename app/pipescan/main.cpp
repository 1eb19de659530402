// pipescan: the command-line front end. Each subcommand lives in its own <name>_command.cpp and is
// registered here; errors are caught once per command and printed as one line.
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <string>

#include "commands.h"
#include "pipescan/io/io_error.h"

namespace {
constexpr int kUsageError = 2;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"pipescan: in-pipe inspection from Ping360 and Ping1D sonar logs"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("pipescan ") + pipescan::app::kVersion);
  const std::vector<pipescan::app::Command> commands = pipescan::app::all_commands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help and --version exit 0; every usage error exits 2, as the help says (not CLI11's codes).
    return app.exit(e) == 0 ? 0 : kUsageError;
  }
  for (const auto& command : commands) {
    if (command.cli->parsed()) {
      try {
        return command.run();
      } catch (const pipescan::io::EnvironmentError& e) {
        std::cerr << "pipescan " << command.cli->get_name() << ": " << e.what() << "\n";
        return 1;
      } catch (const std::exception& e) {
        std::cerr << "pipescan " << command.cli->get_name() << ": " << e.what() << "\n";
        return kUsageError;
      }
    }
  }
  return kUsageError;
}
