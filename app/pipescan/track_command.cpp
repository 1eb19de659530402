// pipescan track LOG... --radius R: the pipe centre over time from Ping Viewer logs and telemetry.
// Every Ping360 profile gives one CSV row: the centre in the body frame (e_x starboard, e_z up: the offset
// the controller drives to zero), its variances, the controller weights, the estimator, and health flags.
// The pipeline's first half (pipeline/inspection_run.h) with the clocks joined as for `inspect`
// (docs/telemetry.md, "Aligning telemetry with sonar logs"). Warnings go to stderr with the time.
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_checks.h"
#include "commands.h"
#include "input_spool.h"
#include "inspection_cli.h"
#include "output_target.h"
#include "pipescan/pipeline/inspection_run.h"
#include "session_inputs.h"

namespace pipescan::app {
namespace {

constexpr const char* kName = "pipescan track: ";

std::string fixed(double v, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, v);
  return buffer;
}

// One CSV row per Ping360 ping; warnings and read problems to stderr.
class TrackCsv final : public pipeline::PipelineObserver {
 public:
  explicit TrackCsv(std::ostream& out) : out_(out) {}

  void on_start(const pipeline::TimelineSetup& setup, const pipeline::InspectionPipeline& p) override {
    for (const auto& note : setup.notes) std::cerr << kName << note << "\n";
    estimator_ = core::to_string(p.options().tracker.estimator.method);
    out_ << "time_s,e_x_m,e_z_m,var_x,var_z,w_x,w_z,estimator,flags,source,depth_m,roll_rad,range_m\n";
  }
  void on_problem(const io::IoError& problem) override {
    std::cerr << kName << io::to_string(problem) << "\n";
    ++problems_;
  }
  void on_ping(pipeline::PingOutput& ping, const pipeline::InspectionPipeline&) override {
    for (const auto& w : ping.track.warnings) {
      std::cerr << kName << w << "\n";
      ++warnings_;
    }
    const core::CentreEstimate& est = ping.track.output.estimate;
    out_ << fixed(ping.t_s, 3) << ',';
    if (est.initialised) {
      out_ << fixed(est.centre_body_m.x(), 5) << ',' << fixed(est.centre_body_m.y(), 5) << ','
           << fixed(est.covariance_m2(0, 0), 8) << ',' << fixed(est.covariance_m2(1, 1), 8) << ',';
    } else {
      out_ << ",,,,";
    }
    out_ << fixed(ping.track.weights.x(), 4) << ',' << fixed(ping.track.weights.y(), 4) << ',' << estimator_
         << ',' << core::to_string(ping.track.flags) << ',' << core::to_string(ping.track.output.source)
         << ',' << (ping.nav.depth_m ? fixed(*ping.nav.depth_m, 4) : std::string()) << ','
         << (ping.nav.roll_rad ? fixed(*ping.nav.roll_rad, 5) : std::string()) << ','
         << (ping.track_range_m ? fixed(*ping.track_range_m, 4) : std::string()) << '\n';
    ++rows_;
    flagged_ += ping.track.flags != 0;
  }
  void on_finish(pipeline::PipelineTotals& totals, const io::timeline::TimelineStats& stats) override {
    for (const auto& line : totals.warnings) {
      std::cerr << kName << line << "\n";
      ++warnings_;
    }
    std::cerr << kName << rows_ << " rows (" << flagged_ << " flagged), " << stats.ping1d
              << " Ping1D readings, " << stats.telemetry_samples << " telemetry samples, estimator "
              << estimator_ << ", " << warnings_ << " warnings, " << problems_ << " read problems\n";
  }

 private:
  std::ostream& out_;
  std::string_view estimator_;
  std::size_t rows_ = 0, flagged_ = 0, problems_ = 0, warnings_ = 0;
};

}  // namespace

Command add_track_command(CLI::App& app) {
  struct Args {
    std::vector<std::string> inputs;
    std::string csv = "-";
    std::string range = "filtered";
    InspectionArgs inspection;
    SpoolLimits spool;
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
      "estimator (sweep_circle_fit: a drift-aware sweep circle fit, docs/centre-estimation.md, \"Tracking "
      "on\n"
      "logs\"); --estimator two_point_filter is the paper's two-point filter (needs a Ping1D). Warnings go\n"
      "to stderr with times.\n"
      "Inputs: Ping Viewer logs and a .tlog, or one session folder (as inspect and report take).\n"
      "Exit status 0, 1 when an input cannot be read or aligned or the CSV cannot be written, 2 for usage "
      "errors.");
  cli->add_option("inputs", args->inputs,
                  "Ping Viewer .bin logs (Ping360; a Ping1D log is recognised by its header) and a .tlog, "
                  "or a session folder")
      ->required()
      ->check(log_input());
  add_inspection_options(*cli, args->inspection, false);
  cli->get_option("--radius")->description("Pipe radius (m); needed unless a session folder names the diameter");
  cli->add_option("--range", args->range, "Ping360 range used: filtered (the range filter's, default) or raw")
      ->check(CLI::IsMember({"filtered", "raw"}));
  cli->add_option("--csv", args->csv, "CSV file to write, - for stdout (default)");

  add_spool_options(*cli, args->spool);
  auto run = [args]() {
    const std::vector<std::string> names = args->inputs;  // as given, for messages
    InputSpool spool(args->spool);
    if (!spool.take_all(args->inputs, kName)) return 1;
    auto options = inspection_options(args->inspection, "track");
    if (!options) return 2;
    const auto session = session_of_inputs(args->inputs, names, kName);
    if (!session) return 1;
    if (!options->given.radius_m && !session->metadata.nominal_diameter_m) {
      std::cerr << kName << "--radius is needed: no session names the pipe's diameter\n";
      return 2;
    }
    pipeline::apply_session(*session, *options);
    options->track_only = true;
    options->track_range = args->range == "raw" ? pipeline::TrackRange::Raw : pipeline::TrackRange::Filtered;
    auto target = OutputTarget::open(args->csv);
    if (!target) {
      std::cerr << kName << io::to_string(target.error()) << "\n";
      return 1;
    }
    TrackCsv csv(target->stream());
    if (auto ok = pipeline::run_inspection(*options, csv); !ok) {
      std::cerr << kName << io::to_string(ok.error()) << "\n";
      return 1;
    }
    if (auto written = target->commit(); !written) {
      std::cerr << kName << io::to_string(written.error()) << "\n";
      return 1;
    }
    return 0;
  };
  return {cli, run};
}

}  // namespace pipescan::app
