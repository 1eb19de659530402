// CentreTracker on a synthetic pipe: it tracks a drifting centre without lateral odometry, and flags,
// warns about and recovers from a Ping360 gap, a zero-confidence Ping1D, missing telemetry and a radius
// the points contradict, keeping the last centre with growing variance meanwhile.
#include "pipescan/core/centre/centre_tracker.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace pipescan::core {
namespace {

constexpr double kR = 0.23;
constexpr double kRate_hz = 15.0;
constexpr double kStep_rad = 2.0 * std::numbers::pi / 40.0;

// The true centre relative to the robot: a slow lateral sway.
Eigen::Vector2d centre_at(double t) { return {0.03 * std::sin(2.0 * std::numbers::pi * t / 12.0), 0.01}; }

// Range along a clock angle from the robot (origin) to a circle of radius r around c.
double range_to_wall(const Eigen::Vector2d& c, double clock_rad, double r) {
  const Eigen::Vector2d u = clock_direction(clock_rad);
  const double b = u.dot(c);
  return b + std::sqrt(b * b - c.squaredNorm() + r * r);
}

struct Scenario {
  CentreTracker tracker;
  int ping = 0;
  explicit Scenario(const CentreTrackerOptions& o) : tracker(o) {}
  TrackRow step(double true_radius = kR, bool ping1d = true, int confidence = 100,
                std::optional<double> depth = 2.0) {
    const double t = ping / kRate_hz;
    const double angle = std::fmod(ping * kStep_rad, 2.0 * std::numbers::pi);
    const Eigen::Vector2d c = centre_at(t);
    // Deterministic +-5 mm range noise.
    const double noise = 0.005 * std::sin(12.9898 * ping);
    if (ping1d)
      tracker.add_ping1d(t - 0.01, range_to_wall(c, std::numbers::pi, true_radius) + noise, confidence);
    TrackNav nav;
    nav.depth_m = depth;
    if (depth) nav.roll_rad = 0.0;
    ++ping;
    return tracker.add_ping360(t, angle, range_to_wall(c, angle, true_radius) - noise, nav);
  }
};

bool has(const TrackRow& row, TrackFlag f) { return (row.flags & bit(f)) != 0; }

TEST(CentreTracker, TracksASwayingCentreWithoutOdometry) {
  for (const bool ping1d : {true, false}) {
    Scenario run{CentreTrackerOptions{}};
    double se = 0;
    int n = 0;
    for (int i = 0; i < 300; ++i) {
      const TrackRow row = run.step(kR, ping1d);
      if (i < 60) continue;
      ASSERT_TRUE(row.output.estimate.initialised);
      se += (row.output.estimate.centre_body_m - centre_at(row.t_s)).squaredNorm();
      ++n;
      EXPECT_EQ(row.flags, 0u) << to_string(row.flags) << " at " << row.t_s;
    }
    // The 2 cm goal of issue 4; the fit lags a sway this fast by ~1 cm (docs, "Tracking on logs").
    EXPECT_LT(std::sqrt(se / n), 0.02) << (ping1d ? "with" : "without") << " Ping1D";
  }
}

// Without text warnings (the live loop) a gap is flagged the same and nothing is written.
TEST(CentreTracker, WithoutTextWarningsTheFlagsStayAndNoTextIsMade) {
  CentreTrackerOptions quiet;
  quiet.text_warnings = false;
  Scenario a{CentreTrackerOptions{}}, b{quiet};
  for (int i = 0; i < 100; ++i) {
    a.step();
    b.step();
  }
  a.ping += 45;
  b.ping += 45;
  const TrackRow loud = a.step(), silent = b.step();
  EXPECT_FALSE(loud.warnings.empty());
  EXPECT_TRUE(silent.warnings.empty());
  EXPECT_EQ(silent.flags, loud.flags);
  EXPECT_EQ(silent.output.estimate.centre_body_m, loud.output.estimate.centre_body_m);
}

TEST(CentreTracker, AGapIsFlaggedWarnedAndRecovered) {
  Scenario run{CentreTrackerOptions{}};
  for (int i = 0; i < 100; ++i) run.step();
  run.ping += 45;  // 3 s without pings
  const TrackRow after = run.step();
  EXPECT_TRUE(has(after, TrackFlag::Gap));
  ASSERT_FALSE(after.warnings.empty());
  EXPECT_NE(after.warnings[0].find("t = "), std::string::npos);
  EXPECT_TRUE(after.output.estimate.initialised);  // the last centre is kept
  TrackRow row;
  for (int i = 0; i < 60; ++i) row = run.step();
  EXPECT_EQ(row.flags, 0u) << to_string(row.flags);
  EXPECT_LT((row.output.estimate.centre_body_m - centre_at(row.t_s)).norm(), 0.02);
}

TEST(CentreTracker, ZeroConfidencePing1dIsFlaggedAndNotUsed) {
  CentreTrackerOptions o;
  o.estimator = paper_estimator_options(kR);  // the paper's filter has nothing but the Ping1D pairs
  Scenario run{o};
  for (int i = 0; i < 60; ++i) run.step();
  const TrackRow first = run.step(kR, true, 0);
  EXPECT_TRUE(has(first, TrackFlag::Ping1dZeroConfidence));
  EXPECT_TRUE(first.warnings.empty()) << "warned only once the episode has lasted episode_min_s";
  TrackRow row;
  std::vector<std::string> warnings;
  for (int i = 0; i < 20; ++i) {
    row = run.step(kR, true, 0);
    for (const auto& w : row.warnings) warnings.push_back(w);
  }
  EXPECT_TRUE(has(row, TrackFlag::Ping1dStale));
  // 20 pings at 15 Hz are past episode_min_s (1 s): one warning, dated from the episode's start.
  ASSERT_EQ(std::count_if(
                warnings.begin(), warnings.end(),
                [](const std::string& w) { return w.find("Ping1D confidence below") != std::string::npos; }),
            1);
  EXPECT_TRUE(has(row, TrackFlag::Predicted));
  EXPECT_GT(row.output.estimate.covariance_m2(0, 0), first.output.estimate.covariance_m2(0, 0));
  for (int i = 0; i < 30; ++i) row = run.step();
  EXPECT_EQ(row.flags, 0u) << to_string(row.flags);
}

// A Ping1D that loses the bottom for one reading now and then: flagged every time, warned never,
// counted in one summary line.
TEST(CentreTracker, ShortSensorEpisodesAreCountedNotWarnedOneByOne) {
  CentreTrackerOptions o;
  Scenario run{o};
  std::size_t warned = 0, flagged = 0;
  for (int i = 0; i < 300; ++i) {
    const TrackRow row = run.step(kR, true, i % 10 == 5 ? 0 : 90);
    flagged += has(row, TrackFlag::Ping1dZeroConfidence) ? 1 : 0;
    for (const auto& w : row.warnings) warned += w.find("Ping1D confidence") != std::string::npos ? 1 : 0;
  }
  EXPECT_GE(flagged, 25u);
  EXPECT_EQ(warned, 0u);
  const auto lines = run.tracker.short_episodes();
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_NE(lines[0].find("Ping1D confidence below the minimum"), std::string::npos) << lines[0];
  EXPECT_NE(lines[0].find(std::to_string(flagged) + " episodes shorter than 1.0 s"), std::string::npos)
      << lines[0];
  CentreTrackerOptions bad;
  bad.episode_min_s = -1.0;
  EXPECT_FALSE(validate(bad).empty());
}

TEST(CentreTracker, AContradictedRadiusHoldsTheLastCentre) {
  Scenario run{CentreTrackerOptions{}};
  for (int i = 0; i < 100; ++i) run.step();
  TrackRow row;
  bool warned = false;
  for (int i = 0; i < 120; ++i) {
    row = run.step(1.4 * kR);  // the pipe is 40 % wider than the given radius
    for (const auto& w : row.warnings) warned |= w.find("contradict") != std::string::npos;
  }
  EXPECT_TRUE(has(row, TrackFlag::RadiusContradicted));
  EXPECT_TRUE(has(row, TrackFlag::Predicted));
  EXPECT_TRUE(has(row, TrackFlag::Stale));
  EXPECT_TRUE(warned);
  for (int i = 0; i < 150; ++i) row = run.step();
  EXPECT_FALSE(has(row, TrackFlag::RadiusContradicted));
  EXPECT_LT((row.output.estimate.centre_body_m - centre_at(row.t_s)).norm(), 0.02);
}

TEST(CentreTracker, MissingTelemetryIsFlagged) {
  Scenario run{CentreTrackerOptions{}};
  const TrackRow row = run.step(kR, true, 100, std::nullopt);
  EXPECT_TRUE(has(row, TrackFlag::NoTelemetry));
  EXPECT_EQ(to_string(bit(TrackFlag::NoTelemetry) | bit(TrackFlag::Gap)), "gap|no_telemetry");
}

TEST(CentreTracker, ValidateNamesTheField) {
  CentreTrackerOptions o;
  o.gap_s = 0.0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("CentreTrackerOptions::gap_s = 0"), std::string::npos);
  EXPECT_THROW(CentreTracker{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::core
