// pipescan index OUT DIR...: one index over the batch folders of a sharded report (each shard's
// index.csv), written as OUT/index.csv and OUT/index.html with every report linked from OUT.
#include <iostream>

#include "commands.h"
#include "pipescan/io/output/folder_lock.h"
#include "pipescan/reports/batch.h"

namespace pipescan::app {

Command add_index_command(CLI::App& app) {
  struct Args {
    std::string out;
    std::vector<std::string> dirs;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli = app.add_subcommand(
      "index",
      "Join the indexes of several report folders (the shards of one batch: pipescan report --shard i/n)\n"
      "into one index.csv and index.html in OUT, each report linked from there. An inspection found in\n"
      "two folders keeps the entry of the last. Exit status 0, 1 when a folder's index cannot be read.");
  cli->add_option("out", args->out, "Folder for the joined index")->required();
  cli->add_option("dirs", args->dirs, "Report folders, each with an index.csv")
      ->required()
      ->check(CLI::ExistingDirectory);
  auto run = [args]() {
    const std::vector<std::filesystem::path> dirs(args->dirs.begin(), args->dirs.end());
    auto lock = io::FolderLock::acquire(args->out);  // as report holds it: one index writer at a time
    if (!lock) {
      std::cerr << "pipescan index: " << io::to_string(lock.error()) << "\n";
      return 1;
    }
    const auto n = reports::merge_indexes(args->out, dirs);
    if (!n) {
      std::cerr << "pipescan index: " << io::to_string(n.error()) << "\n";
      return 1;
    }
    std::cout << "wrote " << args->out << ": index.csv and index.html over " << *n << " inspections from "
              << dirs.size() << " folders\n";
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app
