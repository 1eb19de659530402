#include "pipescan/core/centre/centre_filter.h"

#include <Eigen/Cholesky>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;

bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

bool valid_measurement(const CentreMeasurement& z) {
  if (!z.centre_body_m.allFinite() || !z.covariance_m2.allFinite()) return false;
  const Eigen::Matrix2d& r = z.covariance_m2;
  return r(0, 0) > 0.0 && r(1, 1) > 0.0 && r(0, 0) * r(1, 1) - r(0, 1) * r(1, 0) > 0.0;
}

}  // namespace

std::string_view to_string(MotionModel model) {
  switch (model) {
    case MotionModel::RandomWalk:
      return "random_walk";
    case MotionModel::ConstantVelocity:
      return "constant_velocity";
  }
  return "unknown";
}

std::string_view to_string(CentreUpdate update) {
  switch (update) {
    case CentreUpdate::Uninitialised:
      return "uninitialised";
    case CentreUpdate::Initialised:
      return "initialised";
    case CentreUpdate::Fused:
      return "fused";
    case CentreUpdate::Predicted:
      return "predicted";
    case CentreUpdate::Gated:
      return "gated";
    case CentreUpdate::Reacquired:
      return "reacquired";
    case CentreUpdate::InvalidInput:
      return "invalid_input";
  }
  return "unknown";
}

std::vector<std::string> validate(const CentreFilterOptions& options) {
  std::vector<std::string> errors;
  if (!(std::isfinite(options.process_noise) && options.process_noise > 0.0))
    add_error(errors, "CentreFilterOptions", "process_noise", options.process_noise,
              "must be finite and > 0");
  if (!(std::isfinite(options.initial_velocity_variance_m2_s2) &&
        options.initial_velocity_variance_m2_s2 > 0.0))
    add_error(errors, "CentreFilterOptions", "initial_velocity_variance_m2_s2",
              options.initial_velocity_variance_m2_s2, "must be finite and > 0");
  if (!finite_non_negative(options.gate_nis))
    add_error(errors, "CentreFilterOptions", "gate_nis", options.gate_nis, "must be >= 0");
  if (options.max_consecutive_rejections < 1)
    add_error(errors, "CentreFilterOptions", "max_consecutive_rejections", options.max_consecutive_rejections,
              "must be >= 1");
  if (!finite_non_negative(options.displacement_noise_fraction))
    add_error(errors, "CentreFilterOptions", "displacement_noise_fraction",
              options.displacement_noise_fraction, "must be >= 0");
  if (!finite_non_negative(options.displacement_noise_floor_m))
    add_error(errors, "CentreFilterOptions", "displacement_noise_floor_m", options.displacement_noise_floor_m,
              "must be >= 0");
  if (!(std::isfinite(options.max_variance_m2) && options.max_variance_m2 > 0.0))
    add_error(errors, "CentreFilterOptions", "max_variance_m2", options.max_variance_m2,
              "must be finite and > 0");
  return errors;
}

CentreFilter::CentreFilter(const CentreFilterOptions& options) : options_(options) {
  const auto errors = validate(options);
  detail::throw_if_invalid(errors);
}

void CentreFilter::reset() { state_ = CentreFilterState{}; }

void CentreFilter::reset(const CentreEstimate& initial) {
  state_ = CentreFilterState{};
  state_.initialised = true;
  state_.x.head<2>() = initial.centre_body_m;
  state_.p.topLeftCorner<2, 2>() = initial.covariance_m2;
  if (options_.model == MotionModel::ConstantVelocity) {
    state_.x.tail<2>() = initial.velocity_body_m_s;
    state_.p.bottomRightCorner<2, 2>() =
        options_.initial_velocity_variance_m2_s2 * Eigen::Matrix2d::Identity();
  } else {
    state_.p.bottomRightCorner<2, 2>().setZero();
  }
}

void CentreFilter::predict(double dt_s, const std::optional<Eigen::Vector2d>& robot_displacement_body_m) {
  const double q = options_.process_noise;
  Eigen::Matrix4d& p = state_.p;
  if (options_.model == MotionModel::ConstantVelocity) {
    // F = [I dt I; 0 I]; Q = q [dt^3/3 I, dt^2/2 I; dt^2/2 I, dt I] (white acceleration).
    state_.x.head<2>() += dt_s * state_.x.tail<2>();
    Eigen::Matrix4d f = Eigen::Matrix4d::Identity();
    f.topRightCorner<2, 2>() = dt_s * Eigen::Matrix2d::Identity();
    p = (f * p * f.transpose()).eval();
    const double dt2 = dt_s * dt_s;
    p.topLeftCorner<2, 2>().diagonal().array() += q * dt2 * dt_s / 3.0;
    p.topRightCorner<2, 2>().diagonal().array() += q * dt2 / 2.0;
    p.bottomLeftCorner<2, 2>().diagonal().array() += q * dt2 / 2.0;
    p.bottomRightCorner<2, 2>().diagonal().array() += q * dt_s;
  } else {
    p.topLeftCorner<2, 2>().diagonal().array() += q * dt_s;
  }
  if (robot_displacement_body_m.has_value() && robot_displacement_body_m->allFinite()) {
    const Eigen::Vector2d& d = *robot_displacement_body_m;
    state_.x.head<2>() -= d;
    const double sd = options_.displacement_noise_fraction * d.norm() + options_.displacement_noise_floor_m;
    p.topLeftCorner<2, 2>().diagonal().array() += sd * sd;
  }
  // Cap the centre variances (gaps): scale row and column together so P stays positive semi-definite.
  for (int i = 0; i < 2; ++i) {
    if (p(i, i) > options_.max_variance_m2) {
      const double scale = std::sqrt(options_.max_variance_m2 / p(i, i));
      p.row(i) *= scale;
      p.col(i) *= scale;
    }
  }
}

void CentreFilter::initialise(const CentreMeasurement& z) {
  CentreEstimate initial;
  initial.centre_body_m = z.centre_body_m;
  initial.covariance_m2 = z.covariance_m2;
  reset(initial);
}

CentreEstimate CentreFilter::make_estimate(CentreUpdate update, double nis) const {
  CentreEstimate e;
  e.initialised = state_.initialised;
  e.update = update;
  e.centre_body_m = state_.x.head<2>();
  e.velocity_body_m_s = state_.x.tail<2>();
  e.covariance_m2 = state_.p.topLeftCorner<2, 2>();
  e.nis = nis;
  return e;
}

CentreEstimate CentreFilter::estimate() const {
  return make_estimate(state_.initialised ? CentreUpdate::Predicted : CentreUpdate::Uninitialised, 0.0);
}

std::optional<Eigen::Vector2d> CentreFilter::predicted_centre(
    double dt_s, const std::optional<Eigen::Vector2d>& robot_displacement_body_m) const {
  if (!state_.initialised) return std::nullopt;
  Eigen::Vector2d c = state_.x.head<2>();
  if (options_.model == MotionModel::ConstantVelocity && std::isfinite(dt_s)) c += dt_s * state_.x.tail<2>();
  if (robot_displacement_body_m.has_value() && robot_displacement_body_m->allFinite())
    c -= *robot_displacement_body_m;
  return c;
}

void CentreFilter::joseph_correct(const Eigen::Matrix4d& ikh, const Eigen::Matrix4d& gain_r_gain_t) {
  // (I - K H) P (I - K H)^T + K R K^T keeps P symmetric positive semi-definite; then symmetrised.
  state_.p = (ikh * state_.p * ikh.transpose() + gain_r_gain_t).eval();
  state_.p = (0.5 * (state_.p + state_.p.transpose())).eval();
}

CentreEstimate CentreFilter::update(const std::optional<CentreMeasurement>& z, double dt_s,
                                    const std::optional<Eigen::Vector2d>& robot_displacement_body_m) {
  if (!std::isfinite(dt_s) || dt_s < 0.0 || (z.has_value() && !valid_measurement(*z))) {
    return make_estimate(CentreUpdate::InvalidInput, 0.0);
  }
  if (!state_.initialised) {
    if (!z.has_value()) return make_estimate(CentreUpdate::Uninitialised, 0.0);
    initialise(*z);
    return make_estimate(CentreUpdate::Initialised, 0.0);
  }
  predict(dt_s, robot_displacement_body_m);
  if (!z.has_value()) return make_estimate(CentreUpdate::Predicted, 0.0);

  const Eigen::Vector2d innovation = z->centre_body_m - state_.x.head<2>();
  const Eigen::Matrix2d s = state_.p.topLeftCorner<2, 2>() + z->covariance_m2;
  const Eigen::LLT<Eigen::Matrix2d> llt(s);
  if (llt.info() != Eigen::Success) return make_estimate(CentreUpdate::InvalidInput, 0.0);
  const double nis = innovation.dot(llt.solve(innovation));
  if (options_.gate_nis > 0.0 && nis > options_.gate_nis) {
    if (++state_.consecutive_rejections >= options_.max_consecutive_rejections) {
      initialise(*z);
      return make_estimate(CentreUpdate::Reacquired, nis);
    }
    return make_estimate(CentreUpdate::Gated, nis);
  }
  state_.consecutive_rejections = 0;
  // K = P H^T S^-1 with H = [I 0].
  const Eigen::Matrix<double, 4, 2> pht = state_.p.leftCols<2>();
  const Eigen::Matrix<double, 4, 2> gain = llt.solve(pht.transpose()).transpose();
  state_.x += gain * innovation;
  Eigen::Matrix4d ikh = Eigen::Matrix4d::Identity();
  ikh.leftCols<2>() -= gain;
  joseph_correct(ikh, gain * z->covariance_m2 * gain.transpose());
  return make_estimate(CentreUpdate::Fused, nis);
}

bool CentreFilter::update_wall_point(const Eigen::Vector2d& point_body_m, double radius_m, double variance_m2,
                                     double gate_nis) {
  if (!state_.initialised || !point_body_m.allFinite() || !std::isfinite(radius_m) || !(radius_m > 0.0) ||
      !std::isfinite(variance_m2) || !(variance_m2 > 0.0))
    return false;
  const Eigen::Vector2d diff = point_body_m - state_.x.head<2>();
  const double dist = diff.norm();
  if (!(dist > 0.0)) return false;
  // h(c) = ||p - c||, H = -(p - c)^T / ||p - c|| on the centre, 0 on the rate.
  Eigen::Vector4d h = Eigen::Vector4d::Zero();
  h.head<2>() = -diff / dist;
  const double innovation = radius_m - dist;
  const Eigen::Vector4d ph = state_.p * h;
  const double s = h.dot(ph) + variance_m2;
  if (!(s > 0.0) || !std::isfinite(s)) return false;
  if (gate_nis > 0.0 && !(innovation * innovation / s <= gate_nis)) return false;
  const Eigen::Vector4d gain = ph / s;
  state_.x += gain * innovation;
  joseph_correct(Eigen::Matrix4d::Identity() - gain * h.transpose(), variance_m2 * gain * gain.transpose());
  return true;
}

}  // namespace pipescan::core
