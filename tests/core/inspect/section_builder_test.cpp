// Section builder: sliding 360 deg windows, motion compensation (centre track, roll), reliability.
#include "pipescan/core/inspect/section_builder.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>

#include "pipescan/core/centre/sweep_circle_fit.h"

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;

// Ping k of a 9 deg-step scan in a round pipe of radius r, the vehicle at `offset` from the axis
// (level frame) and rolled by roll_rad, moving 0.1 m/s at 15 Hz.
SectionPing ping_in_pipe(std::size_t k, double r = 0.23, Eigen::Vector2d offset = {0.05, -0.03},
                         double roll_rad = 0.0, std::size_t pings_per_turn = 40) {
  SectionPing p;
  p.t_s = static_cast<double>(k) / 15.0;
  p.station_m = 0.1 * p.t_s;
  p.beam_clock_body_rad =
      std::fmod(static_cast<double>(k) * 2.0 * kPi / static_cast<double>(pings_per_turn), 2.0 * kPi);
  p.roll_rad = roll_rad;
  // Beam direction in the level frame, then intersect the circle |offset + t u| = r.
  const Eigen::Vector2d u_body(std::sin(p.beam_clock_body_rad), std::cos(p.beam_clock_body_rad));
  const Eigen::Vector2d u = body_to_level(u_body, roll_rad);
  const double b = offset.dot(u), c = offset.squaredNorm() - r * r;
  const double t = -b + std::sqrt(b * b - c);
  p.wall_body_m = t * u_body;
  p.centre_body_m = level_to_body(-offset, roll_rad);
  return p;
}

TEST(SectionBuilder, FirstSectionAfterAFullTurnThenEveryQuarterTurn) {
  SectionBuilder builder;
  std::vector<std::size_t> ready;
  for (std::size_t k = 0; k < 100; ++k)
    if (builder.add(ping_in_pipe(k))) ready.push_back(k);
  ASSERT_GE(ready.size(), 4u);
  EXPECT_EQ(ready[0], 39u);  // 40 pings of 9 deg = 360 deg
  EXPECT_EQ(ready[1], 49u);  // then every 10 pings (90 deg)
  EXPECT_EQ(ready[2], 59u);
  EXPECT_EQ(builder.section().pings, 40u);
  EXPECT_EQ(builder.section().index, ready.size() - 1);
}

TEST(SectionBuilder, OffCentreRolledVehicleGivesPointsOnThePipeCircle) {
  SectionBuilder builder;
  bool got = false;
  for (std::size_t k = 0; k < 40; ++k) got = builder.add(ping_in_pipe(k, 0.23, {0.07, 0.04}, 0.2));
  ASSERT_TRUE(got);
  const Section& s = builder.section();
  ASSERT_EQ(s.point_count, 40u);
  for (std::size_t i = 0; i < s.point_count; ++i) EXPECT_NEAR(s.points[i].pipe_m.norm(), 0.23, 1e-12) << i;
  EXPECT_TRUE(s.usable()) << reasons_string(s.flags);
  EXPECT_LT(s.max_gap_rad, 0.25);  // 9 deg steps seen from the axis, 0.08 m away from the sonar: up to 12 deg
  EXPECT_NEAR(s.station_m, 0.1 * 19.5 / 15.0, 1e-9);
  EXPECT_NEAR(s.station_end_m - s.station_start_m, 0.1 * 39.0 / 15.0, 1e-9);
}

TEST(SectionBuilder, TooFewPointsWhenMostPingsHaveNoRange) {
  SectionBuilder builder;
  bool got = false;
  for (std::size_t k = 0; k < 40; ++k) {
    SectionPing p = ping_in_pipe(k);
    if (k % 3 != 0) p.wall_body_m.reset();
    got = builder.add(p);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(builder.section().point_count, 14u);
  EXPECT_EQ(builder.section().pings_without_range, 26u);
  EXPECT_TRUE(builder.section().flags & static_cast<SectionFlags>(SectionFlag::TooFewPoints));
}

TEST(SectionBuilder, CoverageGapWhenASectorIsMissing) {
  SectionBuilder builder;
  bool got = false;
  for (std::size_t k = 0; k < 40; ++k) {
    SectionPing p = ping_in_pipe(k, 0.23, Eigen::Vector2d::Zero());
    if (k >= 10 && k < 15) p.wall_body_m.reset();  // 45 deg of wall unseen
    got = builder.add(p);
  }
  ASSERT_TRUE(got);
  EXPECT_EQ(reasons_string(builder.section().flags), "coverage_gap");
  EXPECT_NEAR(builder.section().max_gap_rad, 6.0 * 2.0 * kPi / 40.0, 1e-9);
}

// At 20-gradian steps a turn has 20 pings: the point bar and the gap bar follow the step.
SectionFlags coarse_section_flags(const std::vector<std::size_t>& missing) {
  SectionBuilder builder;
  bool got = false;
  for (std::size_t k = 0; k < 20; ++k) {
    SectionPing p = ping_in_pipe(k, 0.23, Eigen::Vector2d::Zero(), 0.0, 20);
    if (std::find(missing.begin(), missing.end(), k) != missing.end()) p.wall_body_m.reset();
    got = builder.add(p);
  }
  EXPECT_TRUE(got);
  EXPECT_NEAR(builder.section().step_rad, 2.0 * kPi / 20.0, 1e-12);
  return builder.section().flags;
}

TEST(SectionBuilder, OnACoarseScanTheBarsFollowTheStep) {
  EXPECT_EQ(reasons_string(coarse_section_flags({})), "ok");
  EXPECT_EQ(reasons_string(coarse_section_flags({3, 4, 9, 15})), "ok");        // 16 of 20, a 54 deg gap
  EXPECT_EQ(reasons_string(coarse_section_flags({3, 4, 5})), "coverage_gap");  // 72 deg unseen
  EXPECT_EQ(reasons_string(coarse_section_flags({0, 1, 3, 4, 6, 8, 10, 12, 14, 16, 18})),
            "too_few_points");  // 9 of 20, no gap over 54 deg
}

TEST(SectionBuilder, CentreTrackGapAndTimeGapAreReasons) {
  SectionBuilder builder;
  bool got = false;
  for (std::size_t k = 0; k < 40; ++k) {
    SectionPing p = ping_in_pipe(k);
    if (k % 2 == 0) p.centre_body_m.reset();
    if (k >= 20) p.t_s += 2.0;  // the log skipped 2 s
    got = builder.add(p);
  }
  ASSERT_TRUE(got);
  const SectionFlags f = builder.section().flags;
  EXPECT_TRUE(f & static_cast<SectionFlags>(SectionFlag::CentreTrackGap));
  EXPECT_TRUE(f & static_cast<SectionFlags>(SectionFlag::TimeGap));
  EXPECT_EQ(builder.section().pings_without_centre, 20u);
  EXPECT_NE(reasons_string(f).find("centre_track_gap"), std::string::npos);
  EXPECT_NE(reasons_string(f).find("time_gap"), std::string::npos);
}

TEST(SectionBuilder, ResetStartsOverAndOptionsAreValidated) {
  SectionBuilder builder;
  for (std::size_t k = 0; k < 45; ++k) builder.add(ping_in_pipe(k));
  builder.reset();
  bool got = false;
  for (std::size_t k = 0; k < 39; ++k) got = builder.add(ping_in_pipe(k));
  EXPECT_FALSE(got);
  SectionBuilderOptions o;
  o.stride_rad = 10.0;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "SectionBuilderOptions::stride_rad = 10: must be in (0, window_rad]");
  EXPECT_THROW(SectionBuilder{o}, std::invalid_argument);
}

TEST(SectionFlags, ReasonsJoinEveryFlagByName) {
  EXPECT_EQ(reasons_string(0), "ok");
  EXPECT_EQ(reasons_string(static_cast<SectionFlags>(SectionFlag::TooFewPoints) |
                           static_cast<SectionFlags>(SectionFlag::RadiusMismatch)),
            "too_few_points;radius_far_from_points");
}

}  // namespace
}  // namespace pipescan::core
