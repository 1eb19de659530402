#pragma once
// Reads the centre tracker's options from the project config (TOML), keys = field names:
// [track] (CentreTrackerOptions: gap_s, ping1d_max_age_s, ping1d_min_confidence_pct,
// radius_tolerance_fraction, stale_after_s; NavInterpolatorOptions: max_interpolation_gap_s,
// hold_limit_s), [track.ping360] and [track.ping1d] (mounting: x_m, y_m, z_m; the Ping360's
// zero_clock_hour and counter_clockwise), [track.estimator] (fuse_two_point_with_fit, process_noise,
// fit_every_updates, point_update_sd_m, point_update_gate_nis, point_update_window_radius_fraction)
// and [track.circle_fit] (window_points, max_age_s, estimate_drift, drift_prior_sd_m_s,
// vertical_drift_prior_sd_m_s, warm_start_inlier_fraction, warm_start_consensus_iterations,
// inlier_threshold_m). Absent keys keep the values passed in.
// Returns every problem ("file:line: section.key ...", wrong types, unknown keys). Not thread-safe.
#include <string>
#include <vector>

#include "pipescan/core/centre/centre_tracker.h"
#include "pipescan/io/config/config_file.h"
#include "pipescan/io/timeline/nav_interpolator.h"

namespace pipescan::io {

// Every [track...] table; the caller validates the result (after its command-line overrides).
std::vector<std::string> read_track_options(const ConfigFile& file, core::CentreTrackerOptions& tracker,
                                            timeline::NavInterpolatorOptions& nav);

// [track.estimator] and [track.circle_fit] only, then core::validate() of the estimator: for a caller
// that sets the estimator's defaults after the rest (the inspection analysis, once the pipe radius and
// the telemetry are known).
std::vector<std::string> read_track_estimator_options(const ConfigFile& file,
                                                      core::CentreEstimatorOptions& estimator);

}  // namespace pipescan::io
