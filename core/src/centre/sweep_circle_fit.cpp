#include "pipescan/core/centre/sweep_circle_fit.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace detail {

struct SweepCircle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0.0;
};

}  // namespace detail

namespace {

using detail::add_error;

// splitmix64: tiny, seedable, identical on every platform (std distributions are not).
std::uint64_t next_random(std::uint64_t& s) {
  std::uint64_t z = (s += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::size_t random_index(std::uint64_t& s, std::size_t n) {
  return static_cast<std::size_t>(next_random(s) % n);
}

// Chords this much longer than 2r still give a (clamped) sample: noise, as in two_point_centre.
constexpr double kChordExcessTolerance_m = 0.1;
// Gauss-Newton stops when the centre moves less than this (m): far below any sonar resolution.
constexpr double kStepTolerance_m = 1e-5;

using Circle = detail::SweepCircle;

// The paper's inside test: the circle holds the robot, with the margin.
bool holds_robot(const Circle& c, const Eigen::Vector2d& robot, double margin) {
  return (c.centre - robot).norm() < c.radius - margin;
}

// MSAC cost sum min(rho^2, t^2) with rho ~ (d^2 - r^2) / (2 r), the algebraic distance: within 1 %
// of the geometric one for |rho| < 0.02 r, and no square root in the sample loop. The terms are
// >= 0, so once a block's partial sum passes `bound` the total would too: it returns early (a value
// > bound, not the total), which cannot change which hypothesis wins.
double truncated_cost(const Eigen::Vector2d* q, std::size_t n, const Circle& c, double threshold,
                      double bound = std::numeric_limits<double>::infinity()) {
  constexpr std::size_t kBlock = 16;  // points between checks: the block's loop stays vectorisable
  const double t2 = threshold * threshold;
  const double r2 = c.radius * c.radius;
  const double inv_2r = 0.5 / c.radius;
  double cost = 0.0;
  for (std::size_t first = 0; first < n; first += kBlock) {
    const std::size_t last = std::min(n, first + kBlock);
    for (std::size_t i = first; i < last; ++i) {
      const double rho = ((q[i] - c.centre).squaredNorm() - r2) * inv_2r;
      cost += std::min(rho * rho, t2);
    }
    if (cost > bound) return cost;
  }
  return cost;
}

std::optional<Circle> circumcircle(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                   const Eigen::Vector2d& c) {
  const Eigen::Vector2d ab = b - a;
  const Eigen::Vector2d ac = c - a;
  const double det = 2.0 * (ab.x() * ac.y() - ab.y() * ac.x());
  const double scale = ab.squaredNorm() * ac.squaredNorm();
  if (!(std::abs(det) > 1e-9 * std::sqrt(scale)) || scale == 0.0) return std::nullopt;
  const double ab2 = ab.squaredNorm();
  const double ac2 = ac.squaredNorm();
  const Eigen::Vector2d rel((ac.y() * ab2 - ab.y() * ac2) / det, (ab.x() * ac2 - ac.x() * ab2) / det);
  return Circle{a + rel, rel.norm()};
}

// |(||d|| - r)| < t without the square root: (r - t)^2 < |d|^2 < (r + t)^2 (the lower bound only when
// r >= t). Equal to the test on ||d|| but within a rounding of the bounds.
struct Annulus {
  double inner2, outer2;
  Annulus(double r, double t) : inner2(r >= t ? (r - t) * (r - t) : -1.0), outer2((r + t) * (r + t)) {}
  bool contains(const Eigen::Vector2d& d) const {
    const double d2 = d.squaredNorm();
    return d2 > inner2 && d2 < outer2;
  }
};

// Gauss-Newton on rho_i = ||q_i - c|| - r over the flagged points; r fixed when fixed_radius.
int refine(const Eigen::Vector2d* q, const bool* use, std::size_t n, bool fixed_radius, int iterations,
           Circle& circle) {
  int done = 0;
  for (; done < iterations; ++done) {
    Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
    Eigen::Vector3d jtr = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < n; ++i) {
      if (!use[i]) continue;
      const Eigen::Vector2d diff = q[i] - circle.centre;
      const double dist = diff.norm();
      if (dist == 0.0) continue;
      const Eigen::Vector3d j(-diff.x() / dist, -diff.y() / dist, -1.0);
      const double rho = dist - circle.radius;
      jtj += j * j.transpose();
      jtr += j * rho;
    }
    Eigen::Vector3d step = Eigen::Vector3d::Zero();
    if (fixed_radius) {
      const Eigen::Matrix2d a = jtj.topLeftCorner<2, 2>();
      if (!(a.determinant() > 1e-12 * (a.trace() * a.trace() + 1e-30))) break;
      step.head<2>() = -a.ldlt().solve(jtr.head<2>());
    } else {
      if (!(std::abs(jtj.determinant()) > 1e-14)) break;
      step = -jtj.ldlt().solve(jtr);
    }
    if (!step.allFinite()) break;
    circle.centre += step.head<2>();
    circle.radius += step.z();
    if (step.norm() < kStepTolerance_m) {
      ++done;
      break;
    }
  }
  return done;
}

using Mat5 = Eigen::Matrix<double, 5, 5>;
using Vec5 = Eigen::Matrix<double, 5, 1>;

// Solves the top-left K x K block of the normal equations for a Gauss-Newton step (the rest 0).
template <int K>
bool solve_step(const Mat5& jtj, const Vec5& jtr, Vec5& step) {
  const Eigen::Matrix<double, K, K> a = jtj.topLeftCorner<K, K>();
  const Eigen::LDLT<Eigen::Matrix<double, K, K>> ldlt(a);
  if (ldlt.info() != Eigen::Success) return false;
  step.setZero();
  step.template head<K>() = -ldlt.solve(jtr.template head<K>());
  return step.allFinite();
}

// Gauss-Newton with drift: rho_i = ||q_i - c - v tau_i|| - r, parameters (c, v) and r unless fixed,
// the prior lambda |v|^2 (lambda = (sigma_point / sigma_v)^2). Returns the normal matrix of the last
// iteration (parameters c_x, c_z, v_x, v_z, r), for the covariance. The Jacobian row is
// -(u, u tau, 1) with u the unit direction, so J^T J and J^T rho are assembled from sums of u u^T
// tau^k (k = 0, 1, 2), u tau^k and the count: 18 accumulators instead of 25 products per point.
Mat5 refine_drift(const Eigen::Vector2d* q, const double* tau, const bool* use, std::size_t n,
                  bool fixed_radius, int iterations, const Eigen::Vector2d& lambda, Circle& circle,
                  Eigen::Vector2d& v) {
  Mat5 jtj = Mat5::Zero();
  for (int it = 0; it < iterations; ++it) {
    Eigen::Matrix2d suu = Eigen::Matrix2d::Zero(), suut = Eigen::Matrix2d::Zero(),
                    suutt = Eigen::Matrix2d::Zero();
    Eigen::Vector2d su = Eigen::Vector2d::Zero(), sut = Eigen::Vector2d::Zero();
    Eigen::Vector2d sur = Eigen::Vector2d::Zero(), sutr = Eigen::Vector2d::Zero();
    double count = 0.0, sr = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!use[i]) continue;
      const Eigen::Vector2d diff = q[i] - circle.centre - v * tau[i];
      const double dist = diff.norm();
      if (dist == 0.0) continue;
      const Eigen::Vector2d u = diff / dist;
      const double t = tau[i];
      const double rho = dist - circle.radius;
      const Eigen::Matrix2d uu = u * u.transpose();
      suu += uu;
      suut += t * uu;
      suutt += (t * t) * uu;
      su += u;
      sut += t * u;
      sur += rho * u;
      sutr += (rho * t) * u;
      count += 1.0;
      sr += rho;
    }
    jtj.topLeftCorner<2, 2>() = suu;
    jtj.block<2, 2>(0, 2) = suut;
    jtj.block<2, 2>(2, 0) = suut;
    jtj.block<2, 2>(2, 2) = suutt;
    jtj.block<2, 1>(0, 4) = su;
    jtj.block<1, 2>(4, 0) = su.transpose();
    jtj.block<2, 1>(2, 4) = sut;
    jtj.block<1, 2>(4, 2) = sut.transpose();
    jtj(4, 4) = count;
    Vec5 jtr;
    jtr << -sur, -sutr, -sr;
    jtj(2, 2) += lambda.x();
    jtj(3, 3) += lambda.y();
    jtr(2) += lambda.x() * v.x();
    jtr(3) += lambda.y() * v.y();
    Vec5 step;
    if (!(fixed_radius ? solve_step<4>(jtj, jtr, step) : solve_step<5>(jtj, jtr, step))) break;
    circle.centre += step.head<2>();
    v += step.segment<2>(2);
    if (!fixed_radius) circle.radius += step(4);
    if (step.norm() < kStepTolerance_m) break;
  }
  return jtj;
}

// Octant of d clockwise from +z (12 o'clock), 0..7: floor(atan2(x, z) / 45 deg) without the atan2.
int octant(const Eigen::Vector2d& d) {
  const double x = d.x(), z = d.y();
  if (x >= 0.0) return z > 0.0 ? (x < z ? 0 : 1) : (x > -z ? 2 : 3);
  return z < 0.0 ? (-x < -z ? 4 : 5) : (-x > z ? 6 : 7);
}

// The wall's distance from c all around: the median over 45-degree sectors (at least 4 occupied) of each
// sector's median distance, so a cluster (the Ping1D's points, all below) counts as one sector. 0 if
// fewer sectors hold points. keys: scratch of n values (distances grouped by sector, reordered in place).
double sector_median_distance(const Eigen::Vector2d* q, std::size_t n, const Eigen::Vector2d& c,
                              double* keys) {
  constexpr int kSectors = 8;
  std::array<std::uint8_t, SweepCircleFitOptions::kMaxPoints> sector_of{};  // n <= kMaxPoints
  std::array<std::size_t, kSectors + 1> begin{};
  for (std::size_t i = 0; i < n; ++i) {
    sector_of[i] = static_cast<std::uint8_t>(octant(q[i] - c));
    ++begin[sector_of[i] + 1U];
  }
  for (int s = 0; s < kSectors; ++s) begin[s + 1] += begin[s];
  std::array<std::size_t, kSectors> fill{};
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t s = sector_of[i];
    keys[begin[s] + fill[s]++] = (q[i] - c).norm();
  }
  std::array<double, kSectors> medians{};
  int sectors = 0;
  for (std::size_t s = 0; s < kSectors; ++s) {
    const std::size_t count = begin[s + 1] - begin[s];
    if (count == 0) continue;
    double* first = keys + begin[s];
    std::nth_element(first, first + count / 2, first + count);
    medians[static_cast<std::size_t>(sectors++)] = first[count / 2];
  }
  if (sectors < kSectors / 2) return 0.0;
  // The middle value, or the mean of the two middle ones for an even count: an oval's sectors split
  // into those nearer its major and its minor axis, and the upper middle alone would read the major.
  const auto half = static_cast<std::size_t>(sectors / 2);
  std::nth_element(medians.begin(), medians.begin() + static_cast<std::ptrdiff_t>(half),
                   medians.begin() + sectors);
  if (sectors % 2 == 1) return medians[half];
  return 0.5 * (medians[half] +
                *std::max_element(medians.begin(), medians.begin() + static_cast<std::ptrdiff_t>(half)));
}

// --- Sample consensus (MSAC: truncated quadratic cost) over the window's points: keeps the circle
// of least cost that holds the robot, ties broken by the squared distance from the prior.
class Consensus {
 public:
  Consensus(const Eigen::Vector2d* points, std::size_t count, double threshold, double known_radius,
            const Eigen::Vector2d& robot, double inside_margin, const std::optional<Eigen::Vector2d>& prior)
      : points_(points),
        count_(count),
        threshold_(threshold),
        known_radius_(known_radius),
        robot_(robot),
        inside_margin_(inside_margin),
        prior_(prior) {}

  bool found() const { return std::isfinite(best_cost_); }
  const Circle& best() const { return best_; }
  double best_cost() const { return best_cost_; }

  void consider(const Circle& c) {
    if (!holds_robot(c, robot_, inside_margin_)) return;
    // Only a cost within the tie margin of the best can win: the sum may stop past it.
    const double cost = truncated_cost(points_, count_, c, threshold_, best_cost_ + 1e-12);
    const double prior_dist = prior_ ? (c.centre - *prior_).squaredNorm() : 0.0;
    if (cost < best_cost_ - 1e-12 || (cost <= best_cost_ + 1e-12 && prior_dist < best_prior_dist_)) {
      best_ = c;
      best_cost_ = cost;
      best_prior_dist_ = prior_dist;
    }
  }

  // The last fit carried to the window (carried_last_fit) as the first hypothesis: true (warm) when
  // it holds and at least min_fraction of the window's points agree with it.
  bool warm_start(const Circle& c, double min_fraction) {
    std::size_t agree = 0;
    const Annulus band(c.radius, threshold_);
    for (std::size_t i = 0; i < count_; ++i) agree += band.contains(points_[i] - c.centre) ? 1 : 0;
    if (c.centre.allFinite() && std::isfinite(c.radius)) consider(c);
    return found() && static_cast<double>(agree) >= min_fraction * static_cast<double>(count_);
  }

  // Every pair (known radius) or triple when there are at most `iterations` of them, else that
  // many random ones.
  void sample(bool fixed_radius, std::size_t iterations, std::uint64_t rng) {
    const std::size_t n = count_;
    if (fixed_radius) {
      if (n * (n - 1) / 2 <= iterations) {
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = i + 1; j < n; ++j) try_pair(i, j);
      } else {
        for (std::size_t it = 0; it < iterations; ++it) {
          const std::size_t i = random_index(rng, n);
          const std::size_t j = (i + 1 + random_index(rng, n - 1)) % n;
          try_pair(i, j);
        }
      }
    } else {
      if (n * (n - 1) * (n - 2) / 6 <= iterations) {
        for (std::size_t i = 0; i < n; ++i)
          for (std::size_t j = i + 1; j < n; ++j)
            for (std::size_t k = j + 1; k < n; ++k) try_triple(i, j, k);
      } else {
        for (std::size_t it = 0; it < iterations; ++it) {
          const std::size_t i = random_index(rng, n);
          const std::size_t j = (i + 1 + random_index(rng, n - 1)) % n;
          std::size_t k = random_index(rng, n);
          if (k == i || k == j) k = (std::max(i, j) + 1) % n;
          if (k == i || k == j) continue;
          try_triple(i, j, k);
        }
      }
    }
  }

 private:
  // Both circles of the known radius through two points.
  void try_pair(std::size_t i, std::size_t j) {
    const double r_known = known_radius_;
    const Eigen::Vector2d half = 0.5 * (points_[j] - points_[i]);
    const double a = half.norm();
    if (a == 0.0 || a > r_known + 0.5 * kChordExcessTolerance_m) return;
    const double b = a >= r_known ? 0.0 : std::sqrt(r_known * r_known - a * a);
    const Eigen::Vector2d normal(half.y() / a, -half.x() / a);
    const Eigen::Vector2d mid = points_[i] + half;
    consider(Circle{mid + b * normal, r_known});
    consider(Circle{mid - b * normal, r_known});
  }

  void try_triple(std::size_t i, std::size_t j, std::size_t k) {
    if (const auto c = circumcircle(points_[i], points_[j], points_[k])) consider(*c);
  }

  const Eigen::Vector2d* points_;
  std::size_t count_;
  double threshold_;
  double known_radius_;  // 0 when the radius is fitted
  Eigen::Vector2d robot_;
  double inside_margin_;
  const std::optional<Eigen::Vector2d>& prior_;  // the caller's, outlives the search
  Circle best_;
  double best_cost_ = std::numeric_limits<double>::infinity();
  double best_prior_dist_ = std::numeric_limits<double>::infinity();
};

}  // namespace

Eigen::Vector2d body_to_level(const Eigen::Vector2d& body_m, double roll_rad) {
  const double c = std::cos(roll_rad);
  const double s = std::sin(roll_rad);
  return {c * body_m.x() + s * body_m.y(), -s * body_m.x() + c * body_m.y()};
}

Eigen::Vector2d level_to_body(const Eigen::Vector2d& level_m, double roll_rad) {
  return body_to_level(level_m, -roll_rad);
}

std::string_view to_string(CircleFitStatus status) {
  switch (status) {
    case CircleFitStatus::Ok:
      return "ok";
    case CircleFitStatus::TooFewPoints:
      return "too_few_points";
    case CircleFitStatus::SmallArc:
      return "small_arc";
    case CircleFitStatus::Degenerate:
      return "degenerate";
  }
  return "unknown";
}

std::vector<std::string> validate(const SweepCircleFitOptions& options) {
  std::vector<std::string> errors;
  if (options.radius_m.has_value() && !(std::isfinite(*options.radius_m) && *options.radius_m > 0.0))
    add_error(errors, "SweepCircleFitOptions", "radius_m", *options.radius_m,
              "must be finite and > 0 (or unset)");
  if (options.window_points < 3 || options.window_points > SweepCircleFitOptions::kMaxPoints)
    add_error(errors, "SweepCircleFitOptions", "window_points", options.window_points, "must be in [3, 128]");
  if (options.min_inliers < 3)
    add_error(errors, "SweepCircleFitOptions", "min_inliers", options.min_inliers, "must be >= 3");
  if (!(std::isfinite(options.inlier_threshold_m) && options.inlier_threshold_m > 0.0))
    add_error(errors, "SweepCircleFitOptions", "inlier_threshold_m", options.inlier_threshold_m,
              "must be finite and > 0");
  if (options.consensus_iterations < 1)
    add_error(errors, "SweepCircleFitOptions", "consensus_iterations", options.consensus_iterations,
              "must be >= 1");
  if (options.refine_iterations < 1)
    add_error(errors, "SweepCircleFitOptions", "refine_iterations", options.refine_iterations,
              "must be >= 1");
  if (!std::isfinite(options.inside_margin_m))
    add_error(errors, "SweepCircleFitOptions", "inside_margin_m", options.inside_margin_m, "must be finite");
  if (!(options.min_arc_deg > 0.0 && options.min_arc_deg <= 360.0))
    add_error(errors, "SweepCircleFitOptions", "min_arc_deg", options.min_arc_deg, "must be in (0, 360]");
  if (!(std::isfinite(options.residual_sigma_floor_m) && options.residual_sigma_floor_m >= 0.0))
    add_error(errors, "SweepCircleFitOptions", "residual_sigma_floor_m", options.residual_sigma_floor_m,
              "must be finite and >= 0");
  if (options.max_age_s.has_value() && !(std::isfinite(*options.max_age_s) && *options.max_age_s > 0.0))
    add_error(errors, "SweepCircleFitOptions", "max_age_s", *options.max_age_s,
              "must be finite and > 0 (or unset)");
  if (!(std::isfinite(options.drift_prior_sd_m_s) && options.drift_prior_sd_m_s > 0.0))
    add_error(errors, "SweepCircleFitOptions", "drift_prior_sd_m_s", options.drift_prior_sd_m_s,
              "must be finite and > 0");
  if (!(std::isfinite(options.vertical_drift_prior_sd_m_s) && options.vertical_drift_prior_sd_m_s > 0.0))
    add_error(errors, "SweepCircleFitOptions", "vertical_drift_prior_sd_m_s",
              options.vertical_drift_prior_sd_m_s, "must be finite and > 0");
  if (!(options.warm_start_inlier_fraction > 0.0))
    add_error(errors, "SweepCircleFitOptions", "warm_start_inlier_fraction",
              options.warm_start_inlier_fraction, "must be > 0");
  if (options.warm_start_consensus_iterations < 0)
    add_error(errors, "SweepCircleFitOptions", "warm_start_consensus_iterations",
              options.warm_start_consensus_iterations, "must be >= 0");
  return errors;
}

std::optional<AlgebraicCircle> taubin_circle_fit(const Eigen::Vector2d* points_m, const bool* use,
                                                 std::size_t count) {
  std::size_t n = 0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < count; ++i) {
    if (use != nullptr && !use[i]) continue;
    mean += points_m[i];
    ++n;
  }
  if (n < 3) return std::nullopt;
  mean /= static_cast<double>(n);
  double mxx = 0, myy = 0, mxy = 0, mxz = 0, myz = 0, mzz = 0;
  for (std::size_t i = 0; i < count; ++i) {
    if (use != nullptr && !use[i]) continue;
    const double xi = points_m[i].x() - mean.x();
    const double yi = points_m[i].y() - mean.y();
    const double zi = xi * xi + yi * yi;
    mxy += xi * yi;
    mxx += xi * xi;
    myy += yi * yi;
    mxz += xi * zi;
    myz += yi * zi;
    mzz += zi * zi;
  }
  const double inv_n = 1.0 / static_cast<double>(n);
  mxx *= inv_n;
  myy *= inv_n;
  mxy *= inv_n;
  mxz *= inv_n;
  myz *= inv_n;
  mzz *= inv_n;
  // Characteristic polynomial of Taubin's generalised eigenproblem; Newton from x = 0 finds the root
  // that gives the fit (Chernov, "Circular and Linear Regression", 2010, Taubin-Newton).
  const double mz = mxx + myy;
  const double cov_xy = mxx * myy - mxy * mxy;
  const double var_z = mzz - mz * mz;
  const double a3 = 4.0 * mz;
  const double a2 = -3.0 * mz * mz - mzz;
  const double a1 = var_z * mz + 4.0 * cov_xy * mz - mxz * mxz - myz * myz;
  const double a0 = mxz * (mxz * myy - myz * mxy) + myz * (myz * mxx - mxz * mxy) - var_z * cov_xy;
  double x = 0.0;
  double y = a0;
  for (int iter = 0; iter < 99; ++iter) {
    const double dy = a1 + x * (2.0 * a2 + 3.0 * a3 * x);
    if (dy == 0.0) break;
    const double x_new = x - y / dy;
    if (x_new == x || !std::isfinite(x_new)) break;
    const double y_new = a0 + x_new * (a1 + x_new * (a2 + x_new * a3));
    if (std::abs(y_new) >= std::abs(y)) break;
    x = x_new;
    y = y_new;
  }
  const double det = x * x - x * mz + cov_xy;
  if (!(std::abs(det) > 1e-30) || !std::isfinite(det)) return std::nullopt;
  const double cx = (mxz * (myy - x) - myz * mxy) / det / 2.0;
  const double cy = (myz * (mxx - x) - mxz * mxy) / det / 2.0;
  const double r2 = cx * cx + cy * cy + mz;
  if (!(r2 > 0.0) || !std::isfinite(cx) || !std::isfinite(cy)) return std::nullopt;
  return AlgebraicCircle{Eigen::Vector2d(cx, cy) + mean, std::sqrt(r2)};
}

SweepCircleFitter::SweepCircleFitter(const SweepCircleFitOptions& options) : options_(options) {
  const auto errors = validate(options);
  detail::throw_if_invalid(errors);
}

void SweepCircleFitter::reset() { state_ = SweepCircleFitState{}; }

bool SweepCircleFitter::add(const Eigen::Vector2d& wall_body_m, const SectionPose& pose, double t_s) {
  if (!wall_body_m.allFinite() || !pose.position_m.allFinite() || !std::isfinite(pose.roll_rad) ||
      !std::isfinite(t_s))
    return false;
  state_.ring[state_.head].level_m = pose.position_m + body_to_level(wall_body_m, pose.roll_rad);
  state_.ring[state_.head].t_s = t_s;
  state_.head = (state_.head + 1) % SweepCircleFitOptions::kMaxPoints;
  state_.count = std::min(state_.count + 1, SweepCircleFitOptions::kMaxPoints);
  ++state_.added;
  return true;
}

CircleFit SweepCircleFitter::fit(const SectionPose& now,
                                 const std::optional<Eigen::Vector2d>& prior_centre_body_m, double now_s) {
  CircleFit out;
  const std::size_t point_count = load_window(now_s);
  out.points = point_count;
  if (point_count < options_.min_inliers || !now.position_m.allFinite() || !std::isfinite(now.roll_rad))
    return out;
  const Eigen::Vector2d robot = now.position_m;
  const std::optional<Eigen::Vector2d> prior =
      prior_centre_body_m.has_value() && prior_centre_body_m->allFinite()
          ? std::optional<Eigen::Vector2d>(robot + body_to_level(*prior_centre_body_m, now.roll_rad))
          : std::nullopt;
  Circle best;
  double best_cost = 0.0;
  if (!find_consensus(point_count, robot, prior, now_s, best, best_cost)) {
    out.status = CircleFitStatus::Degenerate;
    fallback_median(point_count, out);
    return out;
  }
  Circle circle = algebraic_start(best, best_cost, point_count, robot);
  std::size_t inliers = refine_geometric(circle, point_count, out);
  Eigen::Matrix<double, 5, 5> drift_normal = Eigen::Matrix<double, 5, 5>::Zero();
  Eigen::Vector2d drift = Eigen::Vector2d::Zero();
  if (options_.estimate_drift && inliers >= options_.min_inliers && circle.centre.allFinite())
    inliers = fit_drift(circle, point_count, drift, drift_normal);
  if (!circle.centre.allFinite() || !std::isfinite(circle.radius) || !(circle.radius > 0.0) ||
      !holds_robot(circle, robot, options_.inside_margin_m)) {
    out.status = CircleFitStatus::Degenerate;
    return out;
  }
  out.inliers = inliers;
  if (inliers < options_.min_inliers) {
    out.status = CircleFitStatus::TooFewPoints;
    fallback_median(point_count, out);
    return out;
  }

  const InlierResiduals residuals = inlier_residuals(circle, point_count, out);
  const double sigma = residual_sigma(residuals);
  Eigen::Matrix2d cov_level = level_covariance(residuals, drift_normal, sigma);
  if (!cov_level.allFinite() || !(cov_level(0, 0) > 0.0) || !(cov_level(1, 1) > 0.0)) {
    out.status = CircleFitStatus::Degenerate;
    return out;
  }
  add_mirror_ambiguity(circle, point_count, residuals, sigma, robot, out, cov_level);
  to_body(now, now_s, circle, drift, cov_level, point_count, out);
  return out;
}

std::size_t SweepCircleFitter::load_window(double now_s) {
  constexpr std::size_t kCap = SweepCircleFitOptions::kMaxPoints;
  std::size_t n = 0;
  for (const std::size_t limit = std::min(state_.count, options_.window_points); n < limit; ++n) {
    const auto& sample = state_.ring[(state_.head + kCap - 1 - n) % kCap];
    if (options_.max_age_s && now_s - sample.t_s > *options_.max_age_s) break;
    points_[n] = sample.level_m;
    tau_[n] = sample.t_s - now_s;
  }
  return n;
}

bool SweepCircleFitter::find_consensus(std::size_t point_count, const Eigen::Vector2d& robot,
                                       const std::optional<Eigen::Vector2d>& prior, double now_s,
                                       Circle& best, double& best_cost) {
  const bool fixed_radius = options_.radius_m.has_value();
  const double r_known = fixed_radius ? *options_.radius_m : 0.0;
  Consensus search(points_.data(), point_count, options_.inlier_threshold_m, r_known, robot,
                   options_.inside_margin_m, prior);
  // --- Warm start: when most of the window agrees with the last fit, a few samples are enough to
  // confirm or beat it.
  bool warm = false;
  if (state_.last_fit)
    warm = search.warm_start(carried_last_fit(point_count, now_s), options_.warm_start_inlier_fraction);
  state_.last_fit.reset();  // set again in to_body when this fit succeeds
  const auto iterations = static_cast<std::size_t>(warm ? options_.warm_start_consensus_iterations
                                                        : options_.consensus_iterations);
  search.sample(fixed_radius, iterations, options_.seed ^ (state_.added * 0x9e3779b97f4a7c15ULL));
  if (!search.found()) return false;
  best = search.best();
  best_cost = search.best_cost();
  return true;
}

// The last fit carried by its drift to the window's mean time, where a static circle through the
// window's points sits.
Circle SweepCircleFitter::carried_last_fit(std::size_t point_count, double now_s) const {
  const auto& last = *state_.last_fit;
  double mean_tau_s = 0.0;
  for (std::size_t i = 0; i < point_count; ++i) mean_tau_s += tau_[i];
  mean_tau_s /= static_cast<double>(point_count);
  return Circle{last.centre_m + last.drift_m_s * (now_s + mean_tau_s - last.t_s),
                options_.radius_m.has_value() ? *options_.radius_m : last.radius_m};
}

// When the fixed-radius fit fails on a full window, the radius itself may be wrong: report the
// median distance from an algebraic free-radius fit of all points, for the caller's radius check.
void SweepCircleFitter::fallback_median(std::size_t point_count, CircleFit& out) {
  if (point_count < options_.window_points) return;
  const auto algebraic = taubin_circle_fit(points_.data(), nullptr, point_count);
  if (!algebraic) return;
  out.median_distance_m =
      sector_median_distance(points_.data(), point_count, algebraic->centre_m, angles_.data());
}

std::size_t SweepCircleFitter::select_inliers(const Circle& circle, std::size_t point_count) {
  std::size_t count = 0;
  const Annulus band(circle.radius, options_.inlier_threshold_m);
  for (std::size_t i = 0; i < point_count; ++i) {
    inlier_[i] = band.contains(points_[i] - circle.centre);
    count += inlier_[i] ? 1 : 0;
  }
  return count;
}

// --- Algebraic fit on the consensus set: the start when it beats the sample (it averages all inliers).
Circle SweepCircleFitter::algebraic_start(const Circle& best, double best_cost, std::size_t point_count,
                                          const Eigen::Vector2d& robot) {
  select_inliers(best, point_count);
  Circle circle = best;
  if (const auto algebraic = taubin_circle_fit(points_.data(), inlier_.data(), point_count)) {
    Circle taubin{algebraic->centre_m,
                  options_.radius_m.has_value() ? *options_.radius_m : algebraic->radius_m};
    if (holds_robot(taubin, robot, options_.inside_margin_m) &&
        truncated_cost(points_.data(), point_count, taubin, options_.inlier_threshold_m) < best_cost)
      circle = taubin;
  }
  return circle;
}

// --- Geometric refinement, inliers re-selected once around the refined circle.
std::size_t SweepCircleFitter::refine_geometric(Circle& circle, std::size_t point_count, CircleFit& out) {
  const bool fixed_radius = options_.radius_m.has_value();
  out.iterations =
      refine(points_.data(), inlier_.data(), point_count, fixed_radius, options_.refine_iterations, circle);
  std::size_t inliers = select_inliers(circle, point_count);
  if (inliers >= options_.min_inliers) {
    out.iterations +=
        refine(points_.data(), inlier_.data(), point_count, fixed_radius, options_.refine_iterations, circle);
    inliers = select_inliers(circle, point_count);
  }
  return inliers;
}

// --- Drift: refit with a moving centre, then work on the points moved to `now` (q_i - v tau_i); a
// second pass only when the first changed the inlier set.
std::size_t SweepCircleFitter::fit_drift(Circle& circle, std::size_t point_count, Eigen::Vector2d& drift,
                                         Eigen::Matrix<double, 5, 5>& drift_normal) {
  const bool fixed_radius = options_.radius_m.has_value();
  const double floor = std::max(options_.residual_sigma_floor_m, 1e-4);
  const Eigen::Vector2d lambda(
      (floor / options_.drift_prior_sd_m_s) * (floor / options_.drift_prior_sd_m_s),
      (floor / options_.vertical_drift_prior_sd_m_s) * (floor / options_.vertical_drift_prior_sd_m_s));
  const auto n = static_cast<std::ptrdiff_t>(point_count);
  std::size_t inliers = 0;
  std::copy(points_.begin(), points_.begin() + n, raw_.begin());
  for (int pass = 0; pass < 2; ++pass) {
    drift_normal = refine_drift(raw_.data(), tau_.data(), inlier_.data(), point_count, fixed_radius,
                                options_.refine_iterations, lambda, circle, drift);
    for (std::size_t i = 0; i < point_count; ++i) points_[i] = raw_[i] - drift * tau_[i];
    std::copy(inlier_.begin(), inlier_.begin() + n, was_inlier_.begin());
    inliers = select_inliers(circle, point_count);
    if (inliers < options_.min_inliers ||
        std::equal(inlier_.begin(), inlier_.begin() + n, was_inlier_.begin()))
      break;
  }
  return inliers;
}

// --- Residuals and arc of the final inliers, and J^T J for the covariance.
SweepCircleFitter::InlierResiduals SweepCircleFitter::inlier_residuals(const Circle& circle,
                                                                       std::size_t point_count,
                                                                       CircleFit& out) {
  // Locals, not the result's fields: the stores to directions_ could otherwise alias them.
  const Circle c = circle;
  Eigen::Matrix3d jtj = Eigen::Matrix3d::Zero();
  double rss = 0.0;
  std::size_t count = 0;
  for (std::size_t i = 0; i < point_count; ++i) {
    if (!inlier_[i]) continue;
    const Eigen::Vector2d diff = points_[i] - c.centre;
    const double dist = diff.norm();
    const double rho = dist - c.radius;
    rss += rho * rho;
    const Eigen::Vector3d j(-diff.x() / dist, -diff.y() / dist, -1.0);
    jtj += j * j.transpose();
    directions_[count++] = diff;
  }
  out.rms_m = std::sqrt(rss / static_cast<double>(count));
  const double max_gap = max_angular_gap_rad(
      count, [&](std::size_t k) { return directions_[k]; }, angle_order_.data());
  out.arc_deg = (2.0 * std::numbers::pi - max_gap) * 180.0 / std::numbers::pi;
  return {jtj, rss, count};
}

double SweepCircleFitter::residual_sigma(const InlierResiduals& res) const {
  const std::size_t params = options_.radius_m.has_value() ? 2 : 3;
  const double dof = res.count > params ? static_cast<double>(res.count - params) : 1.0;
  return std::max(std::sqrt(res.rss / dof), options_.residual_sigma_floor_m);
}

// The centre's covariance sigma^2 (J^T J)^-1 (its block), level frame.
Eigen::Matrix2d SweepCircleFitter::level_covariance(const InlierResiduals& res,
                                                    const Eigen::Matrix<double, 5, 5>& drift_normal,
                                                    double sigma) const {
  const bool fixed_radius = options_.radius_m.has_value();
  Eigen::Matrix2d cov_level;
  if (options_.estimate_drift) {
    // The centre's marginal under the drift: the normal matrix rescaled from the prior's floor sigma.
    cov_level = fixed_radius
                    ? Eigen::Matrix2d(drift_normal.topLeftCorner<4, 4>().inverse().topLeftCorner<2, 2>())
                    : Eigen::Matrix2d(drift_normal.inverse().topLeftCorner<2, 2>());
  } else if (fixed_radius) {
    cov_level = res.jtj.topLeftCorner<2, 2>().inverse();
  } else {
    cov_level = res.jtj.inverse().topLeftCorner<2, 2>();
  }
  cov_level *= sigma * sigma;
  return cov_level;
}

// --- Mirror ambiguity: reflect the centre across the inliers' principal line; if the mirror circle
// also holds the robot and fits nearly as well, the covariance must cover both (mixture MSE).
void SweepCircleFitter::add_mirror_ambiguity(const Circle& circle, std::size_t point_count,
                                             const InlierResiduals& res, double sigma,
                                             const Eigen::Vector2d& robot, CircleFit& out,
                                             Eigen::Matrix2d& cov_level) const {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < point_count; ++i)
    if (inlier_[i]) mean += points_[i];
  mean /= static_cast<double>(res.count);
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < point_count; ++i)
    if (inlier_[i]) scatter += (points_[i] - mean) * (points_[i] - mean).transpose();
  // Principal direction of a symmetric 2x2 in closed form.
  const double angle = 0.5 * std::atan2(2.0 * scatter(0, 1), scatter(0, 0) - scatter(1, 1));
  const Eigen::Vector2d axis(std::cos(angle), std::sin(angle));
  const Eigen::Vector2d v = circle.centre - mean;
  Circle mirror{mean + 2.0 * v.dot(axis) * axis - v, circle.radius};
  // A wide arc puts the inliers' mean near the centre, and its mirror on top of it: one hypothesis.
  if (!holds_robot(mirror, robot, options_.inside_margin_m) ||
      !((mirror.centre - circle.centre).norm() > options_.inlier_threshold_m))
    return;
  double rss_mirror = 0.0;
  for (std::size_t i = 0; i < point_count; ++i) {
    if (!inlier_[i]) continue;
    const double rho = (points_[i] - mirror.centre).norm() - mirror.radius;
    rss_mirror += rho * rho;
  }
  const double log_ratio = std::min((rss_mirror - res.rss) / (2.0 * sigma * sigma), 700.0);
  out.mirror_probability = 1.0 / (1.0 + std::exp(log_ratio));
  const Eigen::Vector2d d = mirror.centre - circle.centre;
  cov_level += out.mirror_probability * (d * d.transpose());
}

// To the body frame at `now`: body = R^T level, so C_body = R^T C R with R the roll rotation.
void SweepCircleFitter::to_body(const SectionPose& now, double now_s, const Circle& circle,
                                const Eigen::Vector2d& drift, const Eigen::Matrix2d& cov_level,
                                std::size_t point_count, CircleFit& out) {
  Eigen::Matrix2d rot;
  rot.col(0) = body_to_level(Eigen::Vector2d::UnitX(), now.roll_rad);
  rot.col(1) = body_to_level(Eigen::Vector2d::UnitY(), now.roll_rad);
  out.centre_body_m = level_to_body(circle.centre - now.position_m, now.roll_rad);
  out.radius_m = circle.radius;
  out.covariance_m2 = rot.transpose() * cov_level * rot;
  out.drift_m_s = level_to_body(drift, now.roll_rad);
  out.median_distance_m = sector_median_distance(points_.data(), point_count, circle.centre, angles_.data());
  out.status = out.arc_deg < options_.min_arc_deg ? CircleFitStatus::SmallArc : CircleFitStatus::Ok;
  if (options_.warm_start_inlier_fraction <= 1.0)
    state_.last_fit = SweepCircleFitState::LastFit{circle.centre, drift, circle.radius, now_s};
}

}  // namespace pipescan::core
