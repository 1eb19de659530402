#include "pipescan/io/config/track_options_file.h"

#include <algorithm>
#include <utility>

namespace pipescan::io {
namespace {

// The two estimator tables, without validation (the callers validate what they filled).
void read_estimator_tables(const ConfigFile& file, core::CentreEstimatorOptions& e,
                           std::vector<std::string>& errors) {
  auto fit = file.section("track.circle_fit");
  int window = static_cast<int>(e.circle_fit.window_points);
  fit.read("window_points", window);
  e.circle_fit.window_points = static_cast<std::size_t>(std::max(window, 0));
  double max_age = e.circle_fit.max_age_s.value_or(0.0);
  fit.read("max_age_s", max_age);
  if (max_age > 0.0) e.circle_fit.max_age_s = max_age;
  fit.read("estimate_drift", e.circle_fit.estimate_drift);
  fit.read("drift_prior_sd_m_s", e.circle_fit.drift_prior_sd_m_s);
  fit.read("vertical_drift_prior_sd_m_s", e.circle_fit.vertical_drift_prior_sd_m_s);
  fit.read("warm_start_inlier_fraction", e.circle_fit.warm_start_inlier_fraction);
  fit.read("warm_start_consensus_iterations", e.circle_fit.warm_start_consensus_iterations);
  fit.read("inlier_threshold_m", e.circle_fit.inlier_threshold_m);
  fit.append_errors_to(errors);
  auto est = file.section("track.estimator");
  est.read("fuse_two_point_with_fit", e.fuse_two_point_with_fit);
  est.read("process_noise", e.filter.process_noise);
  est.read("fit_every_updates", e.fit_every_updates);
  est.read("point_update_sd_m", e.point_update_sd_m);
  est.read("point_update_gate_nis", e.point_update_gate_nis);
  est.read("point_update_window_radius_fraction", e.point_update_window_radius_fraction);
  est.append_errors_to(errors);
}

}  // namespace

std::vector<std::string> read_track_options(const ConfigFile& file, core::CentreTrackerOptions& t,
                                            timeline::NavInterpolatorOptions& nav) {
  std::vector<std::string> errors;
  auto track = file.section("track");
  track.read("gap_s", t.gap_s);
  track.read("ping1d_max_age_s", t.ping1d_max_age_s);
  track.read("ping1d_min_confidence_pct", t.ping1d_min_confidence_pct);
  track.read("radius_tolerance_fraction", t.radius_tolerance_fraction);
  track.read("stale_after_s", t.stale_after_s);
  track.read("episode_min_s", t.episode_min_s);
  track.read("max_interpolation_gap_s", nav.max_interpolation_gap_s);
  track.read("hold_limit_s", nav.hold_limit_s);
  track.append_errors_to(errors);
  auto p360 = file.section("track.ping360");
  p360.read("x_m", t.mounting.ping360.x_m);
  p360.read("y_m", t.mounting.ping360.y_m);
  p360.read("z_m", t.mounting.ping360.z_m);
  p360.read("zero_clock_hour", t.mounting.ping360.zero_clock_hour);
  p360.read("counter_clockwise", t.mounting.ping360.counter_clockwise);
  p360.append_errors_to(errors);
  auto p1d = file.section("track.ping1d");
  p1d.read("x_m", t.mounting.ping1d.x_m);
  p1d.read("y_m", t.mounting.ping1d.y_m);
  p1d.read("z_m", t.mounting.ping1d.z_m);
  p1d.append_errors_to(errors);
  read_estimator_tables(file, t.estimator, errors);
  return errors;
}

std::vector<std::string> read_track_estimator_options(const ConfigFile& file,
                                                      core::CentreEstimatorOptions& e) {
  std::vector<std::string> errors;
  read_estimator_tables(file, e, errors);
  if (errors.empty()) {
    for (auto& m : core::validate(e)) errors.push_back(file.file().string() + ": " + std::move(m));
  }
  return errors;
}

}  // namespace pipescan::io
