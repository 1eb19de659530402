#include "pipescan/core/centre/two_point_centre.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pipescan::core {
namespace {

constexpr double kR = 0.23;

TwoPointCentreOptions options() {
  TwoPointCentreOptions o;
  o.radius_m = kR;
  return o;
}

// Centred robot, wall points straight down (0, -r) and to starboard (r, 0). By hand: half-chord
// (r/2, r/2), midpoint (r/2, -r/2), a = b = r/sqrt(2), unit normal (1, -1)/sqrt(2), so
// c1 = (r, -r) and c2 = (0, 0); only c2 has ||c|| < r.
TEST(TwoPointCentre, CandidatesMatchHandComputedGeometry) {
  const auto s = solve_two_point_centre({0.0, -kR}, {kR, 0.0}, options());
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR(s.half_chord_m, kR / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.offset_m, kR / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.candidates_body_m[0].x(), kR, 1e-12);
  EXPECT_NEAR(s.candidates_body_m[0].y(), -kR, 1e-12);
  EXPECT_NEAR(s.candidates_body_m[1].norm(), 0.0, 1e-12);
  EXPECT_EQ(s.selection, CentreSelection::InsideTest);
  EXPECT_EQ(s.selected_index, 1);
  EXPECT_NEAR(s.centre_body_m->norm(), 0.0, 1e-12);
  EXPECT_NEAR(s.beam_separation_rad, 3.0 * std::numbers::pi / 2.0,
              1e-12);  // clockwise from down to starboard
  EXPECT_FALSE(s.near_colinear);
  EXPECT_FALSE(s.chord_clamped);
}

TEST(TwoPointCentre, InsideTestPicksTheCentreOfAnOffsetRobot) {
  // Pipe centre at (-0.1, 0.05) from the robot: points on that circle straight down and at 45 deg.
  const Eigen::Vector2d c(-0.1, 0.05);
  const double xd = 0.0, zd = c.y() - std::sqrt(kR * kR - c.x() * c.x());
  const Eigen::Vector2d dir = Eigen::Vector2d(1.0, 1.0).normalized();
  const double pd = -c.dot(dir);
  const double t = -pd + std::sqrt(pd * pd - c.squaredNorm() + kR * kR);
  const auto s = solve_two_point_centre({xd, zd}, t * dir, options());
  ASSERT_TRUE(s.ok());
  EXPECT_NEAR((*s.centre_body_m - c).norm(), 0.0, 1e-9);
  EXPECT_EQ(s.selection, CentreSelection::InsideTest);
}

TEST(TwoPointCentre, BothInsideFallsBackToThePreviousEstimate) {
  // Opposite beams through a centred robot: chord = diameter, b = 0, both candidates at the origin
  // region; take a chord slightly shorter so both candidates are inside and distinct.
  const Eigen::Vector2d down(0.0, -0.2), up(0.0, 0.2);
  const auto tie = solve_two_point_centre(down, up, options(), Eigen::Vector2d(0.2, 0.0));
  ASSERT_TRUE(tie.ok());
  EXPECT_EQ(tie.selection, CentreSelection::NearestPrevious);
  EXPECT_GT(tie.centre_body_m->x(), 0.0);
  EXPECT_TRUE(tie.near_colinear);  // 180 deg apart
  const auto other = solve_two_point_centre(down, up, options(), Eigen::Vector2d(-0.2, 0.0));
  EXPECT_LT(other.centre_body_m->x(), 0.0);
  const auto none = solve_two_point_centre(down, up, options());
  EXPECT_EQ(none.selection, CentreSelection::NearestRobot);
}

TEST(TwoPointCentre, CoincidentPointsAreReportedNotSolved) {
  const auto s = solve_two_point_centre({0.0, -kR}, {0.002, -kR}, options());
  EXPECT_EQ(s.status, TwoPointStatus::Coincident);
  EXPECT_FALSE(s.centre_body_m.has_value());
  EXPECT_TRUE(s.near_colinear);
}

TEST(TwoPointCentre, NearlyColinearBeamsStillPickTheInsideCentreAndAreFlagged) {
  // 5 deg apart, both near the bottom of a centred pipe.
  const double a = 5.0 * std::numbers::pi / 180.0;
  const auto s = solve_two_point_centre({0.0, -kR}, {kR * std::sin(a), -kR * std::cos(a)}, options());
  ASSERT_TRUE(s.ok());
  EXPECT_TRUE(s.near_colinear);
  EXPECT_NEAR(s.centre_body_m->norm(), 0.0, 1e-9);
}

TEST(TwoPointCentre, ChordLongerThanTheDiameterIsClampedOrRejected) {
  const auto clamped = solve_two_point_centre({0.0, -kR - 0.02}, {0.0, kR + 0.01}, options());
  ASSERT_TRUE(clamped.ok());
  EXPECT_TRUE(clamped.chord_clamped);
  EXPECT_EQ(clamped.offset_m, 0.0);
  EXPECT_NEAR(clamped.centre_body_m->y(), -0.005, 1e-12);  // the midpoint
  const auto rejected = solve_two_point_centre({0.0, -kR - 0.2}, {0.0, kR}, options());
  EXPECT_EQ(rejected.status, TwoPointStatus::ChordTooLong);
  EXPECT_FALSE(rejected.centre_body_m.has_value());
}

TEST(TwoPointCentre, NonFiniteInputAndBadOptions) {
  EXPECT_EQ(solve_two_point_centre({std::nan(""), 0.0}, {0.1, 0.0}, options()).status,
            TwoPointStatus::NonFinite);
  TwoPointCentreOptions bad;
  bad.radius_m = -1.0;
  const auto errors = validate(bad);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "TwoPointCentreOptions::radius_m = -1: must be finite and > 0");
}

}  // namespace
}  // namespace pipescan::core
