#include "pipescan/core/centre/centre_estimator.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;

void append(std::vector<std::string>& errors, const std::vector<std::string>& nested, const char* member) {
  for (const auto& e : nested) errors.push_back(std::string("CentreEstimatorOptions::") + member + ": " + e);
}

const CentreEstimatorOptions& checked(const CentreEstimatorOptions& options) {
  const auto errors = validate(options);
  detail::throw_if_invalid(errors);
  return options;
}

}  // namespace

std::string_view to_string(CentreMethod method) {
  switch (method) {
    case CentreMethod::TwoPointFilter:
      return "two_point_filter";
    case CentreMethod::SweepCircleFit:
      return "sweep_circle_fit";
  }
  return "unknown";
}

std::optional<CentreMethod> parse_centre_method(std::string_view text) {
  if (text == "two_point_filter" || text == "paper") return CentreMethod::TwoPointFilter;
  if (text == "sweep_circle_fit" || text == "ours") return CentreMethod::SweepCircleFit;
  return std::nullopt;
}

std::string_view to_string(CentreSource source) {
  switch (source) {
    case CentreSource::None:
      return "none";
    case CentreSource::TwoPoint:
      return "two_point";
    case CentreSource::CircleFit:
      return "circle_fit";
  }
  return "unknown";
}

std::vector<std::string> validate(const CentreEstimatorOptions& options) {
  std::vector<std::string> errors;
  append(errors, validate(options.two_point), "two_point");
  append(errors, validate(options.covariance), "covariance");
  append(errors, validate(options.filter), "filter");
  if (options.method == CentreMethod::SweepCircleFit)
    append(errors, validate(options.circle_fit), "circle_fit");
  if (!(std::isfinite(options.ambiguity_margin_m) && options.ambiguity_margin_m >= 0.0)) {
    add_error(errors, "CentreEstimatorOptions", "ambiguity_margin_m", options.ambiguity_margin_m,
              "must be >= 0");
  }
  if (options.radius_check_fraction.has_value() &&
      !(*options.radius_check_fraction > 0.0 && *options.radius_check_fraction < 1.0)) {
    add_error(errors, "CentreEstimatorOptions", "radius_check_fraction", *options.radius_check_fraction,
              "must be in (0, 1) (or unset)");
  }
  if (!(std::isfinite(options.point_update_sd_m) && options.point_update_sd_m >= 0.0 &&
        options.point_update_sd_m <= 1.0))
    add_error(errors, "CentreEstimatorOptions", "point_update_sd_m", options.point_update_sd_m,
              "must be in [0, 1]");
  if (!(std::isfinite(options.point_update_gate_nis) && options.point_update_gate_nis >= 0.0))
    add_error(errors, "CentreEstimatorOptions", "point_update_gate_nis", options.point_update_gate_nis,
              "must be >= 0");
  if (!(options.point_update_window_radius_fraction >= 0.0))
    add_error(errors, "CentreEstimatorOptions", "point_update_window_radius_fraction",
              options.point_update_window_radius_fraction, "must be >= 0");
  if (options.fit_every_updates < 1) {
    add_error(errors, "CentreEstimatorOptions", "fit_every_updates", options.fit_every_updates,
              "must be >= 1");
  }
  if (!(std::isfinite(options.fit_covariance_inflation) && options.fit_covariance_inflation >= 1.0)) {
    add_error(errors, "CentreEstimatorOptions", "fit_covariance_inflation", options.fit_covariance_inflation,
              "must be finite and >= 1");
  }
  return errors;
}

CentreEstimatorOptions paper_estimator_options(double radius_m) {
  CentreEstimatorOptions o;
  o.method = CentreMethod::TwoPointFilter;
  o.two_point.radius_m = radius_m;
  o.covariance.model = CovarianceModel::PaperMixture;
  o.filter.model = MotionModel::RandomWalk;
  // The paper describes no gate; one would also lock the paper's filter out of its own transients.
  o.filter.gate_nis = 0.0;
  o.use_motion = false;
  o.weights_from_posterior = false;
  return o;
}

CentreEstimatorOptions ours_estimator_options(double radius_m) {
  CentreEstimatorOptions o;
  o.method = CentreMethod::SweepCircleFit;
  o.two_point.radius_m = radius_m;
  o.covariance.model = CovarianceModel::Propagated;
  o.filter.model = MotionModel::RandomWalk;
  o.filter.process_noise = 0.03;  // sim2d sweep: 0.003..0.03 within 0.4 steps, 0.03 fastest
  o.circle_fit.radius_m = radius_m;
  o.use_motion = true;
  o.ambiguity_aware = true;
  o.weights_from_posterior = true;
  return o;
}

CentreEstimator::CentreEstimator(const CentreEstimatorOptions& options)
    : options_(checked(options)), filter_(options.filter), fitter_(options.circle_fit) {
  reset();
}

void CentreEstimator::reset() {
  filter_.reset();
  forget_points();
  last_pose_.reset();
  last_measurement_variance_m2_ = Eigen::Vector2d::Constant(options_.covariance.max_variance_m2);
  time_s_ = 0.0;
}

void CentreEstimator::forget_points() {
  fitter_.reset();
  updates_since_fit_ = 0;
  points_since_fit_ = 0;
  last_fit_usable_ = false;
  window_radius_m_.reset();
}

CentreEstimatorState CentreEstimator::state() const {
  return CentreEstimatorState{
      filter_.state(), fitter_.state(),    last_pose_,        last_measurement_variance_m2_,
      time_s_,         updates_since_fit_, points_since_fit_, last_fit_usable_,
      window_radius_m_};
}

void CentreEstimator::restore(const CentreEstimatorState& state) {
  filter_.restore(state.filter);
  fitter_.restore(state.circle_fit);
  last_pose_ = state.last_pose;
  last_measurement_variance_m2_ = state.last_measurement_variance_m2;
  time_s_ = state.time_s;
  updates_since_fit_ = state.updates_since_fit;
  points_since_fit_ = state.points_since_fit;
  last_fit_usable_ = state.last_fit_usable;
  window_radius_m_ = state.window_radius_m;
}

void CentreEstimator::add_ambiguity(const TwoPointCentre& solution,
                                    const std::optional<Eigen::Vector2d>& prior,
                                    CentreMeasurement& measurement) const {
  const double r = options_.two_point.radius_m;
  const Eigen::Vector2d& chosen = solution.candidates_body_m[solution.selected_index];
  const Eigen::Vector2d& other = solution.candidates_body_m[1 - solution.selected_index];
  if (solution.selection == CentreSelection::InsideTest && other.norm() > r + options_.ambiguity_margin_m)
    return;
  double p_chosen = 0.5;
  if (prior.has_value()) {
    const Eigen::Matrix2d s = filter_.estimate().covariance_m2 + measurement.covariance_m2;
    const Eigen::LLT<Eigen::Matrix2d> llt(s);
    if (llt.info() == Eigen::Success) {
      const Eigen::Vector2d e_chosen = chosen - *prior;
      const Eigen::Vector2d e_other = other - *prior;
      // p = 1 / (1 + exp(-(m_other - m_chosen) / 2)) with m the squared Mahalanobis distances.
      const double diff = std::clamp(
          0.5 * (e_other.dot(llt.solve(e_other)) - e_chosen.dot(llt.solve(e_chosen))), -700.0, 700.0);
      p_chosen = 1.0 / (1.0 + std::exp(-diff));
    }
  }
  const Eigen::Vector2d d = other - chosen;
  measurement.covariance_m2 += (1.0 - p_chosen) * (d * d.transpose());
}

double CentreEstimator::point_update_radius_m() const {
  const double nominal = options_.two_point.radius_m;
  const double fraction = options_.point_update_window_radius_fraction;
  if (window_radius_m_ && std::abs(*window_radius_m_ - nominal) > fraction * nominal)
    return *window_radius_m_;
  return nominal;
}

CentreEstimatorOutput CentreEstimator::update(const CentreEstimatorInput& input, double dt_s) {
  CentreEstimatorOutput out;
  const bool ours = options_.method == CentreMethod::SweepCircleFit;
  const double radius = options_.two_point.radius_m;
  if (std::isfinite(dt_s) && dt_s > 0.0) time_s_ += dt_s;

  // The robot's displacement since the last update, in the body frame now.
  std::optional<Eigen::Vector2d> displacement;
  if (ours && input.pose.has_value()) {
    if (options_.use_motion && last_pose_.has_value()) {
      displacement = level_to_body(input.pose->position_m - last_pose_->position_m, input.pose->roll_rad);
    }
    last_pose_ = input.pose;
  }
  const std::optional<Eigen::Vector2d> prior = filter_.predicted_centre(dt_s, displacement);

  if (input.down_wall_body_m && input.sweep_wall_body_m) {
    out.two_point =
        solve_two_point_centre(*input.down_wall_body_m, *input.sweep_wall_body_m, options_.two_point, prior);
    if (out.two_point.ok()) {
      out.measurement =
          CentreMeasurement{*out.two_point.centre_body_m,
                            two_point_covariance(out.two_point, *input.down_wall_body_m,
                                                 *input.sweep_wall_body_m, radius, options_.covariance)};
      out.source = CentreSource::TwoPoint;
      if (options_.ambiguity_aware) add_ambiguity(out.two_point, prior, *out.measurement);
    }
  }

  if (ours) {
    const SectionPose pose = input.pose.value_or(SectionPose{});
    if (input.sweep_wall_body_m) fitter_.add(*input.sweep_wall_body_m, pose, time_s_);
    if (input.down_wall_body_m && input.down_is_new) fitter_.add(*input.down_wall_body_m, pose, time_s_);
    points_since_fit_ +=
        (input.sweep_wall_body_m ? 1 : 0) + (input.down_wall_body_m && input.down_is_new ? 1 : 0);
    ++updates_since_fit_;
    if (last_fit_usable_ && updates_since_fit_ < options_.fit_every_updates) {
      // Between fits: the last fit's centre is in the filter, which predicts (no new measurement).
      out.fit_skipped = true;
      out.measurement.reset();
      out.source = CentreSource::None;
    } else {
      out.circle_fit = fitter_.fit(pose, prior.has_value() ? prior : out.two_point.centre_body_m, time_s_);
      if (options_.radius_check_fraction && out.circle_fit.median_distance_m > 0.0 &&
          std::abs(out.circle_fit.median_distance_m - radius) > *options_.radius_check_fraction * radius) {
        out.radius_contradicted = true;
        out.measurement.reset();
        out.source = CentreSource::None;
      } else if (out.circle_fit.usable()) {
        // Count each window once: a fit over n points of which `added` are new since the last fit
        // shares n - added with it.
        const double added = std::max(points_since_fit_, 1);
        // With point updates every point is in the filter already: the fit only re-anchors it, with
        // the weight of one point of its window (covariance times its points), not counted again.
        const double points = std::max(static_cast<double>(out.circle_fit.points), 1.0);
        const double inflation = options_.point_update_sd_m > 0.0
                                     ? points
                                     : std::clamp(points / added, 1.0, options_.fit_covariance_inflation);
        Eigen::Matrix2d cov = inflation * out.circle_fit.covariance_m2;
        cov.diagonal().array() += options_.covariance.floor_m2;
        out.measurement = CentreMeasurement{out.circle_fit.centre_body_m, cov};
        out.source = CentreSource::CircleFit;
        window_radius_m_.reset();
        if (out.circle_fit.median_distance_m > 0.0) window_radius_m_ = out.circle_fit.median_distance_m;
      }
      last_fit_usable_ = out.source == CentreSource::CircleFit;
      if (!last_fit_usable_) window_radius_m_.reset();  // no window to take the radius from
      updates_since_fit_ = 0;
      points_since_fit_ = 0;
    }
  }

  // The pair, kept for a second update after the fit when fuse_two_point_with_fit says so.
  std::optional<CentreMeasurement> pair;
  if (ours && options_.fuse_two_point_with_fit && out.source == CentreSource::CircleFit && out.two_point.ok())
    pair = CentreMeasurement{*out.two_point.centre_body_m,
                             two_point_covariance(out.two_point, *input.down_wall_body_m,
                                                  *input.sweep_wall_body_m, radius, options_.covariance)};
  out.estimate = filter_.update(out.measurement, dt_s, displacement);
  // Ours: the new Ping360 point itself, against the filter just predicted (and corrected by the fit);
  // not while the window contradicts the radius (the point would be fused against a wrong circle).
  if (ours && options_.point_update_sd_m > 0.0 && input.sweep_wall_body_m && !out.radius_contradicted &&
      out.estimate.update != CentreUpdate::InvalidInput &&
      filter_.update_wall_point(*input.sweep_wall_body_m, point_update_radius_m(),
                                options_.point_update_sd_m * options_.point_update_sd_m,
                                options_.point_update_gate_nis)) {
    // The row reports a fused measurement (the fit's status when it was fused or started the
    // filter; Fused when only the point was), and keeps the fit's NIS.
    const CentreEstimate before = out.estimate;
    out.estimate = filter_.estimate();
    out.estimate.nis = before.nis;
    out.estimate.update = before.update == CentreUpdate::Predicted || before.update == CentreUpdate::Gated
                              ? CentreUpdate::Fused
                              : before.update;
  }
  if (pair && out.estimate.update != CentreUpdate::InvalidInput) {
    if (options_.ambiguity_aware) add_ambiguity(out.two_point, out.estimate.centre_body_m, *pair);
    const CentreEstimate second = filter_.update(pair, 0.0);
    if (second.update != CentreUpdate::InvalidInput) out.estimate = second;
  }
  if (out.estimate.update == CentreUpdate::InvalidInput) {
    // A measurement the filter refused counts as none for the weights.
    out.source = CentreSource::None;
  } else if (out.measurement) {
    last_measurement_variance_m2_ = out.measurement->covariance_m2.diagonal();
  }
  out.control_variance_m2 =
      options_.weights_from_posterior
          ? (out.estimate.initialised ? Eigen::Vector2d(out.estimate.covariance_m2.diagonal())
                                      : Eigen::Vector2d::Constant(options_.filter.max_variance_m2))
          : last_measurement_variance_m2_;
  return out;
}

}  // namespace pipescan::core
