// pipescan report INPUT... --out DIR [-j N] [--shard i/n]: one report per inspection, in parallel,
// with an index over the batch. Headless (Qt's offscreen platform).
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <iostream>
#include <mutex>
#include <sstream>
#include <thread>

#include "commands.h"
#include "headless_gui.h"
#include "inspection_cli.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/reports/batch.h"
#include "pipescan/reports/inspection_analysis.h"
#include "pipescan/reports/inspection_report.h"

namespace pipescan::app {
namespace {

constexpr const char* kVersion = "0.1.0";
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

std::string read_text(const std::string& file) {
  if (file.empty()) return "";
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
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
  cli->add_option("inputs", args->inputs, "Logs, session folders or folders of them")
      ->required()
      ->check(CLI::ExistingPath);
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
    auto found = reports::discover_inputs(paths);
    if (!found) {
      std::cerr << who << io::to_string(found.error()) << "\n";
      return 1;
    }
    std::vector<reports::BatchInput> inputs = std::move(*found);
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
    const auto gui = make_headless_gui();
    std::filesystem::create_directories(args->out);
    const std::string config_text = read_text(args->inspection.config) + args->inspection.estimator +
                                    std::to_string(args->inspection.radius_m.value_or(0)) +
                                    args->inspection.station;
    std::vector<reports::IndexEntry> entries(inputs.size());
    Progress progress(inputs.size());
    std::atomic<std::size_t> next{0};
    std::atomic<bool> all_ok{true};
    auto worker = [&]() {
      for (std::size_t k = next++; k < inputs.size(); k = next++) {
        const reports::BatchInput& input = inputs[k];
        reports::IndexEntry& e = entries[k];
        e.id = input.id;
        e.input = input.path.string();
        const auto out = std::filesystem::path(args->out) / input.id;
        const std::string stamp = reports::input_stamp(input, config_text, kVersion);
        if (!args->force && reports::up_to_date(out, stamp)) {
          e.status = "skipped (up to date)";
          e.report = input.id + "/report.pdf";
          progress.done(input.id, e.status);
          continue;
        }
        try {
          io::Session session;
          if (input.session) {
            auto s = io::read_session(input.path);
            if (!s) throw std::runtime_error(io::to_string(s.error()));
            session = *s;
          } else {
            session.folder = input.path.parent_path();
            session.ping360 = input.path;
          }
          pipeline::InspectionOptions options = *base_options;
          pipeline::apply_session(session, options, args->inspection.radius_m.has_value());
          auto result = reports::analyse_inspection(session, options);
          if (!result) throw std::runtime_error(io::to_string(result.error()));
          result->id = input.id;
          reports::ReportOptions ro;
          ro.rules = options.defects;
          ro.ping360_zero_clock_hour = options.tracker.mounting.ping360.zero_clock_hour;
          ro.ping360_clockwise = !options.tracker.mounting.ping360.counter_clockwise;
          if (auto ok = reports::write_report(out, *result, ro); !ok)
            throw std::runtime_error(io::to_string(ok.error()));
          if (auto ok = reports::write_stamp(out, stamp); !ok)
            throw std::runtime_error(io::to_string(ok.error()));
          e.status = "ok";
          e.length_m = result->length_m();
          e.worst_defect = reports::worst_defect_text(*result);
          e.report = input.id + "/report.pdf";
        } catch (const std::exception& ex) {
          e.status = "failed";
          e.reason = ex.what();
          all_ok = false;
          std::cerr << "\n" << who << input.id << ": " << ex.what() << "\n";
        }
        progress.done(input.id, e.status);
      }
    };
    std::vector<std::thread> threads;
    const int n = std::min<int>(args->jobs, static_cast<int>(inputs.size()));
    for (int t = 1; t < n; ++t) threads.emplace_back(worker);
    worker();
    for (auto& t : threads) t.join();
    if (auto ok = reports::write_index(args->out, entries); !ok) {
      std::cerr << who << io::to_string(ok.error()) << "\n";
      return 1;
    }
    std::size_t failed = 0;
    for (const auto& e : entries) failed += e.status == "failed";
    std::cout << "wrote " << args->out << ": " << entries.size() - failed << " of " << entries.size()
              << " inspections, index.csv and index.html\n";
    return all_ok ? 0 : 1;
  };
  return {cli, run};
}

}  // namespace pipescan::app
