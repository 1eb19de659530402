// The sections' offline centre: on an oval wall the smoother finds the vehicle's true offset where a
// track that assumes a circle is pulled toward the long axis; every ping comes out once, in order,
// after a turn of look-ahead; the depth sensor carries the vertical motion; lag 0 passes through.
#include "pipescan/core/inspect/centre_smoother.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <numbers>
#include <vector>

#include "pipescan/core/centre/sweep_circle_fit.h"

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kStep = 2.0 * kPi / 40.0;  // 10 gradians
constexpr double kRate_hz = 15.0;
constexpr double kSpeed_m_s = 0.2;

struct World {
  double semi_x_m = 0.23, semi_z_m = 0.23;  // the wall: an ellipse about the pipe axis
  double wander_m = 0.03, wander_period_s = 9.0;
  double heave_m = 0.0, heave_period_s = 5.0;  // vertical motion, seen by the depth sensor
  double step_rad = kStep;
  // The pipe centre relative to the vehicle (level frame, no roll) at time t.
  Eigen::Vector2d centre(double t) const {
    return {wander_m * std::sin(2.0 * kPi * t / wander_period_s),
            0.5 * wander_m * std::cos(2.0 * kPi * t / (1.3 * wander_period_s)) +
                heave_m * std::sin(2.0 * kPi * t / heave_period_s)};
  }
  // Where the beam from the vehicle along clock angle theta meets the wall.
  Eigen::Vector2d wall(double theta, const Eigen::Vector2d& c) const {
    const Eigen::Vector2d u(std::sin(theta), std::cos(theta));
    const double a = u.x() * u.x() / (semi_x_m * semi_x_m) + u.y() * u.y() / (semi_z_m * semi_z_m);
    const double b = -2.0 * (u.x() * c.x() / (semi_x_m * semi_x_m) + u.y() * c.y() / (semi_z_m * semi_z_m));
    const double k = c.x() * c.x() / (semi_x_m * semi_x_m) + c.y() * c.y() / (semi_z_m * semi_z_m) - 1.0;
    return u * ((-b + std::sqrt(b * b - 4.0 * a * k)) / (2.0 * a));
  }
  SectionPing ping(int k) const {
    SectionPing p;
    p.t_s = k / kRate_hz;
    p.station_m = kSpeed_m_s * p.t_s;
    const double theta = std::remainder(k * step_rad, 2.0 * kPi);
    p.beam_clock_body_rad = theta;
    const Eigen::Vector2d c = centre(p.t_s);
    p.wall_body_m = wall(theta, c);
    p.centre_body_m = Eigen::Vector2d(0.05, -0.05);  // a causal track far off: only the start uses it
    p.depth_m = 10.0 + c.y();                        // deeper below the axis as the centre rises above
    return p;
  }
};

std::vector<SectionPing> run(CentreSmoother& s, const World& w, int pings,
                             std::vector<int>* ready_at = nullptr) {
  std::vector<SectionPing> out;
  for (int k = 0; k < pings; ++k) {
    const std::size_t n = s.add(w.ping(k));
    for (std::size_t i = 0; i < n; ++i) out.push_back(s.ready(i));
    if (ready_at) ready_at->push_back(static_cast<int>(n));
  }
  const std::size_t n = s.finish();
  for (std::size_t i = 0; i < n; ++i) out.push_back(s.ready(i));
  return out;
}

// Largest |estimate - truth| after the first two turns and before the last (no look-ahead there), m.
double worst_error_m(const World& w, const std::vector<SectionPing>& out, int axis) {
  double worst = 0.0;
  for (std::size_t k = 80; k + 40 < out.size(); ++k)
    worst = std::max(worst, std::abs((*out[k].centre_body_m)(axis)-w.centre(out[k].t_s)(axis)));
  return worst;
}

TEST(CentreSmoother, OnAnOvalWallTheCentreIsTheVehiclesAndNotPulledToTheLongAxis) {
  World w;
  w.semi_x_m = 0.23 * 1.12;  // the 12 % oval: a circle-based track swings by centimetres
  w.semi_z_m = 0.23 * 0.88;
  CentreSmoother s;
  const auto out = run(s, w, 900);
  ASSERT_EQ(out.size(), 900u);
  EXPECT_LT(worst_error_m(w, out, 0), 0.004);
  EXPECT_LT(worst_error_m(w, out, 1), 0.004);
}

TEST(CentreSmoother, InARoundPipeTheWanderIsFollowedToAFewMillimetres) {
  const World w;
  CentreSmoother s;
  const auto out = run(s, w, 900);
  EXPECT_LT(worst_error_m(w, out, 0), 0.003);
  EXPECT_LT(worst_error_m(w, out, 1), 0.003);
}

TEST(CentreSmoother, TheDepthCarriesTheVerticalMotionTheSlowSweepCannotSee) {
  World w;
  w.step_rad = 2.0 * kPi / 200.0;  // 2 gradians: a turn every 13 s, longer than the 5 s heave
  w.heave_m = 0.03;
  w.wander_m = 0.0;
  CentreSmoother s;
  const auto out = run(s, w, 1200);
  EXPECT_LT(worst_error_m(w, out, 1), 0.003);
}

TEST(CentreSmoother, EveryPingComesOutOnceInOrderAfterATurnOfLookAhead) {
  const World w;
  CentreSmoother s;
  std::vector<int> ready_at;
  const auto out = run(s, w, 300, &ready_at);
  ASSERT_EQ(out.size(), 300u);
  for (int k = 0; k < 300; ++k) EXPECT_EQ(out[k].t_s, w.ping(k).t_s) << k;
  int emitted = 0;
  for (int k = 0; k < 300; ++k) {
    emitted += ready_at[k];
    EXPECT_LE(emitted, std::max(0, k - 40 + 1)) << k;  // ping j waits for a turn: 40 pings
  }
  EXPECT_GT(emitted, 200);  // most came out before finish()
}

TEST(CentreSmoother, LagZeroPassesTheCausalCentreThrough) {
  const World w;
  CentreSmootherOptions o;
  o.lag_rad = 0.0;
  CentreSmoother s(o);
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(s.add(w.ping(k)), 1u);
    EXPECT_EQ(*s.ready(0).centre_body_m, *w.ping(k).centre_body_m);
  }
  EXPECT_EQ(s.finish(), 0u);
}

TEST(CentreSmoother, PingsBeforeTheFirstWallPointKeepTheirOwnCentre) {
  const World w;
  CentreSmoother s;
  std::vector<SectionPing> out;
  for (int k = 0; k < 200; ++k) {
    SectionPing p = w.ping(k);
    if (k < 5) p.wall_body_m.reset();
    const std::size_t n = s.add(p);
    for (std::size_t i = 0; i < n; ++i) out.push_back(s.ready(i));
  }
  ASSERT_GT(out.size(), 6u);
  EXPECT_EQ(*out[0].centre_body_m, *w.ping(0).centre_body_m);
  EXPECT_NE(*out[5].centre_body_m, *w.ping(5).centre_body_m);
}

TEST(CentreSmoother, RestoredStateContinuesIdentically) {
  const World w;
  CentreSmoother a, b;
  for (int k = 0; k < 70; ++k) a.add(w.ping(k));
  b.restore(a.state());
  for (int k = 70; k < 200; ++k) {
    const std::size_t n = a.add(w.ping(k));
    ASSERT_EQ(b.add(w.ping(k)), n);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(*a.ready(i).centre_body_m, *b.ready(i).centre_body_m);
  }
}

// The smoothed centre states its own uncertainty: the truth lies within 2 sigma nearly everywhere; a
// slow sweep (the wall seen sideways less often) is less sure than a quick one, and the depth sensor
// makes the vertical offset surer.
struct CentreSpread {
  double covered = 0.0;  // share of pings with |error x| <= 2 sigma
  double mean_sd_x_m = 0.0, mean_sd_z_m = 0.0;
};

CentreSpread spread(const World& w, bool with_depth) {
  CentreSmoother s;
  std::vector<SectionPing> out;
  for (int k = 0; k < 2000; ++k) {
    SectionPing p = w.ping(k);
    if (!with_depth) p.depth_m.reset();
    const std::size_t n = s.add(p);
    for (std::size_t i = 0; i < n; ++i) out.push_back(s.ready(i));
  }
  CentreSpread r;
  int counted = 0;
  for (std::size_t k = 400; k < out.size(); ++k, ++counted) {
    const Eigen::Matrix2d& p = out[k].centre_cov_level_m2;
    EXPECT_GT(p.determinant(), 0.0) << k;
    const double error = (*out[k].centre_body_m - w.centre(out[k].t_s)).x();
    r.covered += std::abs(error) <= 2.0 * std::sqrt(p(0, 0));
    r.mean_sd_x_m += std::sqrt(p(0, 0));
    r.mean_sd_z_m += std::sqrt(p(1, 1));
  }
  r.covered /= counted;
  r.mean_sd_x_m /= counted;
  r.mean_sd_z_m /= counted;
  return r;
}

TEST(CentreSmoother, TheCentreCovarianceCoversTheTruthAndGrowsWithASlowerSweep) {
  World quick, slow;
  slow.step_rad = 2.0 * kPi / 200.0;  // 2 gradians: a turn every 13 s, longer than the 9 s wander
  const CentreSpread q = spread(quick, true), s = spread(slow, true), blind = spread(slow, false);
  EXPECT_GT(q.covered, 0.9);
  EXPECT_GT(s.covered, 0.9);
  EXPECT_GT(blind.covered, 0.9);
  EXPECT_GT(s.mean_sd_x_m, 1.5 * q.mean_sd_x_m);
  EXPECT_LT(s.mean_sd_z_m, 0.8 * blind.mean_sd_z_m);
}

// With the IMU's acceleration (here exact, with a constant bias, and trusted so) the lateral wander
// between the side looks of a slow sweep is followed: the error is a fraction of the wander model's.
TEST(CentreSmoother, TheImuCarriesTheLateralWanderBetweenTheSideLooks) {
  World w;
  w.step_rad = 2.0 * kPi / 100.0;  // 4 gradians at 15 Hz: a turn every 6.7 s
  w.wander_period_s = 4.0;
  const Eigen::Vector2d bias(0.02, -0.03);  // m/s^2, estimated on the way
  auto worst = [&](bool with_imu) {
    CentreSmootherOptions o;
    o.use_accel = with_imu;
    o.accel_noise_m_s2 = 0.005;  // an exact IMU: trusted as a good one
    CentreSmoother s(o);
    std::vector<SectionPing> out;
    for (int k = 0; k < 1500; ++k) {
      SectionPing p = w.ping(k);
      const double dt = 1.0 / kRate_hz;
      // The vehicle's mean acceleration over the last interval: minus the offset's velocity change.
      const Eigen::Vector2d dv = (w.centre(p.t_s + 1e-3) - w.centre(p.t_s - 1e-3)) / 2e-3 -
                                 (w.centre(p.t_s - dt + 1e-3) - w.centre(p.t_s - dt - 1e-3)) / 2e-3;
      p.accel_level_m_s2 = -dv / dt + bias;
      const std::size_t n = s.add(p);
      for (std::size_t i = 0; i < n; ++i) out.push_back(s.ready(i));
    }
    // After three turns (the bias learnt) and before the last (no look-ahead there).
    double worst_m = 0.0;
    for (std::size_t k = 300; k + 100 < out.size(); ++k)
      worst_m = std::max(worst_m, std::abs((*out[k].centre_body_m - w.centre(out[k].t_s)).x()));
    return worst_m;
  };
  const double without = worst(false), with = worst(true);
  EXPECT_LT(with, 0.006) << "without " << without;
  EXPECT_LT(with, 0.3 * without);
}

TEST(CentreSmoother, RefusesALagOverTwoTurnsAndNonPositiveNoise) {
  CentreSmootherOptions o;
  o.lag_rad = 13.0;
  EXPECT_THROW(CentreSmoother{o}, std::invalid_argument);
  o = {};
  o.range_sd_m = 0.0;
  EXPECT_THROW(CentreSmoother{o}, std::invalid_argument);
  o = {};
  o.wander_period_s = std::nan("");
  EXPECT_FALSE(validate(o).empty());
  EXPECT_TRUE(validate(CentreSmootherOptions{}).empty());
}

}  // namespace
}  // namespace pipescan::core
