#include "pipescan/core/sonar/scan_range_predictor.h"

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>

#include "harmonics.h"

namespace pipescan::core {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kOutlierSigmas = 3.0;
constexpr double kRecencyTurn_rad = std::numbers::pi;  // weight e^-1 half a turn back
constexpr double kMinOutlierScale_m = 0.005;           // points within this of the fit are never dropped

using Vec5 = detail::Harmonics;
using Mat5 = Eigen::Matrix<double, 5, 5>;

Vec5 harmonics(double theta) { return detail::harmonics(std::sin(theta), std::cos(theta)); }

}  // namespace

void ScanRangePredictor::add(double angle_rad, double range_m) {
  if (!std::isfinite(angle_rad) || !std::isfinite(range_m)) return;
  if (last_angle_rad_) turn_rad_ += std::abs(std::remainder(angle_rad - *last_angle_rad_, kTwoPi));
  last_angle_rad_ = angle_rad;
  Point& p = ring_[head_];
  p = Point{turn_rad_, range_m, {}};
  Eigen::Map<Vec5>(p.terms.data()) = harmonics(angle_rad);
  head_ = (head_ + 1) % kCapacity;
  if (count_ < kCapacity) ++count_;
}

void ScanRangePredictor::reset() {
  head_ = count_ = 0;
  turn_rad_ = 0.0;
  last_angle_rad_.reset();
}

double ScanRangeFit::at(double angle_rad) const {
  return harmonics(angle_rad).dot(Eigen::Map<const Vec5>(coefficients.data()));
}

std::optional<ScanRangeFit> ScanRangePredictor::fit() const {
  if (count_ < options_.min_points) return std::nullopt;
  // The newest points back to one full turn before the newest.
  std::array<const Point*, kCapacity> used{};
  std::size_t n = 0;
  unsigned quadrants = 0;
  for (std::size_t k = 0; k < count_; ++k) {
    const Point& p = ring_[(head_ + kCapacity - 1 - k) % kCapacity];
    if (turn_rad_ - p.turn_rad >= kTwoPi) break;
    used[n++] = &p;
    quadrants |= 1U << ((p.terms[1] >= 0.0 ? 0U : 2U) + (p.terms[2] < 0.0 ? 1U : 0U));  // signs of sin, cos
  }
  if (n < options_.min_points || std::popcount(quadrants) < 3) return std::nullopt;
  const double l1 = std::pow(options_.range_sd_m / options_.first_harmonic_sd_m, 2);
  const double l2 = std::pow(options_.range_sd_m / options_.second_harmonic_sd_m, 2);
  std::array<bool, kCapacity> keep{};
  std::array<double, kCapacity> weight{};
  std::array<double, kCapacity> residual{};
  keep.fill(true);
  for (std::size_t i = 0; i < n; ++i)
    weight[i] = std::exp(-(turn_rad_ - used[i]->turn_rad) / kRecencyTurn_rad);
  auto terms = [&](std::size_t i) { return Eigen::Map<const Vec5>(used[i]->terms.data()); };
  Vec5 x = Vec5::Zero();
  double rms = 0.0;
  std::size_t kept = n;
  for (int pass = 0; pass < 2; ++pass) {
    Mat5 ata = Mat5::Zero();
    Vec5 atb = Vec5::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      if (!keep[i]) continue;
      const Vec5 h = terms(i);
      const Vec5 wh = weight[i] * h;
      // The lower triangle only: LDLT reads no other (the products as a full outer product rounds them).
      for (int c = 0; c < 5; ++c)
        for (int r = c; r < 5; ++r) ata(r, c) += wh(r) * h(c);
      atb += weight[i] * used[i]->range_m * h;
    }
    ata.diagonal() += Vec5(0.0, l1, l1, l2, l2);
    const Eigen::LDLT<Mat5> ldlt(ata);
    if (ldlt.info() != Eigen::Success) return std::nullopt;
    x = ldlt.solve(atb);
    if (!x.allFinite()) return std::nullopt;
    double ss = 0.0;
    kept = 0;
    for (std::size_t i = 0; i < n; ++i) {
      residual[i] = used[i]->range_m - terms(i).dot(x);
      if (!keep[i]) continue;
      ss += residual[i] * residual[i];
      ++kept;
    }
    rms = std::sqrt(ss / static_cast<double>(kept));
    if (pass == 1) break;
    const double limit = kOutlierSigmas * std::max(rms, kMinOutlierScale_m);
    std::size_t dropped = 0;
    for (std::size_t i = 0; i < n; ++i) {
      keep[i] = std::abs(residual[i]) <= limit;
      dropped += keep[i] ? 0 : 1;
    }
    if (dropped == 0 || n - dropped < options_.min_points) break;
  }
  if (!(rms <= options_.max_rms_m)) return std::nullopt;
  ScanRangeFit out;
  Eigen::Map<Vec5>(out.coefficients.data()) = x;
  out.rms_m = rms;
  out.points = kept;
  return out;
}

}  // namespace pipescan::core
