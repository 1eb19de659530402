// pipescan evaluate LOG --labels FILE [--labels FILE2...]: accuracy of every range detector on one Ping360
// log against ground truth: a labels CSV (io/labels/range_labels.h) or the simulator's truth_pings.csv
// (io/labels/ground_truth.h). The scoring is pipeline/range_evaluation.h; this prints it. Errors are
// computed on each ping's raw range (range_raw_m of `pipescan ranges`); the filtered range is scored too.
// Further labels files are compared with the first (pipeline/review/label_comparison.h).
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "cli_checks.h"
#include "commands.h"
#include "input_spool.h"
#include "pipescan/io/labels/ground_truth.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/pipeline/range_evaluation.h"
#include "pipescan/pipeline/review/label_comparison.h"

namespace pipescan::app {

// ranges_command.cpp: defaults, then the config's [ranges] sections (first_return included).
std::vector<std::string> read_range_config(const std::string& path, core::RangeExtractorOptions& options);

namespace {

using nlohmann::json;

json metrics_json(const core::RangeMetrics& m) {
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  return json{{"pings", m.pings},
              {"with_wall", m.with_wall},
              {"detected", m.detected},
              {"detection_rate", m.detection_rate()},
              {"false_detections", m.false_detections},
              {"within_tolerance", m.within_tolerance},
              {"tolerance_m", core::RangeMetrics::kTolerance_m},
              {"rmse_m", opt(m.rmse_m)},
              {"mae_m", opt(m.mae_m)},
              {"p95_abs_error_m", opt(m.p95_abs_error_m)},
              {"mean_error_m", opt(m.mean_error_m)}};
}

std::string mm(const std::optional<double>& v) {
  if (!v) return "-";
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", *v * 1000.0);
  return buffer;
}

}  // namespace

Command add_evaluate_command(CLI::App& app) {
  struct Args {
    std::string log, config;
    std::vector<std::string> labels;  // the first is scored; the others are compared with it
    double speed_of_sound_m_s = io::ping::kDefaultSpeedOfSound_m_s;
    bool json = false;
    SpoolLimits spool;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli = app.add_subcommand(
      "evaluate",
      "Score every range detector on a Ping360 log against ground truth (a labels CSV, or the simulator's\n"
      "truth_pings.csv): pings, RMSE, MAE, 95th-percentile absolute error, mean error (bias), detection "
      "rate\n"
      "and false detections, on each ping's raw range and on the filtered one. Labels match pings by\n"
      "ping_index; time/angle disagreements are reported. Given --labels more than once, the detectors are\n"
      "scored on the first and each other file is compared with it: Cohen's kappa for wall / no wall, the\n"
      "RMSE and mean of the range differences, the largest per-profile differences. Exit status 0, 1 when "
      "an\n"
      "input cannot be read, 2 for a usage error (an option or the config).");
  cli->add_option("log", args->log, "Ping Viewer .bin log of a Ping360")->required()->check(log_input());
  cli->add_option("--labels", args->labels,
                  "Labels CSV or the simulator's truth_pings.csv (again: another labeler's)")
      ->required()
      ->check(CLI::ExistingFile);
  cli->add_option("--config", args->config,
                  "TOML config with [ranges] sections: stage parameters of every detector")
      ->check(CLI::ExistingFile);
  cli->add_option("--speed-of-sound", args->speed_of_sound_m_s, "Speed of sound (m/s); it is not in the log")
      ->capture_default_str()
      ->check(finite_in(io::ping::kMinSpeedOfSound_m_s, io::ping::kMaxSpeedOfSound_m_s));
  cli->add_flag("--json", args->json, "Print one JSON object instead of the table");

  add_spool_options(*cli, args->spool);
  auto run = [args]() {
    InputSpool spool(args->spool);
    if (!spool.take_in_place(args->log, "pipescan evaluate: ")) return 1;
    core::RangeExtractorOptions base;
    const auto errors = read_range_config(args->config, base);
    for (const auto& e : errors) std::cerr << "pipescan evaluate: " << e << "\n";
    if (!errors.empty()) return 2;  // a config error is a usage error, as in every command

    const std::string log_name = std::filesystem::path(args->log).filename().string();
    auto truth = io::read_ground_truth(args->labels.front(), log_name);
    if (!truth) {
      std::cerr << "pipescan evaluate: " << io::to_string(truth.error()) << "\n";
      return 1;
    }
    if (truth->other_logs)
      std::cerr << "pipescan evaluate: " << truth->other_logs << " labels name another log than " << log_name
                << ": ignored\n";
    if (truth->duplicates)
      std::cerr << "pipescan evaluate: " << truth->duplicates
                << " pings labelled twice: the last label kept\n";
    auto evaluation = pipeline::evaluate_ranges(args->log, *truth, base, args->speed_of_sound_m_s);
    if (!evaluation) {
      std::cerr << "pipescan evaluate: " << io::to_string(evaluation.error()) << "\n";
      return 1;
    }
    const pipeline::RangeEvaluation& e = *evaluation;
    if (const auto& m = e.first_mismatch) {
      std::cerr << "pipescan evaluate: labels and log disagree: " << e.time_mismatches << " times (> "
                << pipeline::kLabelTimeTolerance_s * 1000 << " ms), " << e.angle_mismatches
                << " angles; first at ping_index " << m->ping_index << " (log " << m->log_time_s << " s, "
                << m->log_angle_grad << " grad; labels " << m->truth_time_s << " s, " << m->truth_angle_grad
                << " grad)\n";
    }
    if (e.beyond_log)
      std::cerr << "pipescan evaluate: " << e.beyond_log << " labels beyond the log's " << e.log_pings
                << " pings\n";

    std::vector<pipeline::LabelComparison> comparisons;
    for (std::size_t i = 1; i < args->labels.size(); ++i) {
      auto c = pipeline::compare_labels(args->labels.front(), args->labels[i], log_name);
      if (!c) {
        std::cerr << "pipescan evaluate: " << io::to_string(c.error()) << "\n";
        return 1;
      }
      comparisons.push_back(std::move(*c));
    }

    json results = json::array();
    std::ostringstream table;
    table << "detector                         pings  det.rate  false  RMSE mm   MAE mm   p95 mm  bias mm | "
             "filtered RMSE mm  det.rate\n";
    for (const auto& score : e.scores) {
      const core::RangeMetrics& r = score.raw;
      const core::RangeMetrics& f = score.filtered;
      const auto& o = score.variant.options;
      results.push_back(json{{"name", score.variant.name},
                             {"detector", core::to_string(o.detector)},
                             {"mapping", core::to_string(o.mapping)},
                             {"filter_enabled", o.filter_enabled},
                             {"raw", metrics_json(r)},
                             {"filtered", metrics_json(f)}});
      char line[256];
      std::snprintf(line, sizeof line, "%-31s %6zu  %7.2f%%  %5zu  %7s  %7s  %7s  %7s | %16s  %7.2f%%\n",
                    score.variant.name.c_str(), r.pings, 100.0 * r.detection_rate(), r.false_detections,
                    mm(r.rmse_m).c_str(), mm(r.mae_m).c_str(), mm(r.p95_abs_error_m).c_str(),
                    mm(r.mean_error_m).c_str(), mm(f.rmse_m).c_str(), 100.0 * f.detection_rate());
      table << line;
    }

    if (args->json) {
      json out{{"log", args->log},
               {"labels", args->labels.front()},
               {"labels_kind", truth->kind},
               {"log_pings", e.log_pings},
               {"log_bad_profiles", e.bad_profiles},
               {"log_problems", e.problems},
               {"labelled_pings", truth->pings.size()},
               {"labels_beyond_log", e.beyond_log},
               {"time_mismatches", e.time_mismatches},
               {"angle_mismatches", e.angle_mismatches},
               {"default_detector", core::to_string(base.detector)},
               {"detectors", results}};
      if (!comparisons.empty()) {
        json agreement = json::array();
        for (const auto& c : comparisons) agreement.push_back(pipeline::comparison_json(c));
        out["agreement"] = agreement;
      }
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << args->log << " against " << truth->kind << " " << args->labels.front() << "\n"
                << "  " << e.log_pings << " usable Ping360 profiles (" << e.bad_profiles << " unusable, "
                << e.problems << " parse problems), " << truth->pings.size() << " labelled\n"
                << "  errors on each ping's raw range (range_raw_m); bias = mean(estimate - truth)\n\n"
                << table.str();
      for (const auto& c : comparisons)
        std::cout << "\nAgreement between labelers\n" << pipeline::comparison_text(c);
    }
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app
