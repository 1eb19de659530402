#pragma once
// One inspection, one timeline event at a time: wall range (core RangeExtractor) -> pipe centre
// (CentreTracker) -> station -> cross-sections (SectionBuilder, SectionFitter, BaseDiameterTracker)
// -> defects (DefectDetector), the sections about the offline centre (CentreSmoother). Every front
// end (track, inspect, report, the desktop app, the live loop) drives this object; snapshot() and restore()
// let a viewer seek. Reads no file after create() and no clock; allocation-free per ping but for a section's
// fit and warnings. Not thread-safe.
#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <span>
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
#include "pipescan/io/io_error.h"
#include "pipescan/io/timeline/timeline.h"
#include "pipescan/pipeline/inspection_options.h"

namespace pipescan::pipeline {

// A cross-section that closed: its fit against the base and the rules' verdict.
struct SectionOutput {
  core::SectionFit fit;
  core::SectionVerdict verdict;
};

// What one Ping360 ping gives: every front end shows these.
struct PingOutput {
  double t_s = 0.0;
  const core::SonarProfile* profile = nullptr;  // the event's (borrowed until the next event)
  core::RangeEstimate range;                    // the detection and the filtered range
  std::optional<double> track_range_m;          // the range the tracker and the sections took
  core::TrackNav nav;
  core::TrackRow track;  // centre with covariance, weights, flags, warnings
  double beam_clock_rad = 0.0;
  std::optional<Eigen::Vector2d> wall_body_m;  // the wall point in the body section (mounting.h)
  std::optional<Eigen::Vector2d> wall_pipe_m;  // about the centre, rolled level (core::body_to_level)
  bool wall_hidden = false;                    // the ring-down reaches the pipe radius
  core::Station station;                       // not with track_only
  std::vector<SectionOutput> sections;       // the sections that closed at this ping (most often none or one)
  std::vector<core::Defect> closed_defects;  // the defects that closed with them
};

// Everything the pipeline remembers: restore() it and replay the events after it to seek.
// Ping360 pings that had each navigation source: what the estimate could use.
struct NavSourceCounts {
  std::size_t depth = 0, attitude = 0, imu = 0;
};

struct PipelineSnapshot {
  core::RangeExtractorState ranges;
  core::CentreTrackerState tracker;
  core::CentreSmootherState centres;
  core::SectionBuilderState sections;
  core::BaseDiameterState base;
  core::DefectDetectorState defects;
  std::optional<double> first_ping_t_s;
  std::size_t ping360 = 0, pings_wall_hidden = 0, sections_closed = 0;
  NavSourceCounts nav_sources;
};

// What finish() adds after the last event.
struct PipelineTotals {
  std::vector<SectionOutput> sections;       // those the last pings closed (the centre's look-ahead)
  std::vector<core::Defect> closed_defects;  // with them, and the defects still open at the end
  std::vector<std::string> warnings;         // the hidden-wall warning, the tracker's short episodes
  core::SectionBase base;                    // the final base diameter
  std::size_t ping360 = 0, pings_wall_hidden = 0, sections_closed = 0;  // sections in all
  NavSourceCounts nav_sources;
};

class InspectionPipeline {
 public:
  // Resolves the options (inspection_options.h) and reads the station table, if any.
  static io::Result<InspectionPipeline> create(const InspectionOptions& options,
                                               const TelemetryFacts& telemetry);

  // A Ping1D reading: nullptr. A Ping360 ping: its output, valid until the next call.
  PingOutput* add(const io::timeline::TimelineEvent& event);
  PipelineTotals finish();

  PipelineSnapshot snapshot() const;
  void restore(const PipelineSnapshot& snapshot);

  const ResolvedOptions& options() const { return resolved_; }
  std::string station_description() const;  // "" before the first ping
  // The stations come from a constant speed, not from a measurement (false before the first ping).
  bool stations_assumed() const {
    return stations_ && stations_->kind() == core::StationSourceKind::ConstantSpeed;
  }

 private:
  InspectionPipeline(const InspectionOptions& options, ResolvedOptions resolved,
                     std::optional<core::StationSource> table_stations);
  void add_ping360(const io::timeline::TimelineEvent& event);
  void add_to_sections(const io::timeline::TimelineEvent& event);
  // The smoothed pings the centre smoother gave, into the builder; each section that closes is fitted.
  void build_sections(std::size_t ready, std::vector<SectionOutput>& sections,
                      std::vector<core::Defect>& defects);
  const core::StationSource& stations_at_first_ping(double t_s);
  std::string hidden_wall_warning() const;

  double radius_m_;
  double hidden_wall_warning_fraction_;
  TrackRange track_range_;
  bool track_only_;
  StationSpec station_spec_;
  ResolvedOptions resolved_;
  core::RangeExtractor extractor_;
  core::CentreTracker tracker_;
  core::CentreSmoother smoother_;
  core::SectionBuilder builder_;
  core::SectionFitter fitter_;
  core::BaseDiameterTracker base_;
  core::DefectDetector detector_;
  std::optional<core::StationSource> stations_;  // tables from create(), constant speed at the first ping
  std::optional<double> first_ping_t_s_;
  std::size_t ping360_ = 0, pings_wall_hidden_ = 0, sections_closed_ = 0;
  NavSourceCounts nav_sources_;
  PingOutput out_;
};

}  // namespace pipescan::pipeline
