// pipescan: the command-line front end. Each subcommand lives in its own <name>_command.cpp and is
// registered here; errors are caught once per command and printed as one line.
#include <CLI/CLI.hpp>
#include <csignal>
#include <exception>
#include <iostream>
#include <string>

#include "commands.h"
#include "pipescan/io/io_error.h"
#include "pipescan/io/output/output_file.h"

namespace {
constexpr int kUsageError = 2;
constexpr int kFailure = 1;

// What a command printed must have reached standard output: a full disk or a closed pipe is a failure.
int checked_stdout(int rc, const std::string& who) {
  std::string reason;
  if (pipescan::io::flush_stdout(reason) && std::cout.good()) return rc;
  std::cerr << who << ": cannot write to standard output: " << (reason.empty() ? "write failed" : reason)
            << "\n";
  return rc == 0 ? kFailure : rc;
}

int run(int argc, char** argv, std::string& who) {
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
        who += " " + command.cli->get_name();
        return command.run();
      } catch (const pipescan::io::EnvironmentError& e) {
        std::cerr << "pipescan " << command.cli->get_name() << ": " << e.what() << "\n";
        return kFailure;
      } catch (const std::exception& e) {
        std::cerr << "pipescan " << command.cli->get_name() << ": " << e.what() << "\n";
        return kUsageError;
      }
    }
  }
  return kUsageError;
}
}  // namespace

int main(int argc, char** argv) {
  // Past a file size limit (ulimit -f) write(2) then fails with EFBIG, reported with its file,
  // instead of the signal killing the process with a temporary left.
  std::signal(SIGXFSZ, SIG_IGN);
  std::cout.rdbuf(pipescan::io::stdout_buffer());  // buffered, and its write errors kept
  std::string who = "pipescan";
  const int rc = run(argc, argv, who);
  return checked_stdout(rc, who);
}
