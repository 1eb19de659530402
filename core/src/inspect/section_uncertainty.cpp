#include "pipescan/core/inspect/section_uncertainty.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

#include "harmonics.h"

namespace pipescan::core {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
using Basis = detail::Harmonics;  // 1, sin, cos, sin 2, cos 2 of the clock angle
using Covariance = Eigen::Matrix<double, 5, 5>;
constexpr int kMean = 0, kSin2 = 3, kCos2 = 4;
// Centre errors are shared by the points of this much head rotation: the smoothed offset's error is
// dominated by its ambiguity with the wall's slowly walking radius, resolved over a turn.
constexpr double kSharedRotation_rad = 2.0 * std::numbers::pi;
// The blocks' boundaries are averaged over this many evenly spaced phases, so that the result does not
// depend on where a window starts (the average of shifted blocks is a triangular correlation).
constexpr int kBlockPhases = 4;
// Below this second-harmonic amplitude (relative to the radius) the axes have no direction.
constexpr double kRoundFraction = 1e-9;

// The symmetric square root of a 2 x 2 covariance (zero for a zero one).
Eigen::Matrix2d sqrt_psd(const Eigen::Matrix2d& p) {
  const double s = std::sqrt(std::max(0.0, p.determinant()));
  const double t = std::sqrt(std::max(0.0, p.trace() + 2.0 * s));
  if (!(t > 0.0)) return Eigen::Matrix2d::Zero();
  return (p + s * Eigen::Matrix2d::Identity()) / t;
}

// Each profile point's share of the circle: half the angle to each neighbour, / 2 pi.
void angular_shares(const ProfilePoints& profile, std::span<double> weight) {
  std::fill(weight.begin(), weight.end(), 0.0);
  const std::size_t n = profile.by_angle.size();
  for (std::size_t q = 0; q < n; ++q) {
    const double before = profile.clock_rad[profile.by_angle[(q + n - 1) % n]];
    const double after = profile.clock_rad[profile.by_angle[(q + 1) % n]];
    const double span = std::remainder(after - before, kTwoPi);
    weight[profile.by_angle[q]] = (span > 0.0 ? span : span + kTwoPi) / (2.0 * kTwoPi);
  }
}

// Harmonics 0..2 of the profile and their covariance.
struct HarmonicFit {
  Basis coefficients = Basis::Zero();
  Covariance covariance = Covariance::Zero();
  double mean_centre_var_m2 = 0.0;  // of the points' radial centre errors, share-weighted
};

// The centre's part of the coefficients' covariance, added to `covariance` once per block phase
// (each phase's blocks start kSharedRotation_rad / kBlockPhases later) divided by the phases: each
// point's contribution g u' L is computed once and goes to its block in every phase.
void add_shared_centre_part(const ProfilePoints& profile, std::span<const Basis> gain,
                            std::span<const double> weight, Covariance& covariance) {
  using Shared = Eigen::Matrix<double, 5, 2>;
  const auto& points = profile.section.points;
  std::array<Covariance, kBlockPhases> part;
  std::array<Shared, kBlockPhases> shared;
  part.fill(Covariance::Zero());
  shared.fill(Shared::Zero());
  std::array<int, kBlockPhases> block{};
  double rotation_rad = 0.0, last_clock = 0.0;
  bool first = true;
  for (std::size_t i = 0; i < profile.section.point_count; ++i) {
    if (weight[i] <= 0.0) continue;
    const double clock = profile.clock_rad[i];
    if (!first) rotation_rad += std::abs(std::remainder(clock - last_clock, kTwoPi));
    first = false;
    last_clock = clock;
    const Eigen::Vector2d u = (points[i].pipe_m - profile.centre_m).normalized();
    const Shared contribution = gain[i] * (u.transpose() * sqrt_psd(points[i].centre_cov_m2));
    for (int k = 0; k < kBlockPhases; ++k) {
      const double phase_rad = kSharedRotation_rad * k / kBlockPhases;
      const int this_block = static_cast<int>(std::floor((rotation_rad + phase_rad) / kSharedRotation_rad));
      if (this_block != block[k]) {
        part[k] += shared[k] * shared[k].transpose();
        shared[k].setZero();
        block[k] = this_block;
      }
      shared[k] += contribution;
    }
  }
  for (int k = 0; k < kBlockPhases; ++k)
    covariance += (part[k] + shared[k] * shared[k].transpose()) / static_cast<double>(kBlockPhases);
}

bool fit_harmonics(const ProfilePoints& profile, double noise_sd_m, std::span<const double> weight,
                   std::span<Basis> gain, HarmonicFit& out) {
  const auto& points = profile.section.points;
  const std::size_t count = profile.section.point_count;
  Covariance normal = Covariance::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    if (weight[i] <= 0.0) continue;
    gain[i] = detail::harmonics(std::sin(profile.clock_rad[i]), std::cos(profile.clock_rad[i]));
    normal += weight[i] * gain[i] * gain[i].transpose();
  }
  const Eigen::LDLT<Covariance> ldlt(normal);
  if (ldlt.info() != Eigen::Success || !(ldlt.vectorD().minCoeff() > 0.0)) return false;
  const Covariance inverse = ldlt.solve(Covariance::Identity());
  for (std::size_t i = 0; i < count; ++i) {
    if (weight[i] <= 0.0) continue;
    gain[i] = inverse * (weight[i] * gain[i]);
    const Eigen::Vector2d d = points[i].pipe_m - profile.centre_m;
    out.coefficients += gain[i] * d.norm();
    out.covariance += noise_sd_m * noise_sd_m * gain[i] * gain[i].transpose();
    const Eigen::Vector2d u = d.normalized();
    out.mean_centre_var_m2 += weight[i] * u.dot(points[i].centre_cov_m2 * u);
  }
  add_shared_centre_part(profile, gain, weight, out.covariance);
  return true;
}

}  // namespace

SectionUncertainty propagate_uncertainty(const ProfilePoints& profile, double noise_sd_m,
                                         std::span<double> weight_scratch,
                                         std::span<SectionUncertaintyBasis> gain_scratch) {
  SectionUncertainty u;
  angular_shares(profile, weight_scratch);
  HarmonicFit fit;
  if (!fit_harmonics(profile, noise_sd_m, weight_scratch, gain_scratch, fit)) return u;
  const double radius = fit.coefficients(kMean);
  const Eigen::Vector2d second(fit.coefficients(kSin2), fit.coefficients(kCos2));
  const Eigen::Matrix2d c22 = fit.covariance.block<2, 2>(kSin2, kSin2);
  const Eigen::Vector2d c02 = fit.covariance.block<1, 2>(kMean, kSin2).transpose();
  const double var_mean = fit.covariance(kMean, kMean);
  const double amplitude = second.norm();
  const bool round = !(amplitude > kRoundFraction * std::abs(radius));
  const Eigen::Vector2d along = round ? Eigen::Vector2d::Zero() : Eigen::Vector2d(second / amplitude);
  const double var_amplitude = round ? 0.5 * c22.trace() : along.dot(c22 * along);
  const double cov_mean_amplitude = c02.dot(along);
  u.d_mean_m = 2.0 * std::sqrt(var_mean);
  u.d_min_m = 2.0 * std::sqrt(std::max(0.0, var_mean + var_amplitude - 2.0 * cov_mean_amplitude));
  u.d_max_m = 2.0 * std::sqrt(std::max(0.0, var_mean + var_amplitude + 2.0 * cov_mean_amplitude));
  u.ovality_pct = radius > 0.0 ? 100.0 * std::sqrt(var_amplitude) / radius : 0.0;
  u.area_m2 = 2.0 * std::numbers::pi * std::abs(radius) * std::sqrt(var_mean);
  // The axes' direction is half the second harmonic's phase.
  const Eigen::Vector2d across(-along.y(), along.x());
  u.minor_axis_clock_rad =
      round ? 0.5 * std::numbers::pi
            : std::min(0.5 * std::numbers::pi, 0.5 * std::sqrt(across.dot(c22 * across)) / amplitude);
  u.inward_depth_m = noise_sd_m;
  u.profile_radius_m = std::sqrt(noise_sd_m * noise_sd_m + fit.mean_centre_var_m2);
  return u;
}

}  // namespace pipescan::core
