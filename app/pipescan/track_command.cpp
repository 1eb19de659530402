// pipescan track LOG... --radius R: the pipe centre over time from Ping Viewer logs and telemetry (issue 4).
// Every Ping360 profile gives one CSV row: the centre in the body frame (e_x starboard, e_z up: the offset
// the controller drives to zero), its variances, the controller weights, the estimator, and health flags.
// The logs are put on one clock first (io/timeline): the first Ping360 log's is the reference; Ping1D
// logs by --ping1d-time-offset or their file names; telemetry by --telemetry-offset / --start-time or
// automatically (docs/telemetry.md, "Aligning telemetry with sonar logs"). Warnings go to stderr with the
// time.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "inspection_cli.h"
#include "pipescan/core/centre/centre_tracker.h"
#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/config/config_file.h"
#include "pipescan/io/config/pipeline_config.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/io/timeline/clock_alignment.h"
#include "pipescan/io/timeline/timeline.h"
#include "pipescan/reports/timeline_setup.h"

namespace pipescan::app {
namespace {

constexpr const char* kName = "pipescan track: ";

std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

}  // namespace

Command add_track_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> logs;
    double radius_m = 0.0;
    std::string telemetry, ping1d, estimator = "ours", config, csv = "-";
    std::optional<double> ping360_zero;
    bool ping360_ccw = false;
    std::string ping1d_offset, ping360_offset;
    std::optional<double> telemetry_offset_s, ping1d_time_offset_s;
    std::string start_time;
    std::string range = "filtered";
    double speed_of_sound_m_s = io::ping::kDefaultSpeedOfSound_m_s;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cli = app.add_subcommand(
      "track",
      "Track the pipe centre over time from Ping Viewer logs (Ping360, optionally Ping1D) and a MAVLink "
      ".tlog\n"
      "(depth, attitude), and write a CSV row per Ping360 ping: time_s (the first Ping360 log's clock),\n"
      "e_x_m, e_z_m (the pipe centre in the body frame: x starboard, z up), var_x, var_z (m^2), w_x, w_z\n"
      "(controller weights), estimator, flags (health: gap, no_telemetry, ping1d_zero_confidence,\n"
      "radius_contradicted, predicted, ...), source, depth_m, roll_rad. With no options: the most accurate\n"
      "estimator ('ours': a drift-aware sweep circle fit, docs/centre-estimation.md, \"Tracking on logs\");\n"
      "--estimator paper is the paper's two-point filter (needs a Ping1D). Warnings go to stderr with "
      "times.\n"
      "Exit status 0, 1 when an input cannot be read or aligned, 2 for usage errors.");
  cli->add_option("log", args->logs,
                  "Ping Viewer .bin logs (Ping360; a Ping1D log is recognised by its header)")
      ->required()
      ->check(CLI::ExistingFile);
  cli->add_option("--radius", args->radius_m, "Pipe radius (m)")->required()->check(CLI::Range(0.01, 10.0));
  cli->add_option("--telemetry", args->telemetry, "MAVLink .tlog with depth and attitude")
      ->check(CLI::ExistingFile);
  cli->add_option("--ping1d", args->ping1d, "Ping Viewer .bin log of the downward Ping1D")
      ->check(CLI::ExistingFile);
  cli->add_option("--estimator", args->estimator, "ours (default, the most accurate) or paper")
      ->check(CLI::IsMember({"ours", "paper"}));
  cli->add_option("--ping360-zero", args->ping360_zero,
                  "Clock hour (seen from behind) that Ping360 head angle 0 points at (default 12: up)")
      ->check(CLI::Range(0.0, 12.0));
  cli->add_flag("--ping360-ccw", args->ping360_ccw,
                "Ping360 head angles grow counter-clockwise seen from behind");
  cli->add_option(
      "--ping360-offset", args->ping360_offset,
      "Ping360 head position X,Y,Z in the body frame (m; x starboard, y forward, z up; default 0,0,0)");
  cli->add_option(
      "--ping1d-offset", args->ping1d_offset,
      "Ping1D position X,Y,Z in the body frame (m; default 0,0,0: straight down from the origin)");
  cli->add_option("--telemetry-offset", args->telemetry_offset_s,
                  "Seconds added to the telemetry's Unix times to put them on the Ping360 log's clock");
  cli->add_option("--start-time", args->start_time,
                  "Unix time (s) or UTC ISO 8601 time of the Ping360 log's start (sets --telemetry-offset)");
  cli->add_option("--ping1d-time-offset", args->ping1d_time_offset_s,
                  "Seconds added to the Ping1D log's times (default: from the file names, else 0)");
  cli->add_option("--speed-of-sound", args->speed_of_sound_m_s, "Speed of sound in the water (m/s)")
      ->capture_default_str()
      ->check(CLI::Range(1000.0, 2000.0));
  cli->add_option("--range", args->range, "Ping360 range used: filtered (the range filter's, default) or raw")
      ->check(CLI::IsMember({"filtered", "raw"}));
  cli->add_option("--config", args->config,
                  "TOML config: [ranges...] and [track...] sections (docs/formats.md)")
      ->check(CLI::ExistingFile);
  cli->add_option("--csv", args->csv, "CSV file to write, - for stdout (default)");

  auto run = [args]() {
    const double r = args->radius_m;
    core::CentreTrackerOptions tracker_options;
    tracker_options.estimator =
        args->estimator == "paper" ? core::paper_estimator_options(r) : core::ours_tracking_options(r);
    // Depth in the pose leaves only the pipe's own slope as vertical drift.
    if (!args->telemetry.empty()) tracker_options.estimator.circle_fit.vertical_drift_prior_sd_m_s = 0.01;
    io::timeline::TimelineOptions timeline_options;
    timeline_options.speed_of_sound_m_s = args->speed_of_sound_m_s;
    core::RangeExtractorOptions range_options;
    if (!args->config.empty()) {
      auto file = io::ConfigFile::load(args->config);
      if (!file) {
        std::cerr << kName << io::to_string(file.error()) << "\n";
        return 1;
      }
      const auto errors =
          io::read_pipeline_options(*file, range_options, tracker_options, timeline_options.nav);
      for (const auto& e : errors) std::cerr << kName << e << "\n";
      if (!errors.empty()) return 1;
    }
    if (args->ping360_zero) tracker_options.mounting.ping360.zero_clock_hour = *args->ping360_zero;
    if (args->ping360_ccw) tracker_options.mounting.ping360.counter_clockwise = true;
    if (!args->ping360_offset.empty() || !args->ping1d_offset.empty()) {
      const auto p360 = args->ping360_offset.empty()
                            ? std::optional<Eigen::Vector3d>(Eigen::Vector3d(
                                  tracker_options.mounting.ping360.x_m, tracker_options.mounting.ping360.y_m,
                                  tracker_options.mounting.ping360.z_m))
                            : parse_xyz(args->ping360_offset);
      const auto p1d = args->ping1d_offset.empty()
                           ? std::optional<Eigen::Vector3d>(Eigen::Vector3d(
                                 tracker_options.mounting.ping1d.x_m, tracker_options.mounting.ping1d.y_m,
                                 tracker_options.mounting.ping1d.z_m))
                           : parse_xyz(args->ping1d_offset);
      if (!p360 || !p1d) {
        std::cerr << kName
                  << (p360 ? "--ping1d-offset " + args->ping1d_offset
                           : "--ping360-offset " + args->ping360_offset)
                  << ": expected X,Y,Z in metres\n";
        return 2;
      }
      auto& m360 = tracker_options.mounting.ping360;
      auto& m1d = tracker_options.mounting.ping1d;
      m360.x_m = p360->x(), m360.y_m = p360->y(), m360.z_m = p360->z();
      m1d.x_m = p1d->x(), m1d.y_m = p1d->y(), m1d.z_m = p1d->z();
    }
    if (const auto errors = core::validate(tracker_options); !errors.empty()) {
      for (const auto& e : errors) std::cerr << kName << e << "\n";
      return 2;
    }

    reports::TimelineInputs inputs;
    inputs.logs.assign(args->logs.begin(), args->logs.end());
    if (!args->ping1d.empty()) inputs.ping1d = args->ping1d;
    if (!args->telemetry.empty()) inputs.telemetry = args->telemetry;
    inputs.telemetry_offset_s = args->telemetry_offset_s;
    inputs.ping1d_time_offset_s = args->ping1d_time_offset_s;
    inputs.speed_of_sound_m_s = args->speed_of_sound_m_s;
    inputs.telemetry_units = timeline_options.telemetry_units;
    if (!args->start_time.empty()) {
      inputs.start_time_unix_s = reports::parse_start_time(args->start_time);
      if (!inputs.start_time_unix_s) {
        std::cerr << kName << "--start-time " << args->start_time
                  << ": expected Unix seconds or an ISO 8601 UTC time\n";
        return 2;
      }
    }
    auto setup = reports::set_up_timeline(inputs);
    if (!setup) {
      std::cerr << kName << io::to_string(setup.error()) << "\n";
      return 1;
    }
    for (const auto& note : setup->notes) std::cerr << kName << note << "\n";
    if (setup->sonar.size() == setup->ping360_logs && args->estimator == "paper")
      std::cerr << kName << "warning: the paper's estimator needs a Ping1D; without one it gives no centre\n";
    const auto& sonar = setup->sonar;
    const auto& telemetry = setup->telemetry;

    auto timeline = io::timeline::Timeline::open(sonar, telemetry, timeline_options);
    if (!timeline) {
      std::cerr << kName << io::to_string(timeline.error()) << "\n";
      return 1;
    }
    core::RangeExtractor extractor(range_options);
    core::CentreTracker tracker(tracker_options);

    std::ofstream file;
    if (args->csv != "-") {
      file.open(args->csv);
      if (!file) {
        std::cerr << kName << "cannot write " << args->csv << "\n";
        return 1;
      }
    }
    std::ostream& out = args->csv == "-" ? std::cout : file;
    out << "time_s,e_x_m,e_z_m,var_x,var_z,w_x,w_z,estimator,flags,source,depth_m,roll_rad,range_m\n";
    const std::string estimator(core::to_string(tracker_options.estimator.method));
    std::size_t rows = 0, flagged = 0, problems = 0, warnings = 0;
    const bool raw_range = args->range == "raw";
    while (auto item = (*timeline)->next()) {
      if (!*item) {
        std::cerr << kName << io::to_string(item->error()) << "\n";
        ++problems;
        continue;
      }
      const io::timeline::TimelineEvent& e = **item;
      if (e.kind == io::timeline::EventKind::Ping1d) {
        tracker.add_ping1d(e.t_s, e.ping1d->distance_m, e.ping1d->confidence_pct);
        continue;
      }
      const core::RangeEstimate range = extractor.process(e.profile);
      const std::optional<double> range_m = raw_range ? range.detection.range_m : range.filtered_range_m;
      core::TrackNav nav;
      nav.depth_m = e.nav.depth_m;
      if (e.nav.attitude) nav.roll_rad = e.nav.attitude->roll_rad;
      nav.held = e.nav.depth_status == io::timeline::SampleStatus::Held ||
                 e.nav.attitude_status == io::timeline::SampleStatus::Held;
      const core::TrackRow row = tracker.add_ping360(e.t_s, e.profile.angle_rad, range_m, nav);
      for (const auto& w : row.warnings) {
        std::cerr << kName << w << "\n";
        ++warnings;
      }
      const core::CentreEstimate& est = row.output.estimate;
      out << fixed(e.t_s, 3) << ',';
      if (est.initialised) {
        out << fixed(est.centre_body_m.x(), 5) << ',' << fixed(est.centre_body_m.y(), 5) << ','
            << fixed(est.covariance_m2(0, 0), 8) << ',' << fixed(est.covariance_m2(1, 1), 8) << ',';
      } else {
        out << ",,,,";
      }
      out << fixed(row.weights.x(), 4) << ',' << fixed(row.weights.y(), 4) << ',' << estimator << ','
          << core::to_string(row.flags) << ',' << core::to_string(row.output.source) << ','
          << (nav.depth_m ? fixed(*nav.depth_m, 4) : std::string()) << ','
          << (nav.roll_rad ? fixed(*nav.roll_rad, 5) : std::string()) << ','
          << (range_m ? fixed(*range_m, 4) : std::string()) << '\n';
      ++rows;
      flagged += row.flags != 0;
    }
    out.flush();
    for (const auto& line : tracker.short_episodes()) {
      std::cerr << kName << line << "\n";
      ++warnings;
    }
    const auto& st = (*timeline)->stats();
    std::cerr << kName << rows << " rows (" << flagged << " flagged), " << st.ping1d << " Ping1D readings, "
              << st.telemetry_samples << " telemetry samples, estimator " << estimator << ", " << warnings
              << " warnings, " << problems << " read problems\n";
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app
