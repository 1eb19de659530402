#pragma once
// Measurement covariance of a two-point centre (paper: "Adaptive Measurement Covariance from Beam
// Alignment", Eq. sigma^2(theta), and Eq. (conf-weights)). theta = angle(p_D, 0, p_360) measured
// clockwise seen from behind from the Ping1D point to the Ping360 point, in [0, 360) deg: the paper's
// mixture has separate peaks at 0 and 360 deg, so it is a full-circle angle, and clockwise makes theta
// grow with the Ping360 head angle in the default mounting (down + theta = sweep). Pure, thread-safe.
// Ours: Propagated pushes the wall-point noise through the Jacobian of the two-point solution, per axis.
#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/centre/two_point_centre.h"

namespace pipescan::core {

enum class CovarianceModel {
  PaperMixture,  // sigma_x^2 = sigma_z^2 = sigma^2(theta), the paper's three-Gaussian mixture
  Propagated,    // ours: J Sigma_p J^T, J = d c* / d(p_D, p_360), separate x and z variances
};

std::string_view to_string(CovarianceModel model);

struct BeamCovarianceOptions {
  CovarianceModel model = CovarianceModel::PaperMixture;
  // --- PaperMixture. The paper publishes no values; these were chosen by the sim2d sweep
  // (docs/centre-estimation.md). A: overall scale, m^2 (it is both the Kalman R and, through
  // w = 1/(1 + sigma^2), the controller weight: A = 1 lets w fall to 0.5 at the peaks, while the
  // filter's q/A ratio sets its smoothing). Raise it to trust the two-point centre less. > 0.
  double amplitude_m2 = 1.0;
  // w1: width of the Gaussian at 0 deg (coincident beams), deg. > 0.
  double width_0_deg = 30.0;
  // w2: width of the Gaussians at 180 and 360 deg (opposite, and coincident again), deg. The paper
  // writes w2 for 360 deg, not w1; kept as written. > 0.
  double width_180_deg = 30.0;
  // Added to every variance so R stays positive definite at 90/270 deg where the mixture is tiny. >= 0.
  double floor_m2 = 1e-6;
  // --- Propagated (ours). Standard deviation of each coordinate of each wall point, m. The paper's
  // simulation adds U(-0.04, 0.04) m per coordinate: sd = 0.04/sqrt(3) = 0.0231 m. >= 0.
  double point_sigma_m = 0.0231;
  // Extra standard deviation along each beam (range noise of a real sonar), m. >= 0.
  double range_sigma_m = 0.0;
  // b below this is treated as this in the Jacobian (which has 1/b terms): beams ~180 deg apart give a
  // very large but finite variance. > 0.
  double min_offset_m = 0.005;
  // Upper bound for both models, m^2: the centre cannot be further from the robot than r, so r^2 is
  // already "no information"; 1 m^2 leaves margin. > floor_m2.
  double max_variance_m2 = 1.0;
};

// Empty when valid; otherwise one "BeamCovarianceOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const BeamCovarianceOptions& options);

// theta in [0, 2 pi): clockwise (seen from behind) from wall_down to wall_sweep about the origin.
double beam_separation_rad(const Eigen::Vector2d& wall_down_body_m, const Eigen::Vector2d& wall_sweep_body_m);

// The paper's sigma^2(theta) = A [g(theta; 0, w1) + g(theta; 180, w2) + g(theta; 360, w2)] + floor,
// capped at max_variance_m2. theta in rad, wrapped into [0, 2 pi).
double paper_variance_m2(double theta_rad, const BeamCovarianceOptions& options);

// d c_k / d(p_D, p_360) (2 x 4: columns x_D, z_D, x_360, z_360) for candidate k of solution (0 = c1, 1 = c2).
// Zero when the solution is not Ok.
Eigen::Matrix<double, 2, 4> two_point_jacobian(const Eigen::Vector2d& wall_down_body_m,
                                               const Eigen::Vector2d& wall_sweep_body_m, double radius_m,
                                               int candidate_index, double min_offset_m);

// Covariance (m^2) of the selected centre of `solution` under `options.model`. Not Ok -> max_variance I.
Eigen::Matrix2d two_point_covariance(const TwoPointCentre& solution, const Eigen::Vector2d& wall_down_body_m,
                                     const Eigen::Vector2d& wall_sweep_body_m, double radius_m,
                                     const BeamCovarianceOptions& options);

// Eq. (conf-weights): w = 1 / (1 + sigma^2 / scale). scale_m2 = 1 is the paper (sigma^2 read as a
// number); a smaller scale makes cm-level variances matter (ours). In (0, 1]; a bad input gives 0.
double confidence_weight(double variance_m2, double scale_m2 = 1.0);

}  // namespace pipescan::core
