// The sections' offline centre: a turn's mean of the centre track cancels what repeats with the sweep
// (here the 2nd and 3rd harmonics an oval pulls into the track) and keeps the vehicle's slow drift;
// every ping comes out once, in order, half a turn late; 0 passes the causal centre through.
#include "pipescan/core/inspect/centre_smoother.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

namespace pipescan::core {
namespace {

constexpr double kStep = 2.0 * std::numbers::pi / 40.0;  // 10 gradians
const CentreSmootherOptions kTurn{2.0 * std::numbers::pi};

SectionPing ping(int k) {
  SectionPing p;
  p.t_s = k / 15.0;
  p.station_m = 0.02 * k;
  p.beam_clock_body_rad = std::remainder(k * kStep, 2.0 * std::numbers::pi);
  p.wall_body_m = Eigen::Vector2d(0.2 * std::cos(k * kStep), 0.2 * std::sin(k * kStep));
  const double drift = 0.001 * k;  // the vehicle: 1 mm a ping, straight
  const double theta = k * kStep;
  p.centre_body_m = Eigen::Vector2d(drift + 0.01 * std::cos(2 * theta), -drift + 0.008 * std::sin(3 * theta));
  return p;
}

std::vector<SectionPing> run(CentreSmoother& s, int pings, std::vector<int>* ready_at = nullptr) {
  std::vector<SectionPing> out;
  for (int k = 0; k < pings; ++k) {
    const std::size_t n = s.add(ping(k));
    for (std::size_t i = 0; i < n; ++i) out.push_back(s.ready(i));
    if (ready_at) ready_at->push_back(static_cast<int>(n));
  }
  const std::size_t n = s.finish();
  for (std::size_t i = 0; i < n; ++i) out.push_back(s.ready(i));
  return out;
}

TEST(CentreSmoother, ATurnsMeanCancelsTheSweepHarmonicsAndKeepsTheDrift) {
  CentreSmoother s(kTurn);
  const auto out = run(s, 200);
  ASSERT_EQ(out.size(), 200u);
  for (int k = 20; k < 180; ++k) {            // a full turn either side
    const double drift = 0.001 * k - 0.0005;  // the mean of the half-open window [k - 20, k + 20)
    EXPECT_NEAR(out[k].centre_body_m->x(), drift, 1e-12) << k;
    EXPECT_NEAR(out[k].centre_body_m->y(), -drift, 1e-12) << k;
    EXPECT_EQ(out[k].t_s, ping(k).t_s);
    EXPECT_EQ(out[k].station_m, ping(k).station_m);
    EXPECT_EQ(*out[k].wall_body_m, *ping(k).wall_body_m);
  }
}

TEST(CentreSmoother, PingsComeOutHalfATurnLateAndAllOfThemAtTheEnd) {
  CentreSmoother s(kTurn);
  std::vector<int> ready_at;
  const auto out = run(s, 100, &ready_at);
  ASSERT_EQ(out.size(), 100u);
  for (int k = 0; k < 20; ++k) EXPECT_EQ(ready_at[k], 0) << k;  // the first comes with ping 20
  for (int k = 20; k < 100; ++k) EXPECT_EQ(ready_at[k], 1) << k;
  for (int k = 0; k < 100; ++k) EXPECT_EQ(out[k].t_s, ping(k).t_s);
}

TEST(CentreSmoother, WindowZeroPassesTheCausalCentreThrough) {
  CentreSmoother s(CentreSmootherOptions{0.0});
  for (int k = 0; k < 50; ++k) {
    ASSERT_EQ(s.add(ping(k)), 1u);
    EXPECT_EQ(*s.ready(0).centre_body_m, *ping(k).centre_body_m);
  }
  EXPECT_EQ(s.finish(), 0u);
}

TEST(CentreSmoother, APingWithoutACentreKeepsNoneAndIsLeftOutOfTheMeans) {
  CentreSmoother s(kTurn);
  std::vector<SectionPing> out;
  for (int k = 0; k < 100; ++k) {
    SectionPing p = ping(k);
    if (k == 50) p.centre_body_m.reset();
    const std::size_t n = s.add(p);
    for (std::size_t i = 0; i < n; ++i) out.push_back(s.ready(i));
  }
  EXPECT_FALSE(out[50].centre_body_m);
  EXPECT_TRUE(out[49].centre_body_m && out[51].centre_body_m);
}

TEST(CentreSmoother, RestoredStateContinuesIdentically) {
  CentreSmoother a(kTurn), b(kTurn);
  for (int k = 0; k < 60; ++k) a.add(ping(k));
  b.restore(a.state());
  for (int k = 60; k < 120; ++k) {
    const std::size_t n = a.add(ping(k));
    ASSERT_EQ(b.add(ping(k)), n);
    for (std::size_t i = 0; i < n; ++i) EXPECT_EQ(*a.ready(i).centre_body_m, *b.ready(i).centre_body_m);
  }
}

TEST(CentreSmoother, RefusesAWindowOverATurn) {
  EXPECT_THROW(CentreSmoother(CentreSmootherOptions{7.0}), std::invalid_argument);
  EXPECT_TRUE(validate(CentreSmootherOptions{}).empty());
}

}  // namespace
}  // namespace pipescan::core
