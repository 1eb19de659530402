#pragma once
// The whole centre estimator per update, in the two variants sim2d compares. Paper: two-point centre ->
// sigma^2(theta) -> Kalman filter (random walk), weights from R (paper: "Geometric Centers...",
// "Adaptive Measurement Covariance...", "Uncertainty-Aware Control Scaling"). Ours: every wall point
// (Ping360 and, when present, Ping1D) into a motion-compensated sweep circle fit; the fit (else the
// two-point centre with its propagated covariance) into a filter that also takes the robot's own motion,
// and optionally each Ping360 point on its own into that filter; weights from the filter's posterior. Frames
// as in mounting.h. Allocation-free per update, not thread-safe.
#include <Eigen/Core>
#include <optional>
#include <string_view>

#include "pipescan/core/centre/beam_covariance.h"
#include "pipescan/core/centre/centre_filter.h"
#include "pipescan/core/centre/sweep_circle_fit.h"
#include "pipescan/core/centre/two_point_centre.h"

namespace pipescan::core {

// The paper's two-point Kalman filter (Ping360 + Ping1D point pairs) or the drift-aware sweep circle
// fit (docs/centre-estimation.md).
enum class CentreMethod { TwoPointFilter, SweepCircleFit };

std::string_view to_string(CentreMethod method);  // "two_point_filter", "sweep_circle_fit"
// Also takes the former names "paper" and "ours"; nullopt for anything else.
std::optional<CentreMethod> parse_centre_method(std::string_view text);

struct CentreEstimatorOptions {
  CentreMethod method = CentreMethod::TwoPointFilter;
  TwoPointCentreOptions two_point;
  BeamCovarianceOptions covariance;
  CentreFilterOptions filter;
  SweepCircleFitOptions circle_fit;  // Ours only
  // Ours: consecutive fits share most of their points, so a fit is not an independent measurement. Its
  // covariance is multiplied by (points in the fit) / (points added this update), capped at this, so
  // one window's worth of fits counts about once. Lower trusts the fit more (faster, noisier). >= 1.
  // With point_update_sd_m > 0 the points are fused one by one and the fit's covariance is multiplied
  // by its points instead (no cap): it re-anchors the filter without counting them again.
  double fit_covariance_inflation = 40.0;
  // Ours: refit every this many updates (the tracker updates once per Ping360 ping) once a fit is
  // usable; in between, the filter predicts from the last fit and nothing is fused. Each fit's window
  // then moves by more points, so its covariance is inflated less (it shares less with the last).
  // 1 = every update. >= 1.
  int fit_every_updates = 1;
  // Ours: pass the robot's displacement (from SectionPose differences) to the filter's prediction.
  bool use_motion = true;
  // Ours: when Step 4 could not decide by the inside test with a margin (the other candidate within
  // ambiguity_margin_m of the wall, or both/neither inside), the two candidates are a mixture: add
  // (1 - p) d d^T to R, p the chosen one's probability under the filter's prediction (0.5 without
  // one), d the distance between the candidates. Stops a coin-flip first reading steering into the wall.
  bool ambiguity_aware = false;
  double ambiguity_margin_m = 0.05;  // >= 0
  // Which variance drives the controller weights: false = the measurement's R (paper), true = the
  // filter's posterior P (ours: P says how well the centre is known, R only how good this one ping was).
  bool weights_from_posterior = false;
  // Ours: withhold the fit and the two-point centre when the window's points contradict the radius:
  // their median distance from the fitted centre differs from it by more than this fraction (a wrong
  // --radius, a collapsed section). nullopt: no check (sim2d). (0, 1).
  std::optional<double> radius_check_fraction;
  // Ours: each new Ping360 wall point p also updates the filter as a scalar measurement ||p - c|| = r
  // (CentreFilter::update_wall_point) with this standard deviation, m: the range noise plus the wall's
  // departure from the circle (ovality, dents, seams). The fit's centre alone averages a window of
  // seconds; single points let the filter follow the sway between fits. Not the Ping1D's points: as
  // single updates they pulled the centre down on the simulated logs (measured; the robust fit keeps
  // them). Its beam is not in the scan plane (pitch tilts it forward: a longer range), and a real
  // Ping1D's wide cone returns the nearest wall inside it, not the point below. 0 = off. [0, 1].
  double point_update_sd_m = 0.0;
  // Gate of those updates: squared normalised innovation (1 dof) above which the point is not fused
  // (a multipath or interference range the extractor let through). 9 = 3 sigma. 0 disables. >= 0.
  double point_update_gate_nis = 9.0;
  // Ours: the r of those updates is the last usable fit's window radius (the median over sectors of
  // the points' distance from its centre) instead of the nominal radius when the two differ by more
  // than this fraction of the nominal: inside a constriction, or in a pipe of another size than
  // configured, the nominal r pushes the centre away from every new point. Nominal while the last
  // fit was unusable. 0: always the window's; 1 (or more): nominal wherever radius_check_fraction
  // (< 1) is set, as the tracker sets it. >= 0.
  double point_update_window_radius_fraction = 1.0;
  // Ours: when both exist, fuse the two-point centre (propagated covariance) right after the fit, not
  // only when the fit is unusable. The fit is robust but averages its window; the pair is instantaneous.
  bool fuse_two_point_with_fit = false;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, CentreEstimatorOptions& o) {
  v.derived("method", o.method);  // --estimator
  v("fuse_two_point_with_fit", o.fuse_two_point_with_fit);
  v("process_noise", o.filter.process_noise);
  v("fit_every_updates", o.fit_every_updates);
  v("point_update_sd_m", o.point_update_sd_m);
  v("point_update_gate_nis", o.point_update_gate_nis);
  v("point_update_window_radius_fraction", o.point_update_window_radius_fraction);
}

// Empty when valid; otherwise one "CentreEstimatorOptions::field = value: rule" per broken rule
// (nested structs' messages included, prefixed by the member name).
std::vector<std::string> validate(const CentreEstimatorOptions& options);

// The tuned settings of each variant for a pipe of radius_m (docs/centre-estimation.md, "Parameters").
CentreEstimatorOptions paper_estimator_options(double radius_m = 0.23);
CentreEstimatorOptions ours_estimator_options(double radius_m = 0.23);

struct CentreEstimatorInput {
  std::optional<Eigen::Vector2d> down_wall_body_m;   // latest Ping1D wall point (mounting.h)
  std::optional<Eigen::Vector2d> sweep_wall_body_m;  // new Ping360 wall point, if one came
  // Ours: the robot's pose in the level section frame now (depth change, lateral dead reckoning, roll).
  // Without it ours runs with no motion compensation. Ignored by Paper.
  std::optional<SectionPose> pose;
  // Ours: false when down_wall_body_m is a reading already given before (a slower Ping1D): it pairs for
  // the two-point centre but does not enter the fit again.
  bool down_is_new = true;
};

enum class CentreSource { None, TwoPoint, CircleFit };

std::string_view to_string(CentreSource source);

struct CentreEstimatorOutput {
  CentreEstimate estimate;  // the filter's estimate after this update
  CentreSource source = CentreSource::None;
  TwoPointCentre two_point;                      // status NonFinite when no pair was given
  CircleFit circle_fit;                          // status TooFewPoints for Paper
  std::optional<CentreMeasurement> measurement;  // what the filter was given
  // (sigma_x^2, sigma_z^2) for the controller's weights (see weights_from_posterior), m^2.
  Eigen::Vector2d control_variance_m2 = Eigen::Vector2d::Constant(1.0);
  bool radius_contradicted = false;  // see radius_check_fraction; nothing was fused
  bool fit_skipped = false;          // ours: not refitted this update (fit_every_updates); filter predicted
};

struct CentreEstimatorState {
  CentreFilterState filter;
  SweepCircleFitState circle_fit;
  std::optional<SectionPose> last_pose;
  Eigen::Vector2d last_measurement_variance_m2 = Eigen::Vector2d::Constant(1.0);
  double time_s = 0.0;
  int updates_since_fit = 0;              // updates since the last fit
  int points_since_fit = 0;               // new points since the last fit
  bool last_fit_usable = false;           // the last fit gave a measurement (skipping is allowed)
  std::optional<double> window_radius_m;  // of the last usable fit (point_update_window_radius_fraction)
};

class CentreEstimator {
 public:
  // Throws std::invalid_argument when validate(options) is not empty.
  explicit CentreEstimator(const CentreEstimatorOptions& options);

  void reset();
  // Ours: drop the fit's points (after a gap they describe another place); the filter keeps its state.
  void forget_points();
  CentreEstimatorOutput update(const CentreEstimatorInput& input, double dt_s);

  CentreEstimatorState state() const;
  void restore(const CentreEstimatorState& state);
  const CentreEstimatorOptions& options() const { return options_; }

 private:
  void add_ambiguity(const TwoPointCentre& solution, const std::optional<Eigen::Vector2d>& prior,
                     CentreMeasurement& measurement) const;

  CentreEstimatorOptions options_;
  CentreFilter filter_;
  SweepCircleFitter fitter_;
  std::optional<SectionPose> last_pose_;
  Eigen::Vector2d last_measurement_variance_m2_ = Eigen::Vector2d::Constant(1.0);
  double time_s_ = 0.0;  // sum of dt_s: the fitter's clock
  int updates_since_fit_ = 0;
  int points_since_fit_ = 0;
  bool last_fit_usable_ = false;
  std::optional<double> window_radius_m_;
  double point_update_radius_m() const;  // the r of the single-point updates
};

}  // namespace pipescan::core
