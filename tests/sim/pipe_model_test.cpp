// Tests of the simulated pipe: ray-wall intersection against the closed-form circle solution,
// and the deformation shapes at the places their options name.
#include "pipescan/sim/pipe_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace pipescan::sim {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRayTolerance_m = 0.5e-3;  // the brief's accuracy requirement

// Independent reference: first t > 0 with |(o + t u)_xz| = r for a straight round pipe on y,
// i.e. the positive root of a t^2 + b t + c = 0 (the origin is inside, so c < 0 and exactly one
// root is positive).
double round_pipe_range(const Eigen::Vector3d& o, const Eigen::Vector3d& u, double r) {
  const double a = u.x() * u.x() + u.z() * u.z();
  const double b = 2.0 * (o.x() * u.x() + o.z() * u.z());
  const double c = o.x() * o.x() + o.z() * o.z() - r * r;
  return (-b + std::sqrt(b * b - 4.0 * a * c)) / (2.0 * a);
}

TEST(PipeModel, RoundPipeRayRangeMatchesClosedFormFromOffCentrePoints) {
  const PipeModel pipe(PipeOptions{});
  const double r = 0.23;
  int checked = 0;
  for (double ox : {0.0, 0.05, -0.12, 0.2}) {
    for (double oz : {0.0, -0.07, 0.1}) {
      if (std::hypot(ox, oz) >= r) continue;
      for (int k = 0; k < 72; ++k) {
        const double phi = 2.0 * kPi * k / 72.0;
        for (double tilt : {0.0, 0.2, -0.4}) {  // out of the cross-section, like the 25 deg beam
          const Eigen::Vector3d o(ox, 3.0, oz);
          const Eigen::Vector3d u(std::cos(tilt) * std::sin(phi), std::sin(tilt),
                                  std::cos(tilt) * std::cos(phi));
          const auto hit = pipe.intersect(o, u, 5.0);
          ASSERT_TRUE(hit.has_value()) << "phi " << phi << " from " << o.transpose();
          EXPECT_NEAR(hit->range_m, round_pipe_range(o, u, r), 1e-5)
              << "phi " << phi;  // 50x inside the 0.5 mm need
          EXPECT_NEAR(std::hypot(hit->point_m.x(), hit->point_m.z()), r, kRayTolerance_m);
          ++checked;
        }
      }
    }
  }
  EXPECT_GT(checked, 2000);
}

TEST(PipeModel, RoundPipeRayIsAccurateFarBelowTheRequirement) {
  const PipeModel pipe(PipeOptions{});
  const Eigen::Vector3d o(0.1, 1.0, -0.05);
  const Eigen::Vector3d u = Eigen::Vector3d(-0.3, 0.1, 0.8).normalized();
  const auto hit = pipe.intersect(o, u, 5.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, round_pipe_range(o, u, 0.23), 1e-5);
}

TEST(PipeModel, NormalOfRoundPipeIsRadialOutward) {
  const PipeModel pipe(PipeOptions{});
  for (int k = 0; k < 12; ++k) {
    const double phi = 2.0 * kPi * k / 12.0;
    const Eigen::Vector3d p(0.23 * std::sin(phi), 2.0, 0.23 * std::cos(phi));
    const Eigen::Vector3d n = pipe.normal_at(p);
    EXPECT_NEAR(n.x(), std::sin(phi), 1e-6);
    EXPECT_NEAR(n.y(), 0.0, 1e-6);
    EXPECT_NEAR(n.z(), std::cos(phi), 1e-6);
  }
}

TEST(PipeModel, RayStartingOutsideTheWaterHasNoHit) {
  const PipeModel pipe(PipeOptions{});
  EXPECT_FALSE(pipe.intersect({0.5, 0.0, 0.0}, {-1.0, 0.0, 0.0}, 2.0));
  EXPECT_FALSE(pipe.intersect({0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, 2.0));  // along the axis: no wall
}

TEST(PipeModel, DentIsDeepestAtItsClockPositionAndStation) {
  PipeOptions o;
  o.dent.push_back(
      {.station_m = 5.0, .depth_m = 0.06, .axial_width_m = 0.8, .angular_width_rad = 1.0, .clock_h = 3.0});
  const PipeModel pipe(o);
  const double at = clock_to_rad(3.0);
  EXPECT_NEAR(pipe.wall_radius_m(5.0, at), 0.23 - 0.06, 1e-12);
  EXPECT_NEAR(pipe.wall_radius_m(5.0, at + 0.5), 0.23, 1e-12);  // edge of the angular width
  EXPECT_NEAR(pipe.wall_radius_m(5.4, at), 0.23, 1e-12);        // edge of the axial width
  EXPECT_NEAR(pipe.wall_radius_m(5.0, clock_to_rad(9.0)), 0.23, 1e-12);
  EXPECT_LT(pipe.wall_radius_m(5.2, at), 0.23);
  EXPECT_GT(pipe.wall_radius_m(5.2, at), 0.23 - 0.06);
  // A ray from the axis towards 3 o'clock (+x) meets the dented wall.
  const auto hit = pipe.intersect({0.0, 5.0, 0.0}, {1.0, 0.0, 0.0}, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 0.17, kRayTolerance_m);
  ASSERT_EQ(pipe.defects().size(), 1u);
  EXPECT_EQ(pipe.defects()[0].type, DefectType::Dent);
  EXPECT_DOUBLE_EQ(pipe.defects()[0].start_m, 4.6);
  EXPECT_DOUBLE_EQ(pipe.defects()[0].end_m, 5.4);
  EXPECT_DOUBLE_EQ(pipe.defects()[0].magnitude, 0.06);
  EXPECT_DOUBLE_EQ(*pipe.defects()[0].clock_h, 3.0);
}

TEST(PipeModel, DentWrapsAroundTwelveOClock) {
  PipeOptions o;
  o.dent.push_back(
      {.station_m = 2.0, .depth_m = 0.04, .axial_width_m = 0.5, .angular_width_rad = 1.0, .clock_h = 12.0});
  const PipeModel pipe(o);
  EXPECT_NEAR(pipe.wall_radius_m(2.0, 0.1), pipe.wall_radius_m(2.0, 2.0 * kPi - 0.1), 1e-12);
  const auto hit = pipe.intersect({0.0, 2.0, 0.0}, {0.0, 0.0, 1.0}, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 0.19, kRayTolerance_m);
}

TEST(PipeModel, ConstrictionShrinksTheWholeSectionWithSmoothRamps) {
  PipeOptions o;
  o.constriction.push_back({.start_m = 10.0, .end_m = 12.0, .ramp_m = 0.5, .radius_loss_fraction = 0.2});
  const PipeModel pipe(o);
  for (double clock : {0.0, 1.0, 2.5, 4.0}) {
    EXPECT_NEAR(pipe.wall_radius_m(11.0, clock), 0.23 * 0.8, 1e-12);
    EXPECT_NEAR(pipe.wall_radius_m(9.9, clock), 0.23, 1e-12);
    EXPECT_NEAR(pipe.wall_radius_m(12.1, clock), 0.23, 1e-12);
  }
  EXPECT_NEAR(pipe.wall_radius_m(10.25, 0.0), 0.23 * 0.9, 1e-12);  // half-way up the ramp
  double previous = pipe.wall_radius_m(10.0, 0.0);
  for (double s = 10.01; s <= 10.5; s += 0.01) {
    const double r = pipe.wall_radius_m(s, 0.0);
    EXPECT_LE(r, previous + 1e-15);
    previous = r;
  }
  const auto hit = pipe.intersect({0.05, 11.0, 0.0}, {0.0, 0.0, -1.0}, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, std::sqrt(0.184 * 0.184 - 0.05 * 0.05), kRayTolerance_m);
}

TEST(PipeModel, EllipseHasItsSemiAxesAlongTheNamedClockDirections) {
  PipeOptions o;
  o.ellipse.push_back(
      {.start_m = 0.0, .end_m = 10.0, .ramp_m = 1.0, .aspect_ratio = 1.44, .major_axis_clock_h = 3.0});
  const PipeModel pipe(o);
  const double a = 0.23 * 1.2, b = 0.23 / 1.2;  // sqrt(1.44) = 1.2, same area
  EXPECT_NEAR(pipe.wall_radius_m(5.0, clock_to_rad(3.0)), a, 1e-12);
  EXPECT_NEAR(pipe.wall_radius_m(5.0, clock_to_rad(9.0)), a, 1e-12);
  EXPECT_NEAR(pipe.wall_radius_m(5.0, clock_to_rad(12.0)), b, 1e-12);
  EXPECT_NEAR(pipe.wall_radius_m(5.0, clock_to_rad(6.0)), b, 1e-12);
  // Rays from the centre along the axes and along a diagonal (polar ellipse equation).
  const auto h_major = pipe.intersect({0.0, 5.0, 0.0}, {1.0, 0.0, 0.0}, 1.0);
  const auto h_minor = pipe.intersect({0.0, 5.0, 0.0}, {0.0, 0.0, -1.0}, 1.0);
  ASSERT_TRUE(h_major && h_minor);
  EXPECT_NEAR(h_major->range_m, a, kRayTolerance_m);
  EXPECT_NEAR(h_minor->range_m, b, kRayTolerance_m);
  const double phi = 0.7;
  const double expected = a * b / std::hypot(b * std::cos(phi), a * std::sin(phi));
  const auto h_diag = pipe.intersect({0.0, 5.0, 0.0}, {std::cos(phi), 0.0, std::sin(phi)}, 1.0);
  ASSERT_TRUE(h_diag);
  EXPECT_NEAR(h_diag->range_m, expected, kRayTolerance_m);
  EXPECT_NEAR(pipe.wall_radius_m(-1.0, 0.0), 0.23, 1e-12);
}

TEST(PipeModel, CorrugationRipplesWithItsAmplitudeAndPitch) {
  PipeOptions o;
  o.corrugation.push_back({.start_m = 0.0, .end_m = 10.0, .amplitude_m = 0.01, .pitch_m = 0.2});
  const PipeModel pipe(o);
  EXPECT_NEAR(pipe.wall_radius_m(5.05, 1.0), 0.24, 1e-12);  // sin(2 pi 5.05 / 0.2) = 1
  EXPECT_NEAR(pipe.wall_radius_m(5.15, 1.0), 0.22, 1e-12);
  EXPECT_NEAR(pipe.wall_radius_m(11.0, 1.0), 0.23, 1e-12);
}

TEST(PipeModel, BendMovesTheCentrelineSmoothlyAndTheWallWithIt) {
  PipeOptions o;
  o.bend.push_back({.start_m = 10.0, .end_m = 20.0, .lateral_offset_m = 0.3, .vertical_offset_m = -0.1});
  o.drift_lateral_m_per_m = 0.01;
  const PipeModel pipe(o);
  EXPECT_NEAR(pipe.centreline_m(5.0).x(), 0.05, 1e-12);
  EXPECT_NEAR(pipe.centreline_m(15.0).x(), 0.15 + 0.15, 1e-12);  // smootherstep(0.5) = 0.5
  EXPECT_NEAR(pipe.centreline_m(15.0).y(), -0.05, 1e-12);
  EXPECT_NEAR(pipe.centreline_m(25.0).x(), 0.25 + 0.3, 1e-12);
  const Eigen::Vector3d axis = pipe.centre_world_m(25.0);
  const auto hit = pipe.intersect(axis, {0.0, 0.0, 1.0}, 1.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 0.23, kRayTolerance_m);
  ASSERT_EQ(pipe.defects().size(), 1u);
  EXPECT_EQ(pipe.defects()[0].type, DefectType::Bend);
  EXPECT_NEAR(pipe.defects()[0].magnitude, std::hypot(0.3, 0.1), 1e-12);
}

TEST(PipeModel, DepositIsALevelTopThatTheDownwardRaysMeet) {
  PipeOptions o;
  o.radius_m = 0.3;
  o.deposit.push_back({.start_m = 4.0, .end_m = 10.0, .ramp_m = 0.5, .height_m = 0.09});
  const PipeModel pipe(o);
  const double top_z = -(0.3 - 0.09);
  // Every direction below the chord's ends meets the level top; the others the round wall.
  const double half_chord_rad = std::acos(0.21 / 0.3);
  for (double off : {0.0, 0.3, -0.5, 0.7}) {
    const double clock = kPi + off;
    const double r = pipe.wall_radius_m(7.0, clock);
    EXPECT_NEAR(r * std::cos(clock), top_z, 1e-12) << off;
    EXPECT_NEAR(pipe.pipe_radius_m(7.0, clock), 0.3, 1e-12);
  }
  EXPECT_NEAR(pipe.wall_radius_m(7.0, kPi + half_chord_rad + 0.05), 0.3, 1e-12);
  EXPECT_NEAR(pipe.wall_radius_m(7.0, 0.0), 0.3, 1e-12);
  EXPECT_NEAR(pipe.wall_radius_m(3.9, kPi), 0.3, 1e-12);   // before the deposit
  EXPECT_NEAR(pipe.deposit_height_m(4.25), 0.045, 1e-12);  // half-way up the ramp
  // The echosounder's ray straight down from the axis ends on the top.
  const auto hit = pipe.intersect({0.0, 7.0, 0.0}, {0.0, 0.0, -1.0}, 2.0);
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->range_m, 0.21, kRayTolerance_m);
  EXPECT_NEAR(hit->normal.z(), -1.0, 1e-6);  // out of the water: into the deposit
  ASSERT_EQ(pipe.defects().size(), 1u);
  EXPECT_EQ(pipe.defects()[0].type, DefectType::Deposit);
  EXPECT_DOUBLE_EQ(pipe.defects()[0].magnitude, 0.09);
}

TEST(PipeModel, DefectsAreSortedByStartStation) {
  PipeOptions o;
  o.constriction.push_back({.start_m = 20.0, .end_m = 22.0, .ramp_m = 0.5, .radius_loss_fraction = 0.1});
  o.dent.push_back({});
  o.ellipse.push_back({});
  const PipeModel pipe(o);
  ASSERT_EQ(pipe.defects().size(), 3u);
  EXPECT_EQ(pipe.defects()[0].type, DefectType::Ellipse);
  EXPECT_EQ(pipe.defects()[1].type, DefectType::Dent);
  EXPECT_EQ(pipe.defects()[2].type, DefectType::Constriction);
}

TEST(PipeModel, ValidateNamesTheFieldValueAndRule) {
  PipeOptions o;
  o.radius_m = -1.0;
  o.dent.push_back({.depth_m = 0.0});
  const auto errors = validate(o);
  ASSERT_GE(errors.size(), 2u);
  EXPECT_EQ(errors[0], "PipeOptions::radius_m = -1: must be > 0");
  EXPECT_NE(errors[1].find("DentOptions[0]::depth_m = 0"), std::string::npos) << errors[1];
  EXPECT_THROW(PipeModel{o}, std::invalid_argument);
}

TEST(PipeModel, ClockConversionRoundTrips) {
  EXPECT_NEAR(clock_to_rad(3.0), kPi / 2.0, 1e-15);
  EXPECT_NEAR(rad_to_clock(clock_to_rad(4.5)), 4.5, 1e-12);
  EXPECT_NEAR(rad_to_clock(0.0), 12.0, 1e-12);
  EXPECT_NEAR(rad_to_clock(-kPi / 2.0), 9.0, 1e-12);
  DefectType t = DefectType::Dent;
  EXPECT_TRUE(parse("constriction", t));
  EXPECT_EQ(t, DefectType::Constriction);
  EXPECT_FALSE(parse("crack", t));
}

}  // namespace
}  // namespace pipescan::sim
