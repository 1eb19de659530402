#include "inspection_cli.h"

#include <iostream>
#include <sstream>
#include <utility>

#include "cli_checks.h"
#include "pipescan/io/config/config_file.h"
#include "pipescan/io/config/inspect_options_file.h"
#include "pipescan/io/config/pipeline_config.h"

namespace pipescan::app {

namespace {
constexpr double kMaxMountingOffset_m = 5.0;  // a sensor on the vehicle, not beside it
}  // namespace

std::optional<Eigen::Vector3d> parse_xyz(const std::string& text) {
  Eigen::Vector3d v;
  char c1 = 0, c2 = 0;
  std::istringstream in(text);
  if (!(in >> v.x() >> c1 >> v.y() >> c2 >> v.z()) || c1 != ',' || c2 != ',' || !v.allFinite() ||
      v.cwiseAbs().maxCoeff() > kMaxMountingOffset_m)
    return std::nullopt;
  in >> std::ws;
  if (!in.eof()) return std::nullopt;
  return v;
}

void add_inspection_options(CLI::App& cli, InspectionArgs& a, bool stations) {
  cli.add_option("--radius", a.radius_m,
                 "Nominal pipe radius (m); default: the session's diameter / 2, else 0.23")
      ->check(finite_in(io::kMinPipeDiameter_m / 2, io::kMaxPipeDiameter_m / 2));
  cli.add_option("--estimator", a.estimator,
                 "Centre estimator: sweep_circle_fit (default, the most accurate; also 'ours') or\n"
                 "two_point_filter (the paper's two-point Kalman filter, needs a Ping1D; also 'paper')")
      ->check(CLI::IsMember(kEstimatorNames));
  cli.add_option("--ping360-zero", a.ping360_zero,
                 "Clock hour of Ping360 head angle 0 seen from behind (default 12)")
      ->check(finite_in(0.0, kHoursOnTheClock));
  cli.add_flag("--ping360-ccw", a.ping360_ccw, "Ping360 head angles grow counter-clockwise seen from behind");
  cli.add_option("--ping360-offset", a.ping360_offset, "Ping360 position X,Y,Z in the body frame (m)");
  cli.add_option("--ping1d-offset", a.ping1d_offset, "Ping1D position X,Y,Z in the body frame (m)");
  cli.add_option("--telemetry", a.telemetry, "MAVLink .tlog with depth and attitude")
      ->check(CLI::ExistingFile);
  cli.add_option("--ping1d", a.ping1d, "Ping1D Ping Viewer log")->check(CLI::ExistingFile);
  cli.add_option("--telemetry-offset", a.telemetry_offset_s, "Seconds added to the telemetry's Unix times")
      ->check(finite());
  cli.add_option("--start-time", a.start_time, "Unix time or UTC ISO 8601 time of the Ping360 log's start");
  cli.add_option("--ping1d-time-offset", a.ping1d_time_offset_s, "Seconds added to the Ping1D log's times")
      ->check(finite());
  cli.add_option("--speed-of-sound", a.speed_of_sound_m_s,
                 "Speed of sound in the water (m/s); default: the session's, else 1500")
      ->check(finite_in(io::ping::kMinSpeedOfSound_m_s, io::ping::kMaxSpeedOfSound_m_s));
  cli.add_option("--config", a.config,
                 "TOML config with [ranges...], [track...] and [inspect...] tables (docs/formats.md)")
      ->check(CLI::ExistingFile);
  if (!stations) return;
  cli.add_option("--station", a.station,
                 "Station source: constant_speed, known_length, odometer or truth (default: the session's\n"
                 "station table, as a live recording names it, else constant_speed)")
      ->check(CLI::IsMember({"constant_speed", "known_length", "odometer", "truth"}));
  cli.add_option("--speed", a.speed_m_s, "constant_speed: forward speed (m/s) from the first ping")
      ->capture_default_str()
      ->check(finite_in(pipeline::kMinTraverseSpeed_m_s, pipeline::kMaxTraverseSpeed_m_s));
  cli.add_option("--length", a.length_m, "known_length: pipe length (m) between --entry and --exit")
      ->check(finite_in(pipeline::kMinPipeLength_m, pipeline::kMaxPipeLength_m));
  cli.add_option("--entry", a.entry_s, "known_length: entry time (s on the Ping360 log's clock)")
      ->check(finite());
  cli.add_option("--exit", a.exit_s, "known_length: exit time (s)")->check(finite());
  cli.add_option("--station-table", a.station_table,
                 "odometer: CSV of t_s,distance_m; truth: the simulator's truth_pings.csv (time_s, y_m)")
      ->check(CLI::ExistingFile);
}

std::optional<pipeline::InspectionOptions> inspection_options(const InspectionArgs& a,
                                                              const std::string& command) {
  const std::string who = "pipescan " + command + ": ";
  pipeline::InspectionOptions o;
  if (a.radius_m) o.radius_m = *a.radius_m;
  o.given.radius_m = a.radius_m.has_value();
  o.estimator = core::parse_centre_method(a.estimator).value_or(core::CentreMethod::SweepCircleFit);
  if (!a.config.empty()) {
    auto file = io::ConfigFile::load(a.config);
    if (!file) {
      std::cerr << who << io::to_string(file.error()) << "\n";
      return std::nullopt;
    }
    // [track...]: the mounting, thresholds and interpolation here (the flags below override them);
    // the estimator tables again in the analysis, over the defaults it sets from the radius.
    auto errors = io::read_pipeline_options(*file, o.ranges, o.tracker, o.timeline.nav);
    // [inspect...]: the sections, their fit, the base diameter and the defect rules.
    for (auto& e : io::read_inspect_options(*file, {o.centre_smoothing, o.sections, o.fit, o.base, o.defects},
                                            2.0 * o.radius_m))
      errors.push_back(std::move(e));
    for (const auto& e : errors) std::cerr << who << e << "\n";
    if (!errors.empty()) return std::nullopt;
    o.config = *file;
  }
  auto& m = o.tracker.mounting;
  if (a.ping360_zero) m.ping360.zero_clock_hour = *a.ping360_zero;
  m.ping360.counter_clockwise = a.ping360_ccw;
  for (const auto& [text, x, y, z, name] :
       {std::tuple{a.ping360_offset, &m.ping360.x_m, &m.ping360.y_m, &m.ping360.z_m, "--ping360-offset"},
        std::tuple{a.ping1d_offset, &m.ping1d.x_m, &m.ping1d.y_m, &m.ping1d.z_m, "--ping1d-offset"}}) {
    if (text.empty()) continue;
    const auto p = parse_xyz(text);
    if (!p) {
      std::cerr << who << name << " " << text << ": expected X,Y,Z in metres, each within +-"
                << kMaxMountingOffset_m << " m\n";
      return std::nullopt;
    }
    *x = p->x(), *y = p->y(), *z = p->z();
  }
  if (!a.telemetry.empty()) o.timeline.telemetry = a.telemetry;
  if (!a.ping1d.empty()) o.timeline.ping1d = a.ping1d;
  o.timeline.telemetry_offset_s = a.telemetry_offset_s;
  o.timeline.ping1d_time_offset_s = a.ping1d_time_offset_s;
  if (a.speed_of_sound_m_s) o.timeline.speed_of_sound_m_s = *a.speed_of_sound_m_s;
  o.given.speed_of_sound_m_s = a.speed_of_sound_m_s.has_value();
  if (!a.start_time.empty()) {
    o.timeline.start_time_unix_s = pipeline::parse_start_time(a.start_time);
    if (!o.timeline.start_time_unix_s) {
      std::cerr << who << "--start-time " << a.start_time
                << ": expected Unix seconds or an ISO 8601 UTC time\n";
      return std::nullopt;
    }
  }
  o.given.station = !a.station.empty();
  core::parse(a.station.empty() ? std::string("constant_speed") : a.station, o.station.kind);
  o.station.speed_m_s = a.speed_m_s;
  if (o.station.kind == core::StationSourceKind::KnownLength) {
    if (!a.length_m || !a.entry_s || !a.exit_s) {
      std::cerr << who << "--station known_length needs --length, --entry and --exit\n";
      return std::nullopt;
    }
    if (!(*a.exit_s > *a.entry_s)) {
      std::cerr << who << "--exit " << *a.exit_s << " must come after --entry " << *a.entry_s << "\n";
      return std::nullopt;
    }
    o.station.length_m = *a.length_m;
    o.station.entry_time_s = *a.entry_s;
    o.station.exit_time_s = *a.exit_s;
  }
  if (o.station.kind == core::StationSourceKind::Odometer ||
      o.station.kind == core::StationSourceKind::Truth) {
    if (a.station_table.empty()) {
      std::cerr << who << "--station " << a.station << " needs --station-table FILE\n";
      return std::nullopt;
    }
    o.station.table = a.station_table;
  }
  auto errors = core::validate(o.tracker);
  for (auto& e : io::timeline::validate(o.timeline.nav)) errors.push_back(std::move(e));
  for (const auto& e : errors) std::cerr << who << e << "\n";
  if (!errors.empty()) return std::nullopt;
  return o;
}

}  // namespace pipescan::app
