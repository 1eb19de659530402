#pragma once
// One inspection, end to end, in one streaming pass over its recordings: timeline (timeline_setup.h)
// -> wall range per Ping360 profile (core RangeExtractor) -> pipe centre (core CentreTracker) ->
// station (core StationSource) -> cross-sections (SectionBuilder, SectionFitter, BaseDiameterTracker)
// -> defects (DefectDetector). The same core calls the desktop app's playback and the live module make,
// ping by ping. Out: an InspectionResult for the file writers, figures and PDF. Bad input (damaged
// logs, gaps, missing telemetry) is reported in the result's warnings and the run goes on.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include "pipescan/core/centre/centre_tracker.h"
#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/core/inspect/station_source.h"
#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/config/config_file.h"
#include "pipescan/io/io_error.h"
#include "pipescan/reports/inspection_result.h"
#include "pipescan/reports/timeline_setup.h"

namespace pipescan::reports {

// Where the stations come from (core/inspect/station_source.h).
struct StationSpec {
  core::StationSourceKind kind = core::StationSourceKind::ConstantSpeed;
  double speed_m_s = 0.25;  // constant_speed (the paper's traversals: ~0.1-0.3 m/s)
  double length_m = 0.0;    // known_length, between entry and exit times (timeline s)
  double entry_time_s = 0.0, exit_time_s = 0.0;
  std::filesystem::path table;  // odometer CSV (t_s|time_s, distance_m) or truth (time_s, y_m)
};

struct InspectionOptions {
  double radius_m = 0.23;  // nominal pipe radius (the session's diameter / 2 if it has one)
  core::RangeExtractorOptions ranges;
  core::CentreTrackerOptions tracker;    // its estimator is set from radius_m and `estimator`, then
                                         // config's [track.estimator] / [track.circle_fit] on top
  std::string estimator = "ours";        // "ours" or "paper"
  std::optional<io::ConfigFile> config;  // the --config file, if any (its [ranges...] are in `ranges`)
  core::SectionBuilderOptions sections;
  core::SectionFitOptions fit;
  core::BaseDiameterOptions base;
  core::DefectDetectorOptions defects;
  StationSpec station;
  TimelineInputs timeline;          // logs, telemetry and offsets (filled from the session)
  std::size_t max_sweeps_kept = 6;  // raw sweeps kept for polar images (spread along the pipe)
  // A warning when at least this fraction of the Ping360 pings have their saturated ring-down
  // (>= ranges.first_return.ring_down_level) reach the pipe radius: the wall is hidden in it (a high
  // gain in a small pipe), and no detector's range there is the wall's. (0, 1].
  double hidden_wall_warning_fraction = 0.5;
  // The figures' raw data: the waterfall image (and the first pass over the Ping360 log that sizes
  // it) and the kept sweeps. `inspect`, which draws nothing, turns it off; result.waterfall and
  // result.sweeps are then empty.
  bool figure_data = true;
};

// Fills options.timeline from a session (its logs and telemetry), and the radius from its nominal
// diameter when the caller gave none.
void apply_session(const io::Session& session, InspectionOptions& options, bool radius_given);

// progress(fraction 0..1) is called now and then (by bytes read).
io::Result<InspectionResult> analyse_inspection(const io::Session& session, InspectionOptions options,
                                                const std::function<void(double)>& progress = {});

}  // namespace pipescan::reports
