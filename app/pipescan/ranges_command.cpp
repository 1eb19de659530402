// pipescan ranges LOG --csv OUT: one wall range per Ping360 profile of a log (issue 3), as CSV.
// Every device_data gets a row, in file order: a usable profile gives ok or no_return, a profile that
// cannot be one (number_of_samples disagreeing with its data, no samples) gives bad_profile with the
// reason and empty ranges. Damage in the log (checksums, truncated records) is reported on stderr with
// its offset and the run goes on. Options: defaults < --config < --method < --mapping.
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "cli_checks.h"
#include "commands.h"
#include "input_spool.h"
#include "output_target.h"
#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/config/config_file.h"
#include "pipescan/io/config/pipeline_config.h"
#include "pipescan/io/labels/csv_line.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::app {

std::vector<std::string> read_range_config(const std::string& path, core::RangeExtractorOptions& options);

namespace {

std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

std::string fixed(const std::optional<double>& v, int decimals) {
  return v ? fixed(*v, decimals) : std::string();
}

}  // namespace

// Defaults, then the config's [ranges] sections; errors as "file:line: section.key ..." lines.
std::vector<std::string> read_range_config(const std::string& path, core::RangeExtractorOptions& options) {
  if (path.empty()) return {};
  auto file = io::ConfigFile::load(path);
  if (!file) return {io::to_string(file.error())};
  return io::read_pipeline_options(*file, options);
}

Command add_ranges_command(CLI::App& app) {
  struct Args {
    std::string log, config, method, mapping, csv;
    double speed_of_sound_m_s = io::ping::kDefaultSpeedOfSound_m_s;
    SpoolLimits spool;
  };
  auto args = std::make_shared<Args>();
  const core::RangeExtractorOptions defaults;
  CLI::App* cli = app.add_subcommand(
      "ranges",
      "Extract the wall range of every Ping360 profile of a Ping Viewer log into a CSV: ping_index, time_s,\n"
      "angle_grad, range_raw_m (this ping's detection), range_m (after the range filter, when enabled),\n"
      "bin, confidence, detector, status (ok, no_return, bad_profile: reason). A ping without a range has\n"
      "empty range fields; no ping is left out. With no options: detector '" +
          std::string(core::to_string(defaults.detector)) + "', mapping '" +
          std::string(core::to_string(defaults.mapping)) +
          "' (the most accurate on the simulated cases, docs/range-extraction.md); --method paper is the\n"
          "published pipeline exactly (published mapping, Kalman filter). Exit status 0, 1 when the log cannot\n"
          "be read or holds no usable profile, 2 for a usage error (an option or the config).");
  cli->add_option("log", args->log, "Ping Viewer .bin log of a Ping360")->required()->check(log_input());
  cli->add_option("--config", args->config, "TOML config with [ranges] sections (docs/formats.md)")
      ->check(CLI::ExistingFile);
  cli->add_option("--method", args->method,
                  "Detector: first_return, paper, cwt, threshold or strongest (default: the config's, else " +
                      std::string(core::to_string(defaults.detector)) + ")");
  cli->add_option(
      "--mapping", args->mapping,
      "Edge-peak bin mapping of paper and cwt: published or edge_centre (default: published with\n"
      "--method paper, else the config's, else " +
          std::string(core::to_string(defaults.mapping)) + ")");
  cli->add_option("--speed-of-sound", args->speed_of_sound_m_s, "Speed of sound (m/s); it is not in the log")
      ->capture_default_str()
      ->check(finite_in(io::ping::kMinSpeedOfSound_m_s, io::ping::kMaxSpeedOfSound_m_s));
  cli->add_option("--csv", args->csv, "CSV file to write, - for stdout")->required();

  add_spool_options(*cli, args->spool);
  auto run = [args]() {
    InputSpool spool(args->spool);
    if (!spool.take_in_place(args->log, "pipescan ranges: ")) return 1;
    core::RangeExtractorOptions options;
    const auto errors = read_range_config(args->config, options);
    for (const auto& e : errors) std::cerr << "pipescan ranges: " << e << "\n";
    if (!errors.empty()) return 2;  // a config error is a usage error, as in every command
    if (!args->method.empty()) {
      const auto d = core::parse_detector(args->method);
      if (!d) {
        std::cerr << "pipescan ranges: --method " << args->method
                  << ": not one of first_return, paper, cwt, threshold, strongest\n";
        return 2;
      }
      if (*d == core::Detector::Paper) {
        // The published pipeline: the paper's mapping and Kalman filter; stage parameters from the config.
        options.mapping = core::BinMapping::Published;
        options.filter_enabled = true;
      }
      options.detector = *d;
    }
    if (!args->mapping.empty()) {
      const auto m = core::parse_bin_mapping(args->mapping);
      if (!m) {
        std::cerr << "pipescan ranges: --mapping " << args->mapping
                  << ": not one of published, edge_centre\n";
        return 2;
      }
      options.mapping = *m;
    }
    core::RangeExtractor extractor(options);  // options are validated by the config reader or are defaults

    auto reader = io::pingviewer::LogReader::open(args->log);
    if (!reader) {
      std::cerr << "pipescan ranges: " << io::to_string(reader.error()) << "\n";
      return 1;
    }
    auto target = OutputTarget::open(args->csv);
    if (!target) {
      std::cerr << "pipescan ranges: " << io::to_string(target.error()) << "\n";
      return 1;
    }
    std::ostream& out = target->stream();
    out << "ping_index,message_index,time_s,angle_grad,samples,range_raw_m,range_m,bin,confidence,detector,"
           "mapping,status\n";
    const std::string detector(core::to_string(options.detector));
    // The mapping only applies to the edge-response detectors.
    const bool mapped = options.detector == core::Detector::Paper || options.detector == core::Detector::Cwt;
    const std::string mapping = mapped ? std::string(core::to_string(options.mapping)) : std::string();
    // well_formed: data matching its sample count (each gets a ping_index); bad: a fault the
    // extractor found (no range scale, all zeros); usable = well_formed - bad.
    std::size_t well_formed = 0, bad = 0, messages = 0, ok = 0, problems = 0;
    auto row = [&](std::optional<std::size_t> ping_index, double t_s, int angle, std::size_t samples,
                   const core::RangeEstimate* e, const std::string& status) {
      out << (ping_index ? std::to_string(*ping_index) : std::string()) << ',' << messages << ','
          << fixed(t_s, 3) << ',' << angle << ',' << samples << ',';
      if (e) {
        out << fixed(e->detection.range_m, 6) << ',' << fixed(e->filtered_range_m, 6) << ','
            << fixed(e->detection.bin, 3) << ',' << fixed(e->detection.confidence, 4);
      } else {
        out << ",,,0.0000";
      }
      out << ',' << detector << ',' << mapping << ',' << io::csv_cell(status) << '\n';
    };
    auto handle = [&](const auto& m, double t_s) {
      const auto problem = io::ping::ping360_profile_problem(m.angle, m.number_of_samples, m.data.size());
      if (problem) {
        row(std::nullopt, t_s, m.angle, m.data.size(), nullptr, "bad_profile: " + *problem);
      } else {
        const core::RangeEstimate e =
            extractor.process(io::ping::to_sonar_profile(m, t_s, args->speed_of_sound_m_s));
        std::string status(core::to_string(e.detection.status));
        if (e.detection.status == core::RangeStatus::BadProfile) {
          status += ": " + std::string(core::to_string(e.detection.fault));
          ++bad;
        }
        ok += e.detection.ok();
        row(well_formed++, t_s, m.angle, m.data.size(), &e, status);
      }
      ++messages;
    };
    while (auto item = (*reader)->next()) {
      if (!*item) {
        std::cerr << "pipescan ranges: " << io::to_string(item->error()) << "\n";
        ++problems;
        continue;
      }
      const auto& msg = (*item)->message;
      if (const auto* m = std::get_if<io::ping::Ping360DeviceData>(&msg)) {
        handle(*m, (*item)->t_s);
      } else if (const auto* a = std::get_if<io::ping::Ping360AutoDeviceData>(&msg)) {
        handle(*a, (*item)->t_s);
      }
    }
    const std::size_t usable = well_formed - bad;
    std::cerr << "pipescan ranges: " << args->log << ": " << messages << " Ping360 profiles (" << usable
              << " usable, " << messages - usable << " bad), " << ok << " with a range, detector " << detector
              << (mapped ? ", mapping " + mapping : std::string()) << ", " << problems << " parse problems\n";
    if (messages == 0) {
      std::cerr << "pipescan ranges: " << args->log << ": no Ping360 profile in the log\n";
      return 1;
    }
    if (usable == 0) {  // the CSV is still written: its status column says why each failed
      std::cerr << "pipescan ranges: " << args->log << ": no usable Ping360 profile\n";
    }
    if (auto written = target->commit(); !written) {
      std::cerr << "pipescan ranges: " << io::to_string(written.error()) << "\n";
      return 1;
    }
    return usable == 0 ? 1 : 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app
