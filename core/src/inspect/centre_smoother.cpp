#include "pipescan/core/inspect/centre_smoother.h"

#include <array>
#include <cmath>
#include <numbers>

#include "pipescan/core/centre/sweep_circle_fit.h"  // body_to_level, level_to_body
#include "pipescan/core/options_check.h"

namespace pipescan::core {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Rotations are sums of float steps: a ping exactly a lag away must count as ready.
constexpr double kRotationTolerance_rad = 1e-9;
// A wall point this close to the centre estimate has no direction to update along.
constexpr double kMinRadius_m = 1e-6;
// Pings come out in blocks of this fraction of the lag: the backward pass then runs over
// (1 + fraction) / fraction pings per ping out.
constexpr double kBlockFraction = 0.5;
// State indices: offset (x, z), its velocity, the IMU's bias, the previous ping's velocity, axis depth,
// mean radius, then (cos, sin) of orders 2... The first kMotion move with time, the rest with station.
constexpr int kCx = 0, kCz = 1, kVx = 2, kVz = 3, kBx = 4, kBz = 5, kPx = 6, kPz = 7;
constexpr int kAxisDepth = 8, kRadius = 9, kShape = 10;
constexpr int kMotion = 8;
static_assert(kCz == kCx + 1 && kVz == kVx + 1 && kBz == kBx + 1 && kPz == kPx + 1,
              "the loops over the two axes step by one");
// One axis's motion states, in the order of MotionStep's matrices.
constexpr int axis_index(int axis, int k) { return std::array{kCx, kVx, kBx, kPx}[k] + axis; }
using MotionMatrix = Eigen::Matrix<double, kMotion, kMotion>;

bool finite_point(const SectionPing& p) {
  return p.wall_body_m && p.wall_body_m->allFinite() && std::isfinite(p.roll_rad);
}

// The wander's damping ratio, and the longest sub-step of its integration: in time (s) and in phase
// (w h, rad), so that any period integrates accurately.
constexpr double kDamping = 0.7071067811865476;
constexpr double kSubStep_s = 0.05;
constexpr double kMaxPhaseStep_rad = 0.05;
// Beyond this many periods a gap has forgotten its start: the step is the stationary one.
constexpr double kMemoryPeriods = 3.0;

bool finite_depth(const SectionPing& p) { return p.depth_m && std::isfinite(*p.depth_m); }

// The pipe centre relative to the body origin, level frame.
Eigen::Vector2d offset(const SmootherVector& x) { return {x(kCx), x(kCz)}; }

// One axis's step on (offset, velocity, bias, previous velocity).
struct MotionStep {
  Eigen::Matrix4d transition = Eigen::Matrix4d::Identity();
  Eigen::Matrix4d noise = Eigen::Matrix4d::Zero();
};

struct OscillatorStep {
  Eigen::Matrix2d transition = Eigen::Matrix2d::Identity();  // (offset, velocity)
  Eigen::Matrix2d noise = Eigen::Matrix2d::Zero();
};

// c'' = -w^2 c - 2 zeta w c' + white noise (stationary sd `sd`), integrated over dt by symplectic
// Euler sub-steps: cheap, and exact enough at w h <= kMaxPhaseStep_rad.
OscillatorStep oscillator_step(double dt, double period_s, double sd) {
  const double w = 2.0 * std::numbers::pi / period_s;
  const double q = 4.0 * kDamping * w * w * w * sd * sd;  // noise density giving the stationary sd
  const double span = std::min(dt, kMemoryPeriods * period_s);
  const double longest = std::min(kSubStep_s, kMaxPhaseStep_rad / w);
  const int steps = std::max(1, static_cast<int>(std::ceil(span / longest)));
  const double h = span / steps;
  Eigen::Matrix2d sub;
  sub << 1.0 - w * w * h * h, h * (1.0 - 2.0 * kDamping * w * h), -w * w * h, 1.0 - 2.0 * kDamping * w * h;
  OscillatorStep out;
  for (int i = 0; i < steps; ++i) {
    out.transition = sub * out.transition;
    out.noise = sub * out.noise * sub.transpose();
    out.noise(1, 1) += q * h;
  }
  return out;
}

// The offset a damped oscillator (the wander model), the bias a random walk, and the velocity kept
// as the next step's previous one (the IMU measures the change between the two).
MotionStep motion_step(const CentreSmootherOptions& o, double dt_s) {
  MotionStep m;
  const OscillatorStep wander = oscillator_step(dt_s, o.wander_period_s, o.offset_sd_m);
  m.transition.topLeftCorner<2, 2>() = wander.transition;
  m.transition.row(3).setZero();
  m.transition(3, 1) = 1.0;
  m.noise.topLeftCorner<2, 2>() = wander.noise;
  m.noise(2, 2) = o.accel_bias_walk_m_s2 * o.accel_bias_walk_m_s2 * dt_s;
  return m;
}

}  // namespace

std::vector<std::string> validate(const CentreSmootherOptions& o) {
  detail::OptionsCheck check("CentreSmootherOptions");
  check.rule("lag_rad", o.lag_rad, o.lag_rad >= 0.0 && o.lag_rad <= 2.0 * kTwoPi, "in [0, 4 pi]");
  const auto positive = [&](const char* name, double v) {
    check.rule(name, v, std::isfinite(v) && v > 0.0, "finite and > 0");
  };
  positive("range_sd_m", o.range_sd_m);
  positive("offset_sd_m", o.offset_sd_m);
  positive("wander_period_s", o.wander_period_s);
  positive("depth_sd_m", o.depth_sd_m);
  positive("axis_depth_walk_m", o.axis_depth_walk_m);
  positive("radius_walk_m", o.radius_walk_m);
  positive("shape_walk_m", o.shape_walk_m);
  positive("gate_sigmas", o.gate_sigmas);
  positive("initial_sd_m", o.initial_sd_m);
  positive("accel_noise_m_s2", o.accel_noise_m_s2);
  positive("accel_bias_sd_m_s2", o.accel_bias_sd_m_s2);
  positive("accel_bias_walk_m_s2", o.accel_bias_walk_m_s2);
  return check.messages();
}

CentreSmoother::CentreSmoother(const CentreSmootherOptions& options) : options_(options) {
  detail::throw_if_invalid(validate(options_));
}

std::size_t CentreSmoother::index(std::size_t k) const {
  constexpr std::size_t kCap = CentreSmootherState::kCapacity;
  return (state_.head + kCap - state_.count + k) % kCap;
}

// The first wall point: offset from the causal track (else 0), radius from the point, wide priors.
void CentreSmoother::start(SmootherEntry& e) {
  const SectionPing& p = e.ping;
  SmootherVector& x = e.predicted;
  x.setZero();
  if (p.centre_body_m && p.centre_body_m->allFinite()) {
    const Eigen::Vector2d c = body_to_level(*p.centre_body_m, p.roll_rad);
    x(kCx) = c.x();
    x(kCz) = c.y();
  }
  // Vehicle depth = axis depth + the centre's height above the body.
  if (finite_depth(p)) x(kAxisDepth) = *p.depth_m - x(kCz);
  x(kRadius) = (body_to_level(*p.wall_body_m, p.roll_rad) - offset(x)).norm();
  e.predicted_cov = SmootherMatrix::Identity() * (options_.initial_sd_m * options_.initial_sd_m);
  for (const int b : {kBx, kBz})
    e.predicted_cov(b, b) = options_.accel_bias_sd_m_s2 * options_.accel_bias_sd_m_s2;
  e.wander.setIdentity();
  e.started = state_.started = true;
}

// The motion states moved by time, the wall states as random walks in station: the newest posterior
// moved to `to`'s time. Only the motion block of the transition is not identity.
void CentreSmoother::predict(SmootherEntry& to, double dt_s, double ds_m) {
  const MotionStep step = motion_step(options_, dt_s);
  MotionMatrix a = MotionMatrix::Zero(), q = MotionMatrix::Zero();
  for (int axis = 0; axis < 2; ++axis)
    for (int i = 0; i < 4; ++i)
      for (int j = 0; j < 4; ++j) {
        a(axis_index(axis, i), axis_index(axis, j)) = step.transition(i, j);
        q(axis_index(axis, i), axis_index(axis, j)) = step.noise(i, j);
      }
  constexpr int kRest = kSmootherStates - kMotion;
  const SmootherMatrix& pf = state_.covariance;
  SmootherMatrix& pp = to.predicted_cov;
  pp = pf;
  const MotionMatrix top = a * pf.topLeftCorner<kMotion, kMotion>() * a.transpose() + q;
  pp.topLeftCorner<kMotion, kMotion>() = 0.5 * (top + top.transpose());
  pp.topRightCorner<kMotion, kRest>() = a * pf.topRightCorner<kMotion, kRest>();
  pp.bottomLeftCorner<kRest, kMotion>() = pp.topRightCorner<kMotion, kRest>().transpose();
  pp(kAxisDepth, kAxisDepth) += options_.axis_depth_walk_m * options_.axis_depth_walk_m * ds_m;
  pp(kRadius, kRadius) += options_.radius_walk_m * options_.radius_walk_m * ds_m;
  for (int i = kShape; i < kSmootherStates; ++i)
    pp(i, i) += options_.shape_walk_m * options_.shape_walk_m * ds_m;
  to.predicted = state_.mean;
  to.predicted.head<kMotion>() = a * state_.mean.head<kMotion>();
  to.wander = step.transition.topLeftCorner<2, 2>();
}

// The IMU's velocity change since the previous ping: the pipe centre stays, so the offset's velocity
// changes by minus the vehicle's, v - v_previous - b dt = -u dt.
void CentreSmoother::update_accel(SmootherEntry& e, double dt_s) {
  const Eigen::Vector2d& u = *e.ping.accel_level_m_s2;
  const double noise = options_.accel_noise_m_s2 * options_.accel_noise_m_s2 * dt_s;
  for (int axis = 0; axis < 2; ++axis) {
    SmootherVector h = SmootherVector::Zero();
    h(kVx + axis) = 1.0;
    h(kPx + axis) = -1.0;
    h(kBx + axis) = -dt_s;
    const double predicted =
        state_.mean(kVx + axis) - state_.mean(kPx + axis) - dt_s * state_.mean(kBx + axis);
    apply(e, h, -u(axis) * dt_s - predicted, noise);
  }
}

void CentreSmoother::apply(SmootherEntry& e, const SmootherVector& h, double innovation, double noise_var) {
  SmootherMatrix& pm = state_.covariance;
  const SmootherVector ph = pm * h;
  const double s_total = h.dot(ph) + noise_var;
  SmootherUpdate& u = e.updates[static_cast<std::size_t>(e.update_count++)];
  u.jacobian = h;
  u.gain = ph / s_total;
  u.weighted_innovation = innovation / s_total;
  u.inverse_s = 1.0 / s_total;
  state_.mean += u.gain * innovation;
  const SmootherVector g = ph / std::sqrt(s_total);  // g g' is symmetric to the last bit
  pm.noalias() -= g * g.transpose();
}

// Vehicle depth = axis depth + the centre's height above the body.
void CentreSmoother::update_depth(SmootherEntry& e) {
  SmootherVector h = SmootherVector::Zero();
  h(kAxisDepth) = h(kCz) = 1.0;
  const double innovation = *e.ping.depth_m - state_.mean(kAxisDepth) - state_.mean(kCz);
  apply(e, h, innovation, options_.depth_sd_m * options_.depth_sd_m);
}

// One wall point against ||q - c|| = R(clock), R = radius + sum of orders 2..5; Huber-weighted.
void CentreSmoother::update_wall(SmootherEntry& e) {
  const SmootherVector& x = state_.mean;
  const Eigen::Vector2d p = body_to_level(*e.ping.wall_body_m, e.ping.roll_rad) - offset(x);
  const double rho = p.norm();
  if (rho < kMinRadius_m) return;
  const double sin1 = p.x() / rho, cos1 = p.y() / rho;  // clock angle: x = sin, z = cos
  SmootherVector h = SmootherVector::Zero();
  h(kCx) = -sin1;
  h(kCz) = -cos1;
  h(kRadius) = -1.0;
  double wall = x(kRadius), c = cos1, s = sin1;
  for (int i = kShape; i < kSmootherStates; i += 2) {
    const double cn = c * cos1 - s * sin1, sn = s * cos1 + c * sin1;
    c = cn;
    s = sn;
    h(i) = -c;
    h(i + 1) = -s;
    wall += x(i) * c + x(i + 1) * s;
  }
  const double innovation = wall - rho;
  double noise = options_.range_sd_m * options_.range_sd_m;
  const double z = std::abs(innovation) / std::sqrt(h.dot(state_.covariance * h) + noise);
  if (z > options_.gate_sigmas) noise *= z / options_.gate_sigmas;  // Huber: weight gate / z
  apply(e, h, innovation, noise);
}

// Modified Bryson-Frazier: the adjoint (and its information matrix) run back from the newest ping
// (0 there), through each measurement and transition; the smoothed state is the prior plus its
// covariance times the adjoint, the smoothed covariance the prior's less P Lambda P.
std::size_t CentreSmoother::release(std::size_t n, std::size_t at) {
  SmootherVector adjoint = SmootherVector::Zero();
  SmootherMatrix information = SmootherMatrix::Zero();
  for (std::size_t k = state_.count; k-- > 0;) {
    const SmootherEntry& e = entry(k);
    if (!e.started) {
      adjoint.setZero();
      information.setZero();
      continue;
    }
    for (int i = e.update_count; i-- > 0;) {
      const SmootherUpdate& u = e.updates[static_cast<std::size_t>(i)];
      adjoint += u.jacobian * (u.weighted_innovation - u.gain.dot(adjoint));
      back_through_update(u, information);
    }
    if (k < n) {
      smoothed_[k] = e.predicted + e.predicted_cov * adjoint;
      const Eigen::Matrix<double, 2, kSmootherStates> rows = e.predicted_cov.topRows<2>();
      const Eigen::Matrix2d cov =
          e.predicted_cov.topLeftCorner<2, 2>() - rows * information * rows.transpose();
      smoothed_cov_[k] = 0.5 * (cov + cov.transpose());
    }
    back_through_transition(e.wander, adjoint, information);
  }
  for (std::size_t k = 0; k < n; ++k) {
    const SmootherEntry& e = entry(k);
    SectionPing& out = out_[at + k];
    out = e.ping;
    if (!e.started) continue;
    out.centre_body_m = level_to_body(offset(smoothed_[k]), e.ping.roll_rad);
    out.centre_cov_level_m2 = smoothed_cov_[k];
  }
  state_.count -= n;
  return at + n;
}

// Lambda <- (I - K h')' Lambda (I - K h') + h h' / S, expanded: Lambda - h v' - v h' + (K'v + 1/S) h h'
// with v = Lambda K. h has few nonzeros (2 for the depth, 3 for the IMU, 11 for a wall point): only
// their rows and columns change.
void CentreSmoother::back_through_update(const SmootherUpdate& u, SmootherMatrix& information) {
  const SmootherVector lk = information * u.gain;
  const double c = u.gain.dot(lk) + u.inverse_s;
  std::array<int, kSmootherStates> nonzero{};
  int count = 0;
  for (int i = 0; i < kSmootherStates; ++i)
    if (u.jacobian(i) != 0.0) nonzero[static_cast<std::size_t>(count++)] = i;
  for (int a = 0; a < count; ++a) {
    const int i = nonzero[static_cast<std::size_t>(a)];
    const double hi = u.jacobian(i);
    information.row(i) -= hi * lk.transpose();
    information.col(i) -= hi * lk;
  }
  for (int a = 0; a < count; ++a)
    for (int b = 0; b < count; ++b) {
      const int i = nonzero[static_cast<std::size_t>(a)], j = nonzero[static_cast<std::size_t>(b)];
      information(i, j) += c * u.jacobian(i) * u.jacobian(j);
    }
}

// adjoint <- F' adjoint, Lambda <- F' Lambda F. Per axis F (motion_step) mixes offset and velocity by
// the wander's 2 x 2 t, keeps the bias, and copies the velocity into the previous one: with columns c,
// v, b, p, (X F) is (t00 X_c + t10 X_v, t01 X_c + t11 X_v + X_p, X_b, 0).
void CentreSmoother::back_through_transition(const Eigen::Matrix2d& t, SmootherVector& adjoint,
                                             SmootherMatrix& information) {
  for (int axis = 0; axis < 2; ++axis) {
    const int c = kCx + axis, v = kVx + axis, p = kPx + axis;
    const double lc = adjoint(c), lv = adjoint(v);
    adjoint(c) = t(0, 0) * lc + t(1, 0) * lv;
    adjoint(v) = t(0, 1) * lc + t(1, 1) * lv + adjoint(p);
    adjoint(p) = 0.0;
    const SmootherVector col_c = information.col(c), col_v = information.col(v);
    information.col(c) = t(0, 0) * col_c + t(1, 0) * col_v;
    information.col(v) = t(0, 1) * col_c + t(1, 1) * col_v + information.col(p);
    information.col(p).setZero();
    const Eigen::Matrix<double, 1, kSmootherStates> row_c = information.row(c), row_v = information.row(v);
    information.row(c) = t(0, 0) * row_c + t(1, 0) * row_v;
    information.row(v) = t(0, 1) * row_c + t(1, 1) * row_v + information.row(p);
    information.row(p).setZero();
  }
}

std::size_t CentreSmoother::add(const SectionPing& ping) {
  constexpr std::size_t kCap = CentreSmootherState::kCapacity;
  if (options_.lag_rad <= 0.0) {
    out_[0] = ping;
    return 1;
  }
  // A stalled head fills the ring: the oldest then goes with the look-ahead there is.
  const std::size_t stalled = state_.count == kCap ? release(1, 0) : 0;
  if (state_.last_clock_rad)
    state_.cumulative_rad +=
        std::abs(std::remainder(ping.beam_clock_body_rad - *state_.last_clock_rad, kTwoPi));
  state_.last_clock_rad = ping.beam_clock_body_rad;
  SmootherEntry& e = state_.ring[state_.head];
  e.ping = ping;
  e.rotation_rad = state_.cumulative_rad;
  e.started = false;
  e.update_count = 0;
  double dt_s = 0.0;
  if (state_.started && state_.count > 0) {
    const SectionPing& previous = entry(state_.count - 1).ping;
    dt_s = std::max(0.0, ping.t_s - previous.t_s);
    predict(e, dt_s, std::abs(ping.station_m - previous.station_m));
    e.started = true;
  } else if (!state_.started && finite_point(ping)) {
    start(e);
  }
  state_.head = (state_.head + 1) % kCap;
  ++state_.count;
  if (e.started) {
    state_.mean = e.predicted;
    state_.covariance = e.predicted_cov;
    if (finite_depth(ping)) update_depth(e);
    if (finite_point(ping)) update_wall(e);
    if (options_.use_accel && dt_s > 0.0 && ping.accel_level_m_s2 && ping.accel_level_m_s2->allFinite())
      update_accel(e, dt_s);
  }
  // Out in blocks: once the oldest has seen lag + a block, every ping that has seen the lag.
  const double lag = options_.lag_rad - kRotationTolerance_rad;
  if (state_.cumulative_rad - entry(0).rotation_rad < lag * (1.0 + kBlockFraction)) return stalled;
  std::size_t n = 0;
  while (n < state_.count && state_.cumulative_rad - entry(n).rotation_rad >= lag) ++n;
  return release(n, stalled);
}

std::size_t CentreSmoother::finish() {
  if (options_.lag_rad <= 0.0 || state_.count == 0) return 0;
  state_.started = false;  // pings after the end start a new track
  return release(state_.count, 0);
}

}  // namespace pipescan::core
