#include "pipescan/core/centre/beam_covariance.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "pipescan/core/centre/mounting.h"
#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool non_negative(double v) { return std::isfinite(v) && v >= 0.0; }

double gaussian(double x_deg, double mean_deg, double width_deg) {
  const double u = (x_deg - mean_deg) / width_deg;
  return std::exp(-0.5 * u * u);
}

// Covariance of one wall point: isotropic coordinate noise plus range noise along its beam, whose
// direction is taken from the origin (exact for sonars at the origin, close for small offsets).
Eigen::Matrix2d point_covariance(const Eigen::Vector2d& point_m, const BeamCovarianceOptions& options) {
  Eigen::Matrix2d cov = options.point_sigma_m * options.point_sigma_m * Eigen::Matrix2d::Identity();
  const double n = point_m.norm();
  if (options.range_sigma_m > 0.0 && n > 0.0) {
    const Eigen::Vector2d u = point_m / n;
    cov += options.range_sigma_m * options.range_sigma_m * (u * u.transpose());
  }
  return cov;
}

}  // namespace

std::string_view to_string(CovarianceModel model) {
  switch (model) {
    case CovarianceModel::PaperMixture:
      return "paper_mixture";
    case CovarianceModel::Propagated:
      return "propagated";
  }
  return "unknown";
}

std::vector<std::string> validate(const BeamCovarianceOptions& options) {
  std::vector<std::string> errors;
  if (!positive(options.amplitude_m2))
    add_error(errors, "BeamCovarianceOptions", "amplitude_m2", options.amplitude_m2, "must be > 0");
  if (!positive(options.width_0_deg))
    add_error(errors, "BeamCovarianceOptions", "width_0_deg", options.width_0_deg, "must be > 0");
  if (!positive(options.width_180_deg))
    add_error(errors, "BeamCovarianceOptions", "width_180_deg", options.width_180_deg, "must be > 0");
  if (!non_negative(options.floor_m2))
    add_error(errors, "BeamCovarianceOptions", "floor_m2", options.floor_m2, "must be >= 0");
  if (!non_negative(options.point_sigma_m))
    add_error(errors, "BeamCovarianceOptions", "point_sigma_m", options.point_sigma_m, "must be >= 0");
  if (!non_negative(options.range_sigma_m))
    add_error(errors, "BeamCovarianceOptions", "range_sigma_m", options.range_sigma_m, "must be >= 0");
  if (!positive(options.min_offset_m))
    add_error(errors, "BeamCovarianceOptions", "min_offset_m", options.min_offset_m, "must be > 0");
  if (!(std::isfinite(options.max_variance_m2) && options.max_variance_m2 > options.floor_m2))
    add_error(errors, "BeamCovarianceOptions", "max_variance_m2", options.max_variance_m2,
              "must be finite and > floor_m2");
  if (options.model == CovarianceModel::Propagated && options.point_sigma_m == 0.0 &&
      options.range_sigma_m == 0.0)
    add_error(errors, "BeamCovarianceOptions", "point_sigma_m", options.point_sigma_m,
              "Propagated needs point_sigma_m or range_sigma_m > 0 (else R = 0)");
  return errors;
}

double beam_separation_rad(const Eigen::Vector2d& wall_down_body_m,
                           const Eigen::Vector2d& wall_sweep_body_m) {
  double theta = clock_angle_of(wall_sweep_body_m) - clock_angle_of(wall_down_body_m);
  if (theta < 0.0) theta += kTwoPi;
  return theta >= kTwoPi ? 0.0 : theta;
}

double paper_variance_m2(double theta_rad, const BeamCovarianceOptions& options) {
  if (!std::isfinite(theta_rad)) return options.max_variance_m2;
  double theta = std::fmod(theta_rad, kTwoPi);
  if (theta < 0.0) theta += kTwoPi;
  const double deg = theta * kRadToDeg;
  const double mixture = gaussian(deg, 0.0, options.width_0_deg) +
                         gaussian(deg, 180.0, options.width_180_deg) +
                         gaussian(deg, 360.0, options.width_180_deg);
  return std::min(options.amplitude_m2 * mixture + options.floor_m2, options.max_variance_m2);
}

Eigen::Matrix<double, 2, 4> two_point_jacobian(const Eigen::Vector2d& wall_down_body_m,
                                               const Eigen::Vector2d& wall_sweep_body_m, double radius_m,
                                               int candidate_index, double min_offset_m) {
  Eigen::Matrix<double, 2, 4> jac = Eigen::Matrix<double, 2, 4>::Zero();
  // c = (p_D + p_360)/2 + s b n, d = p_360 - p_D, n = P d / |d| with P = [[0, 1], [-1, 0]],
  // b = sqrt(r^2 - |d|^2/4). K = d(b n)/dd = -n d^T / (4 b) + b P (I - u u^T) / |d|, u = d/|d|;
  // dc/dp_D = I/2 - s K, dc/dp_360 = I/2 + s K.
  const Eigen::Vector2d d = wall_sweep_body_m - wall_down_body_m;
  const double len = d.norm();
  if (!(len > 0.0) || !std::isfinite(len)) return jac;
  const Eigen::Vector2d u = d / len;
  Eigen::Matrix2d perp;
  perp << 0.0, 1.0, -1.0, 0.0;
  const Eigen::Vector2d n = perp * u;
  const double b2 = radius_m * radius_m - 0.25 * len * len;
  const double b = std::max(b2 > 0.0 ? std::sqrt(b2) : 0.0, min_offset_m);
  const Eigen::Matrix2d k =
      -n * d.transpose() / (4.0 * b) + b * perp * (Eigen::Matrix2d::Identity() - u * u.transpose()) / len;
  const double s = candidate_index == 0 ? 1.0 : -1.0;
  jac.leftCols<2>() = 0.5 * Eigen::Matrix2d::Identity() - s * k;
  jac.rightCols<2>() = 0.5 * Eigen::Matrix2d::Identity() + s * k;
  return jac;
}

Eigen::Matrix2d two_point_covariance(const TwoPointCentre& solution, const Eigen::Vector2d& wall_down_body_m,
                                     const Eigen::Vector2d& wall_sweep_body_m, double radius_m,
                                     const BeamCovarianceOptions& options) {
  const Eigen::Matrix2d worst = options.max_variance_m2 * Eigen::Matrix2d::Identity();
  if (!solution.ok()) return worst;
  if (options.model == CovarianceModel::PaperMixture) {
    return paper_variance_m2(solution.beam_separation_rad, options) * Eigen::Matrix2d::Identity();
  }
  const Eigen::Matrix<double, 2, 4> jac = two_point_jacobian(wall_down_body_m, wall_sweep_body_m, radius_m,
                                                             solution.selected_index, options.min_offset_m);
  const Eigen::Matrix2d cov_down = point_covariance(wall_down_body_m, options);
  const Eigen::Matrix2d cov_sweep = point_covariance(wall_sweep_body_m, options);
  Eigen::Matrix2d cov = jac.leftCols<2>() * cov_down * jac.leftCols<2>().transpose() +
                        jac.rightCols<2>() * cov_sweep * jac.rightCols<2>().transpose();
  cov = 0.5 * (cov + cov.transpose()).eval();
  cov.diagonal().array() += options.floor_m2;
  // Cap each axis, scaling the off-diagonal with it so the matrix stays positive semi-definite.
  for (int i = 0; i < 2; ++i) {
    if (!(cov(i, i) <= options.max_variance_m2)) {
      const double scale = std::isfinite(cov(i, i)) ? std::sqrt(options.max_variance_m2 / cov(i, i)) : 0.0;
      cov.row(i) *= scale;
      cov.col(i) *= scale;
      cov(i, i) = options.max_variance_m2;
    }
  }
  if (!cov.allFinite()) return worst;
  return cov;
}

double confidence_weight(double variance_m2, double scale_m2) {
  if (!(variance_m2 >= 0.0) || !(scale_m2 > 0.0) || !std::isfinite(variance_m2)) return 0.0;
  return 1.0 / (1.0 + variance_m2 / scale_m2);
}

}  // namespace pipescan::core
