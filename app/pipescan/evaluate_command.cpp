// pipescan evaluate LOG --labels FILE: accuracy of every range detector on one Ping360 log against
// ground truth: a labels CSV (io/labels/range_labels.h) or the simulator's truth_pings.csv (told apart
// by the header: `wall_range_m` and `index`). Labels match pings by ping_index (the log's usable
// Ping360 profiles from 0 in file order); time and angle are checked and disagreements reported.
// Errors are computed on each ping's raw range (range_raw_m of `pipescan ranges`); the filtered range
// is scored too. In the simulator's truth, a dropout ping (no echo rendered) counts as "no wall".
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "pipescan/core/eval/range_metrics.h"
#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/config/config_file.h"
#include "pipescan/io/config/range_options_file.h"
#include "pipescan/io/labels/range_labels.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::app {

// ranges_command.cpp: defaults, then the config's [ranges] sections (first_return included).
std::vector<std::string> read_range_config(const std::string& path, core::RangeExtractorOptions& options);

namespace {

using nlohmann::json;

// A ping's time in the log is truncated to the millisecond (Ping Viewer's record clock); labels and
// the simulator's truth carry more digits.
constexpr double kTimeTolerance_s = 0.0015;

struct Truth {
  std::optional<double> range_m;
  double time_s = 0.0;
  double angle_grad = 0.0;
};

struct StoredPing {
  core::SonarProfile profile;  // intensity re-pointed into `samples` once the log is read
  std::size_t offset = 0;      // first sample in `samples`
  int angle_grad = 0;
};

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  for (char c : line) {
    if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell.push_back(c);
    }
  }
  cells.push_back(cell);
  return cells;
}

// The simulator's truth_pings.csv (docs/simulator.md): index, time_s, angle_grad, wall_range_m, ...,
// dropout. nullopt when the file is not one (then it is read as a labels file).
std::optional<io::Result<std::map<std::size_t, Truth>>> read_sim_truth(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line) && (line.empty() || line[0] == '#')) {
  }
  const auto header = split(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  if (!column.count("wall_range_m") || !column.count("index")) return std::nullopt;
  for (const char* name : {"time_s", "angle_grad"}) {
    if (!column.count(name)) {
      return io::Result<std::map<std::size_t, Truth>>(
          tl::unexpected(io::IoError{path, 1, std::nullopt, name, "the truth header has no such column"}));
    }
  }
  std::map<std::size_t, Truth> truth;
  std::size_t line_no = 1;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split(line);
    auto cell = [&](const char* name) -> std::string {
      const auto it = column.find(name);
      return it != column.end() && it->second < cells.size() ? cells[it->second] : std::string();
    };
    try {
      Truth t;
      t.time_s = std::stod(cell("time_s"));
      t.angle_grad = std::stod(cell("angle_grad"));
      if (!cell("wall_range_m").empty()) t.range_m = std::stod(cell("wall_range_m"));
      if (cell("dropout") == "1") t.range_m.reset();  // nothing was rendered: no wall to find
      truth[static_cast<std::size_t>(std::stoul(cell("index")))] = t;
    } catch (const std::exception&) {
      return io::Result<std::map<std::size_t, Truth>>(tl::unexpected(
          io::IoError{path, line_no, std::nullopt, "truth line " + std::to_string(line_no), "not a number"}));
    }
  }
  return io::Result<std::map<std::size_t, Truth>>(std::move(truth));
}

json metrics_json(const core::RangeMetrics& m) {
  auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  return json{{"pings", m.pings},
              {"with_wall", m.with_wall},
              {"detected", m.detected},
              {"detection_rate", m.detection_rate()},
              {"false_detections", m.false_detections},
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

struct Pipeline {
  std::string name;
  core::RangeExtractorOptions options;
};

}  // namespace

Command add_evaluate_command(CLI::App& app) {
  struct Args {
    std::string log, labels, config;
    double speed_of_sound_m_s = io::ping::kDefaultSpeedOfSound_m_s;
    bool json = false;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli = app.add_subcommand(
      "evaluate",
      "Score every range detector on a Ping360 log against ground truth (a labels CSV, or the simulator's\n"
      "truth_pings.csv): pings, RMSE, MAE, 95th-percentile absolute error, mean error (bias), detection rate\n"
      "and false detections, on each ping's raw range and on the filtered one. Labels match pings by\n"
      "ping_index; time/angle disagreements are reported. Exit status 0, 1 when an input cannot be read.");
  cli->add_option("log", args->log, "Ping Viewer .bin log of a Ping360")->required()->check(CLI::ExistingFile);
  cli->add_option("--labels", args->labels, "Labels CSV or the simulator's truth_pings.csv")
      ->required()
      ->check(CLI::ExistingFile);
  cli->add_option("--config", args->config, "TOML config with [ranges] sections: stage parameters of every detector")
      ->check(CLI::ExistingFile);
  cli->add_option("--speed-of-sound", args->speed_of_sound_m_s, "Speed of sound (m/s); it is not in the log")
      ->capture_default_str()
      ->check(CLI::Range(1000.0, 2000.0));
  cli->add_flag("--json", args->json, "Print one JSON object instead of the table");

  auto run = [args]() {
    core::RangeExtractorOptions base;
    const auto errors = read_range_config(args->config, base);
    for (const auto& e : errors) std::cerr << "pipescan evaluate: " << e << "\n";
    if (!errors.empty()) return 1;

    // Ground truth, by ping_index.
    std::map<std::size_t, Truth> truth;
    std::string truth_kind;
    if (auto sim = read_sim_truth(args->labels)) {
      if (!*sim) {
        std::cerr << "pipescan evaluate: " << io::to_string(sim->error()) << "\n";
        return 1;
      }
      truth = std::move(**sim);
      truth_kind = "simulator truth";
    } else {
      auto labels = io::read_range_labels(args->labels);
      if (!labels) {
        std::cerr << "pipescan evaluate: " << io::to_string(labels.error()) << "\n";
        return 1;
      }
      truth_kind = "labels";
      const std::string log_name = std::filesystem::path(args->log).filename().string();
      std::size_t other_logs = 0, duplicates = 0;
      for (const auto& l : *labels) {
        if (!l.log.empty() && l.log != log_name) {
          ++other_logs;
          continue;
        }
        duplicates += truth.count(l.ping_index);
        truth[l.ping_index] = Truth{l.range_m, l.time_s, l.angle_grad};
      }
      if (other_logs) {
        std::cerr << "pipescan evaluate: " << other_logs << " labels name another log than " << log_name
                  << ": ignored\n";
      }
      if (duplicates) std::cerr << "pipescan evaluate: " << duplicates << " pings labelled twice: the last label kept\n";
    }

    // The log's usable profiles, copied once.
    auto reader = io::pingviewer::LogReader::open(args->log);
    if (!reader) {
      std::cerr << "pipescan evaluate: " << io::to_string(reader.error()) << "\n";
      return 1;
    }
    std::vector<StoredPing> pings;
    std::vector<std::uint8_t> samples;
    std::size_t problems = 0, bad = 0;
    auto keep = [&](const auto& m, double t_s) {
      if (io::ping::ping360_profile_problem(m.number_of_samples, m.data.size())) {
        ++bad;
        return;
      }
      StoredPing p;
      p.profile = io::ping::to_sonar_profile(m, t_s, args->speed_of_sound_m_s);
      p.offset = samples.size();
      p.angle_grad = m.angle;
      samples.insert(samples.end(), m.data.begin(), m.data.end());
      pings.push_back(p);
    };
    while (auto item = (*reader)->next()) {
      if (!*item) {
        ++problems;
        continue;
      }
      if (const auto* m = std::get_if<io::ping::Ping360DeviceData>(&(*item)->message)) keep(*m, (*item)->t_s);
      if (const auto* a = std::get_if<io::ping::Ping360AutoDeviceData>(&(*item)->message)) keep(*a, (*item)->t_s);
    }
    for (auto& p : pings) p.profile.intensity = std::span(samples).subspan(p.offset, p.profile.intensity.size());

    // Which pings are scored, and whether labels and log agree on them.
    std::size_t time_mismatch = 0, angle_mismatch = 0, beyond_log = 0;
    std::optional<std::size_t> first_mismatch;
    for (const auto& [index, t] : truth) {
      if (index >= pings.size()) {
        ++beyond_log;
        continue;
      }
      const bool time_ok = std::abs(pings[index].profile.t_s - t.time_s) <= kTimeTolerance_s;
      const bool angle_ok = std::fmod(std::abs(pings[index].angle_grad - t.angle_grad), 400.0) < 1e-6;
      time_mismatch += !time_ok;
      angle_mismatch += !angle_ok;
      if ((!time_ok || !angle_ok) && !first_mismatch) first_mismatch = index;
    }
    if (time_mismatch || angle_mismatch) {
      std::cerr << "pipescan evaluate: labels and log disagree: " << time_mismatch << " times (> "
                << kTimeTolerance_s * 1000 << " ms), " << angle_mismatch << " angles; first at ping_index "
                << *first_mismatch << " (log " << pings[*first_mismatch].profile.t_s << " s, "
                << pings[*first_mismatch].angle_grad << " grad; labels " << truth[*first_mismatch].time_s << " s, "
                << truth[*first_mismatch].angle_grad << " grad)\n";
    }
    if (beyond_log) std::cerr << "pipescan evaluate: " << beyond_log << " labels beyond the log's " << pings.size() << " pings\n";

    std::vector<Pipeline> pipelines;
    auto add = [&](std::string name, core::Detector d, core::BinMapping mapping, bool filter) {
      core::RangeExtractorOptions o = base;
      o.detector = d;
      o.mapping = mapping;
      o.filter_enabled = filter;
      pipelines.push_back({std::move(name), o});
    };
    add("paper (published mapping)", core::Detector::Paper, core::BinMapping::Published, true);
    add("paper (edge_centre mapping)", core::Detector::Paper, core::BinMapping::EdgeCentre, base.filter_enabled);
    add("cwt (edge_centre mapping)", core::Detector::Cwt, core::BinMapping::EdgeCentre, base.filter_enabled);
    add("threshold", core::Detector::Threshold, base.mapping, base.filter_enabled);
    add("strongest", core::Detector::Strongest, base.mapping, base.filter_enabled);
    add("first_return", core::Detector::FirstReturn, base.mapping, base.filter_enabled);
    pipelines.push_back({"default (" + std::string(core::to_string(base.detector)) + ")", base});

    json results = json::array();
    std::ostringstream table;
    table << "detector                         pings  det.rate  false  RMSE mm   MAE mm   p95 mm  bias mm | "
             "filtered RMSE mm  det.rate\n";
    for (const auto& pipeline : pipelines) {
      core::RangeExtractor extractor(pipeline.options);
      core::RangeMetricsAccumulator raw, filtered;
      for (std::size_t i = 0; i < pings.size(); ++i) {
        const core::RangeEstimate e = extractor.process(pings[i].profile);
        const auto t = truth.find(i);
        if (t == truth.end()) continue;
        raw.add(t->second.range_m, e.detection.range_m);
        filtered.add(t->second.range_m, e.filtered_range_m);
      }
      const core::RangeMetrics r = raw.result();
      const core::RangeMetrics f = filtered.result();
      json j{{"name", pipeline.name},
             {"detector", core::to_string(pipeline.options.detector)},
             {"mapping", core::to_string(pipeline.options.mapping)},
             {"filter_enabled", pipeline.options.filter_enabled},
             {"raw", metrics_json(r)},
             {"filtered", metrics_json(f)}};
      results.push_back(j);
      char line[256];
      std::snprintf(line, sizeof line, "%-31s %6zu  %7.2f%%  %5zu  %7s  %7s  %7s  %7s | %16s  %7.2f%%\n",
                    pipeline.name.c_str(), r.pings, 100.0 * r.detection_rate(), r.false_detections,
                    mm(r.rmse_m).c_str(), mm(r.mae_m).c_str(), mm(r.p95_abs_error_m).c_str(),
                    mm(r.mean_error_m).c_str(), mm(f.rmse_m).c_str(), 100.0 * f.detection_rate());
      table << line;
    }

    if (args->json) {
      json out{{"log", args->log},
               {"labels", args->labels},
               {"labels_kind", truth_kind},
               {"log_pings", pings.size()},
               {"log_bad_profiles", bad},
               {"log_problems", problems},
               {"labelled_pings", truth.size()},
               {"labels_beyond_log", beyond_log},
               {"time_mismatches", time_mismatch},
               {"angle_mismatches", angle_mismatch},
               {"default_detector", core::to_string(base.detector)},
               {"detectors", results}};
      std::cout << out.dump(2) << "\n";
    } else {
      std::cout << args->log << " against " << truth_kind << " " << args->labels << "\n"
                << "  " << pings.size() << " usable Ping360 profiles (" << bad << " unusable, " << problems
                << " parse problems), " << truth.size() << " labelled\n"
                << "  errors on each ping's raw range (range_raw_m); bias = mean(estimate - truth)\n\n"
                << table.str();
    }
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app
