// pipescan report INPUT... --out DIR [-j N] [--shard i/n]: one report per inspection, in parallel,
// with an index over the batch. Headless (Qt's offscreen platform).
#include <unistd.h>

#include <chrono>
#include <iostream>
#include <mutex>

#include "commands.h"
#include "headless_gui.h"
#include "inspection_cli.h"
#include "pipescan/io/output/folder_lock.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/reports/batch.h"
#include "pipescan/reports/batch_runner.h"

namespace pipescan::app {
namespace {

constexpr int kBarWidth = 30;

// Progress on stderr: a bar with an ETA on a terminal, plain lines otherwise.
class Progress {
 public:
  Progress(std::size_t total)
      : total_(total), tty_(isatty(STDERR_FILENO) != 0), start_(std::chrono::steady_clock::now()) {}
  void done(const std::string& id, const std::string& status) {
    std::lock_guard lock(mutex_);
    ++done_;
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = done_ ? elapsed / done_ * (total_ - done_) : 0.0;
    if (tty_) {
      const int filled = total_ ? static_cast<int>(kBarWidth * done_ / total_) : kBarWidth;
      std::cerr << "\r[" << std::string(filled, '#') << std::string(kBarWidth - filled, '-') << "] " << done_
                << "/" << total_ << "  ETA " << static_cast<int>(eta + 0.5) << " s   "
                << (done_ == total_ ? "\n" : "") << std::flush;
    } else {
      std::cerr << "report: " << done_ << "/" << total_ << " " << id << " " << status << " (ETA "
                << static_cast<int>(eta + 0.5) << " s)\n";
    }
  }

 private:
  std::mutex mutex_;
  std::size_t total_, done_ = 0;
  bool tty_;
  std::chrono::steady_clock::time_point start_;
};

// The input folder that --out is, if any (a session, or the folder of a log the batch reads): its
// index, lock and reports would land among the recordings.
std::optional<std::string> out_among_inputs(const std::string& out,
                                            const std::vector<reports::BatchInput>& inputs) {
  std::error_code ec;
  const auto canonical = [&](const std::filesystem::path& p) {
    return std::filesystem::weakly_canonical(std::filesystem::absolute(p), ec);
  };
  const auto target = canonical(out);
  for (const auto& input : inputs) {
    if (input.session && canonical(input.path) == target) return input.path.string();
    for (const auto& file : input.files)
      if (canonical(file).parent_path() == target) return file.parent_path().string();
  }
  if (std::filesystem::exists(target / io::kSessionFileName, ec)) return target.string();
  return std::nullopt;
}

}  // namespace

Command add_report_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string out, shard;
    int jobs = 1;
    bool force = false;
    InspectionArgs inspection;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli = app.add_subcommand("report",
                                     "Reports for one inspection or a batch: each input is a Ping360 log, a "
                                     "session folder, or a folder searched\n"
                                     "recursively for session folders. Per inspection, in --out/<id>/: "
                                     "report.pdf, PNG figures, sections.csv,\n"
                                     "defects.csv/json, summary.json, cloud.ply, mesh.ply. Over the batch: "
                                     "index.csv and index.html. Inputs whose\n"
                                     "outputs are up to date are skipped (--force redoes them). Exit status "
                                     "0 when every inspection succeeded.");
  // Not checked here: an input that is missing or unreadable is a failed row of the index, and the
  // others go on.
  cli->add_option("inputs", args->inputs, "Logs, session folders or folders of them")->required();
  cli->add_option("--out", args->out, "Folder for the reports")->required();
  cli->add_option("-j,--jobs", args->jobs, "Inspections in parallel")
      ->capture_default_str()
      ->check(CLI::Range(1, 256));
  cli->add_option("--shard", args->shard,
                  "i/n: only this machine's share of the batch (1-based, e.g. $SLURM_ARRAY_TASK_ID/8)");
  cli->add_flag("--force", args->force, "Redo inspections whose outputs are up to date");
  add_inspection_options(*cli, args->inspection);
  auto run = [args]() {
    const std::string who = "pipescan report: ";
    auto base_options = inspection_options(args->inspection, "report");
    if (!base_options) return 2;
    std::vector<std::filesystem::path> paths(args->inputs.begin(), args->inputs.end());
    std::vector<reports::BatchInput> inputs = reports::discover_inputs(paths);
    if (!args->shard.empty()) {
      const auto shard = reports::parse_shard(args->shard);
      if (!shard) {
        std::cerr << who << "--shard " << args->shard << ": expected i/n with 1 <= i <= n\n";
        return 2;
      }
      inputs = reports::select_shard(std::move(inputs), *shard);
    }
    if (inputs.empty()) {
      std::cerr << who << "no inspection found among the inputs\n";
      return 1;
    }
    if (const auto clash = out_among_inputs(args->out, inputs)) {
      std::cerr << who << "--out " << args->out << " is the input folder " << *clash
                << ": the index and the reports would be written among its recordings\n";
      return 2;
    }
    auto lock = io::FolderLock::acquire(args->out);  // held until the index is written
    if (!lock) {
      std::cerr << who << io::to_string(lock.error()) << "\n";
      return 1;
    }
    const auto gui = make_headless_gui();
    reports::BatchRunOptions batch;
    batch.out = args->out;
    batch.jobs = args->jobs;
    batch.force = args->force;
    batch.version = kVersion;
    batch.inspection = *base_options;
    Progress progress(inputs.size());
    auto entries = reports::run_batch(inputs, batch, [&](const reports::IndexEntry& e) {
      if (e.status == "failed" || e.status == "skipped")
        std::cerr << "\n" << who << e.id << ": " << e.status << ": " << e.reason << "\n";
      progress.done(e.id, e.status);
    });
    std::size_t failed = 0, skipped = 0;
    for (const auto& e : entries) failed += e.status == "failed", skipped += e.status == "skipped";
    const std::size_t ran = entries.size() - skipped;
    const std::size_t earlier = reports::keep_earlier_entries(args->out, entries);
    if (auto ok = reports::write_index(args->out, entries); !ok) {
      std::cerr << who << io::to_string(ok.error()) << "\n";
      return 1;
    }
    std::cout << "wrote " << args->out << ": " << ran - failed << " of " << ran << " inspections";
    if (skipped) std::cout << ", " << skipped << " entries skipped";
    if (earlier) std::cout << ", " << earlier << " kept from earlier runs";
    std::cout << "; index.csv and index.html\n";
    if (ran == 0) std::cerr << who << "no inspection found among the inputs (each entry is in the index)\n";
    return failed == 0 && ran > 0 ? 0 : 1;
  };
  return {cli, run};
}

}  // namespace pipescan::app
