#pragma once
// Every option of one inspection run, and their assembly in one place: the session's values, the
// estimator's tuned defaults for the radius, the config's tables on top, and the stages' nominal
// diameter. Front ends fill InspectionOptions from their arguments; resolve() makes the options
// each core stage is built with. Bad options are errors naming the option or config key.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/centre/centre_tracker.h"
#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/centre_smoother.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/core/inspect/station_source.h"
#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/config/config_file.h"
#include "pipescan/io/io_error.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/pipeline/timeline_setup.h"

namespace pipescan::pipeline {

// Bounds of a traversal a front end accepts: a crawl of 1 mm/s to a BlueROV2's top speed with margin,
// and the longest pipe one dive reaches.
inline constexpr double kMinTraverseSpeed_m_s = 1e-3, kMaxTraverseSpeed_m_s = 5.0;
inline constexpr double kMinPipeLength_m = 0.1, kMaxPipeLength_m = 1e5;

// Where the stations come from (core/inspect/station_source.h).
struct StationSpec {
  core::StationSourceKind kind = core::StationSourceKind::ConstantSpeed;
  double speed_m_s = 0.25;  // constant_speed (the paper's traversals: ~0.1-0.3 m/s)
  double length_m = 0.0;    // known_length, between entry and exit times (timeline s)
  double entry_time_s = 0.0, exit_time_s = 0.0;
  std::filesystem::path table;  // odometer CSV (t_s|time_s, distance_m) or truth (time_s, y_m)
  std::string note;             // what the table is, for the station source's description
};

// Which range the centre tracker and the sections take from the extractor.
enum class TrackRange { Filtered, Raw };

// Values a person gave for this run (the command line): a session's own values do not replace them.
// The order: defaults < session.toml < config < command line.
struct GivenValues {
  bool radius_m = false;
  bool speed_of_sound_m_s = false;
  bool station = false;  // --station: a session's own station table does not replace it
};

struct InspectionOptions {
  double radius_m = 0.23;  // nominal pipe radius (the session's diameter / 2 if it has one)
  GivenValues given;
  core::RangeExtractorOptions ranges;
  core::CentreTrackerOptions tracker;  // its estimator is made by resolve() from radius_m and `estimator`
  core::CentreMethod estimator = core::CentreMethod::SweepCircleFit;
  std::optional<io::ConfigFile> config;  // the --config file, if any (its [ranges...] are in `ranges`)
  TrackRange track_range = TrackRange::Filtered;
  // Ranges and the centre only (`track`): no stations, sections or defects.
  bool track_only = false;
  core::CentreSmootherOptions centre_smoothing;  // the sections' centre; lag 0: the causal track
  core::SectionBuilderOptions sections;
  core::SectionFitOptions fit;
  core::BaseDiameterOptions base;
  core::DefectDetectorOptions defects;
  StationSpec station;
  TimelineInputs timeline;  // logs, telemetry and offsets (filled from the session)
  // A warning when at least this fraction of the Ping360 pings have their saturated ring-down
  // (>= ranges.first_return.ring_down_level) reach the pipe radius: the wall is hidden in it (a high
  // gain in a small pipe), and no detector's range there is the wall's. (0, 1].
  double hidden_wall_warning_fraction = 0.5;
};

// Fills options.timeline from a session (its logs and telemetry), and the radius and the speed of
// sound from its values where options.given says the caller gave none.
void apply_session(const io::Session& session, InspectionOptions& options);

// The options the stages are built with.
struct ResolvedOptions {
  core::RangeExtractorOptions ranges;
  core::CentreTrackerOptions tracker;
  core::CentreSmootherOptions centre_smoothing;
  core::SectionBuilderOptions sections;
  core::SectionFitOptions fit;
  core::BaseDiameterOptions base;
  core::DefectDetectorOptions defects;
};

// What the telemetry says before the run: whether there is depth, and the vehicle's wander period
// from it (core/nav/wander_period.h), when it could be measured.
struct TelemetryFacts {
  TelemetryFacts(bool depth = false, std::optional<double> period_s = std::nullopt)  // NOLINT: from a bool
      : depth_known(depth), wander_period_s(period_s) {}
  bool depth_known;
  std::optional<double> wander_period_s;
};

// The estimator's tuned options for the radius; with depth in the pose (telemetry) only the pipe's own
// slope is left as vertical drift, and the offline centre's wander period is the depth's (unless
// wander_period_from_depth is off). Then the config's [track.estimator] tables on top, and the
// nominal diameter into the fit and the base.
io::Result<ResolvedOptions> resolve(const InspectionOptions& options, const TelemetryFacts& telemetry);

}  // namespace pipescan::pipeline
