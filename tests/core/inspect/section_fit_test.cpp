// Section fits and metrics on synthetic point sets with hand-computed values: circles with noise and
// outliers, ellipses of known axes, dents, tapers; metric definitions; reliability reasons.
#include "pipescan/core/inspect/section_fit.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include "pipescan/core/inspect/base_diameter.h"

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;

// A section of n points on r(theta) (clock angle theta from up towards +x) about centre, stations
// along `length_m`, with Gaussian radial noise.
template <class RadiusFn>
Section make_section(std::size_t n, RadiusFn radius, Eigen::Vector2d centre = Eigen::Vector2d::Zero(),
                     double noise_m = 0.0, unsigned seed = 1, double length_m = 0.0) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  Section s;
  s.point_count = n;
  s.pings = n;
  for (std::size_t i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * (static_cast<double>(i) + 0.3) / static_cast<double>(n);
    const double station = 5.0 + length_m * static_cast<double>(i) / static_cast<double>(n);
    const double r = radius(t, station) + noise_m * normal(gen);
    s.points[i].pipe_m = centre + r * Eigen::Vector2d(std::sin(t), std::cos(t));
    s.points[i].station_m = station;
  }
  s.station_m = 5.0 + 0.5 * length_m;
  s.station_start_m = 5.0;
  s.station_end_m = 5.0 + length_m;
  return s;
}

double ellipse_radius(double a, double b, double major_clock, double t) {
  const double p = t - major_clock;
  return a * b / std::sqrt(std::pow(b * std::cos(p), 2) + std::pow(a * std::sin(p), 2));
}

SectionBase nominal_base(double d) { return {d, polygon_area_m2(d, 72), BaseSource::Nominal}; }

TEST(EllipseDirectFit, RecoversKnownAxesCentreAndOrientationExactly) {
  std::array<Eigen::Vector2d, 40> p;
  const double a = 0.3, b = 0.15, clock = 0.4;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double t = 2.0 * kPi * static_cast<double>(i) / 40.0;
    p[i] = Eigen::Vector2d(0.05, -0.02) +
           ellipse_radius(a, b, clock, t) * Eigen::Vector2d(std::sin(t), std::cos(t));
  }
  const auto e = fit_ellipse_direct(p.data(), nullptr, p.size());
  ASSERT_TRUE(e);
  EXPECT_NEAR(e->semi_major_m, a, 1e-9);
  EXPECT_NEAR(e->semi_minor_m, b, 1e-9);
  EXPECT_NEAR(e->major_clock_rad, clock, 1e-9);
  EXPECT_NEAR(e->centre_m.x(), 0.05, 1e-9);
  EXPECT_NEAR(e->centre_m.y(), -0.02, 1e-9);
  EXPECT_NEAR(e->radius_at(clock), a, 1e-9);
  EXPECT_NEAR(e->radius_at(clock + kPi / 2), b, 1e-9);
}

TEST(FittedEllipse, RadiusTowardADirectionIsTheRadiusAtItsClockAngle) {
  FittedEllipse e;
  e.semi_major_m = 0.3;
  e.semi_minor_m = 0.15;
  e.major_clock_rad = 0.4;
  const Eigen::Vector2d axis = e.major_axis();
  for (int k = 0; k < 36; ++k) {
    const double t = 2.0 * kPi * k / 36.0;
    const double length = 0.01 + 0.1 * k;  // any length: only the direction counts
    const Eigen::Vector2d d = length * Eigen::Vector2d(std::sin(t), std::cos(t));
    EXPECT_NEAR(e.radius_toward(d, axis), ellipse_radius(0.3, 0.15, 0.4, t), 1e-12) << t;
    EXPECT_NEAR(e.radius_toward(d, axis), e.radius_at(t), 1e-12) << t;
  }
  EXPECT_EQ(e.radius_toward(Eigen::Vector2d::Zero(), axis), 0.0);
}

TEST(EllipseDirectFit, TooFewOrCollinearPointsGiveNothing) {
  std::array<Eigen::Vector2d, 10> p;
  for (std::size_t i = 0; i < p.size(); ++i) p[i] = Eigen::Vector2d(0.1 * static_cast<double>(i), 0.0);
  EXPECT_FALSE(fit_ellipse_direct(p.data(), nullptr, 5));
  EXPECT_FALSE(fit_ellipse_direct(p.data(), nullptr, p.size()));
}

TEST(SectionFitter, PerfectCircleGivesHandComputedMetrics) {
  SectionFitOptions o;
  o.nominal_diameter_m = 0.46;
  SectionFitter fitter(o);
  const Section s = make_section(
      40, [](double, double) { return 0.2; }, Eigen::Vector2d(0.03, -0.04));
  const SectionFit f = fitter.fit(s, nominal_base(0.46));
  ASSERT_TRUE(f.reliable()) << f.reasons();
  EXPECT_NEAR(f.circle.centre_m.x(), 0.03, 1e-9);
  EXPECT_NEAR(f.circle.radius_m, 0.2, 1e-9);
  EXPECT_NEAR(f.d_mean_m, 0.4, 1e-4);  // bins interpolate along chords: within 0.1 mm
  EXPECT_NEAR(f.d_min_m, 0.4, 1e-6);
  EXPECT_NEAR(f.d_max_m, 0.4, 1e-6);
  EXPECT_NEAR(f.d_horizontal_m, 0.4, 2e-4);
  EXPECT_NEAR(f.ovality_pct, 0.0, 0.05);
  // Deflection 100 (0.46 - 0.40) / 0.46 = 13.04 %; area loss 100 (1 - (0.4/0.46)^2) = 24.39 %.
  EXPECT_NEAR(f.deflection_pct, 13.043, 0.01);
  EXPECT_NEAR(f.area_loss_pct, 24.386, 0.1);
  EXPECT_NEAR(f.out_of_roundness_pct, 0.0, 0.01);
  EXPECT_NEAR(f.deviation_m[0], -0.03, 1e-4);
  EXPECT_NEAR(f.max_inward_deviation_m, 0.03, 2e-4);
}

TEST(SectionFitter, EllipseOfKnownAxesGivesF1216OvalityAndIsoOutOfRoundness) {
  SectionFitOptions o;
  o.nominal_diameter_m = 0.46;
  SectionFitter fitter(o);
  const double a = 0.25, b = 0.21, major = kPi / 2;  // major axis horizontal (3 o'clock)
  const Section s = make_section(40, [&](double t, double) { return ellipse_radius(a, b, major, t); });
  const SectionFit f = fitter.fit(s, nominal_base(0.46));
  ASSERT_TRUE(f.ellipse_ok);
  // The axes are noise-debiased with the residual-scale floor (2 mm over 40 points): 20 um here.
  EXPECT_NEAR(f.d_max_m, 0.50, 3e-5);
  EXPECT_NEAR(f.d_min_m, 0.42, 3e-5);
  EXPECT_NEAR(f.d_horizontal_m, 0.50, 1e-3);
  EXPECT_NEAR(f.d_vertical_m, 0.42, 1e-3);
  EXPECT_NEAR(f.minor_axis_clock_rad, 0.0, 1e-6);
  EXPECT_EQ(clock_hour(f.minor_axis_clock_rad), 12);
  // D_mean = 2 x mean polar radius, computed here by quadrature.
  double sum = 0.0;
  for (int i = 0; i < 72; ++i) sum += ellipse_radius(a, b, major, 2.0 * kPi * i / 72.0);
  const double d_mean = 2.0 * sum / 72.0;
  EXPECT_NEAR(f.d_mean_m, d_mean, 2e-4);
  const double q = 100.0 * std::max(d_mean - 0.42, 0.50 - d_mean) / d_mean;
  EXPECT_NEAR(f.ovality_pct, q, 0.05);
  EXPECT_NEAR(f.out_of_roundness_pct, 100.0 * (f.d_max_m - f.d_min_m) / 0.46, 1e-9);
  EXPECT_NEAR(f.out_of_roundness_pct, 100.0 * 0.08 / 0.46, 0.02);
  EXPECT_LT(f.inward_depth_m, 1e-3);  // an ellipse is its own shape: no local inward bump
}

TEST(SectionFitter, StrongNoisyEllipseStaysAnEllipse) {
  SectionFitter fitter;
  const double a = 0.23 * std::sqrt(2.0), b = 0.23 / std::sqrt(2.0), major = 1.2;
  const Section s = make_section(
      40, [&](double t, double) { return ellipse_radius(a, b, major, t); }, Eigen::Vector2d(0.05, 0.02),
      0.003);
  const SectionFit f = fitter.fit(s, nominal_base(0.46));
  ASSERT_TRUE(f.reliable()) << f.reasons();
  EXPECT_NEAR(f.d_max_m, 2 * a, 0.006);
  EXPECT_NEAR(f.d_min_m, 2 * b, 0.006);
  EXPECT_LT(f.inward_depth_m, 0.012);
}

// The IRLS loops stop at a 10 um step (convergence_m): on a noisy oval with a multipath echo and two
// short spikes, where the Tukey weights keep moving the iterate, the result agrees with running all
// fifty rounds to the sections.csv precision (1e-4 m, 0.01 %); a stop at 2 cm would not.
TEST(SectionFitter, StoppingAtConvergenceAgreesWithRunningEveryRound) {
  const double a = 0.25, b = 0.21, major = 0.7;
  const Eigen::Vector2d centre(0.02, -0.03);
  Section s = make_section(
      72, [&](double t, double) { return ellipse_radius(a, b, major, t); }, centre, 0.008, 3, 0.3);
  s.points[11].pipe_m = centre + 2.0 * (s.points[11].pipe_m - centre);
  for (std::size_t i : {5u, 40u}) s.points[i].pipe_m = centre + 0.8 * (s.points[i].pipe_m - centre);
  auto fit = [&](double convergence_m) {
    SectionFitOptions o;
    o.iterations = 50;
    o.convergence_m = convergence_m;
    return SectionFitter(o).fit(s, nominal_base(0.46));
  };
  const SectionFit every = fit(0.0), stopped = fit(1e-5), coarse = fit(2e-2);
  ASSERT_TRUE(every.reliable()) << every.reasons();
  ASSERT_TRUE(stopped.reliable()) << stopped.reasons();
  EXPECT_NEAR(stopped.circle.centre_m.x(), every.circle.centre_m.x(), 1e-4);
  EXPECT_NEAR(stopped.circle.centre_m.y(), every.circle.centre_m.y(), 1e-4);
  EXPECT_NEAR(stopped.d_min_m, every.d_min_m, 1e-4);
  EXPECT_NEAR(stopped.d_max_m, every.d_max_m, 1e-4);
  EXPECT_NEAR(stopped.d_mean_m, every.d_mean_m, 1e-4);
  EXPECT_NEAR(stopped.ovality_pct, every.ovality_pct, 0.01);
  EXPECT_GT(std::abs(coarse.d_max_m - every.d_max_m), 5e-4);  // the 2 cm stop: 1.3 mm off
  SectionFitOptions bad;
  bad.convergence_m = -1.0;
  EXPECT_FALSE(validate(bad).empty());
}

TEST(SectionFitter, CircleWithNoiseAndOutliersIsFittedRobustly) {
  SectionFitter fitter;
  Section s = make_section(
      60, [](double, double) { return 0.23; }, Eigen::Vector2d(-0.05, 0.03), 0.003, 7);
  // Six outliers: three multipath echoes at twice the range, three short spikes.
  for (std::size_t i : {3u, 17u, 31u})
    s.points[i].pipe_m =
        Eigen::Vector2d(-0.05, 0.03) + 2.0 * (s.points[i].pipe_m - Eigen::Vector2d(-0.05, 0.03));
  for (std::size_t i : {9u, 40u, 52u})
    s.points[i].pipe_m =
        Eigen::Vector2d(-0.05, 0.03) + 0.3 * (s.points[i].pipe_m - Eigen::Vector2d(-0.05, 0.03));
  const SectionFit f = fitter.fit(s, nominal_base(0.46));
  ASSERT_TRUE(f.reliable()) << f.reasons();
  EXPECT_NEAR(f.circle.centre_m.x(), -0.05, 0.002);
  EXPECT_NEAR(f.circle.radius_m, 0.23, 0.002);
  EXPECT_NEAR(f.d_min_m, 0.46, 0.006);
  EXPECT_LT(f.ovality_pct, 1.0);
  EXPECT_LT(f.inward_depth_m, 0.01);  // isolated spikes are not a dent
}

TEST(SectionFitter, DentIsMeasuredAtItsClockAndDepth) {
  SectionFitter fitter;
  // A 4 cm raised-cosine dent, 60 deg wide, at 4 o'clock, in a 0.23 m pipe, 72 points.
  const double clock = 4.0 / 12.0 * 2.0 * kPi, width = kPi / 3.0;
  const Section s = make_section(72, [&](double t, double) {
    double d = std::remainder(t - clock, 2.0 * kPi);
    return 0.23 - (std::abs(d) < width / 2 ? 0.04 * 0.5 * (1.0 + std::cos(2.0 * kPi * d / width)) : 0.0);
  });
  const SectionFit f = fitter.fit(s, nominal_base(0.46));
  ASSERT_TRUE(f.fitted);
  EXPECT_EQ(clock_hour(f.inward_clock_rad), 4);
  EXPECT_GT(f.inward_depth_m, 0.03);  // the third-deepest of three neighbours: under the 4 cm peak
  EXPECT_LT(f.inward_depth_m, 0.045);
  EXPECT_NEAR(f.circle.radius_m, 0.23, 0.003);  // the dent is down-weighted, not averaged in
  EXPECT_EQ(clock_hour(f.max_inward_clock_rad), 4);
}

// A narrow deep dent (30 deg, 40 % of r, four beams at 7.2 deg) reads at the depth of its deepest
// sampled point against the base, and the shape keeps the undented wall's centre.
TEST(SectionFitter, ANarrowDeepDentReadsAtItsDeepestSampledPoint) {
  const double width = kPi / 6.0, depth = 0.06;
  double sampled = 0.0;  // the deepest point the 50 beams hit
  const auto dented = [&](double t, double) {
    const double d = std::remainder(t, 2.0 * kPi);
    const double inward =
        std::abs(d) < width / 2 ? depth * 0.5 * (1.0 + std::cos(2.0 * kPi * d / width)) : 0.0;
    sampled = std::max(sampled, inward);
    return 0.15 - inward;
  };
  const Section s = make_section(50, dented, Eigen::Vector2d::Zero(), 0.002);
  const SectionFit f = SectionFitter().fit(s, nominal_base(0.30));
  ASSERT_TRUE(f.fitted);
  EXPECT_NEAR(f.max_inward_deviation_m, sampled, 0.004);
  EXPECT_EQ(clock_hour(f.max_inward_clock_rad), 12);
  EXPECT_LT(f.circle.centre_m.norm(), 0.002);
}

TEST(SectionFitter, TaperAlongTheHelixIsRemovedAndTheSectionReportedAtItsMeanStation) {
  SectionFitter fitter;
  // The radius shrinks 5 cm per metre; the window spans 0.3 m of pipe: 1.5 cm from start to end.
  const Section s = make_section(
      40, [](double, double st) { return 0.23 - 0.05 * (st - 5.0); }, Eigen::Vector2d::Zero(), 0.0, 1, 0.3);
  const SectionFit f = fitter.fit(s, nominal_base(0.46));
  ASSERT_TRUE(f.reliable()) << f.reasons();
  EXPECT_NEAR(f.taper, -0.05, 0.005);
  EXPECT_NEAR(f.d_mean_m, 2.0 * (0.23 - 0.05 * 0.15), 0.001);
  EXPECT_LT(f.inward_depth_m, 0.003);  // the seam between the first and the last ping is gone
}

TEST(SectionFitter, BuilderFlagsStopTheFitAndReasonsAreKept) {
  SectionFitter fitter;
  Section s = make_section(40, [](double, double) { return 0.23; });
  s.flags = static_cast<SectionFlags>(SectionFlag::CoverageGap);
  const SectionFit f = fitter.fit(s, nominal_base(0.46));
  EXPECT_FALSE(f.fitted);
  EXPECT_FALSE(f.reliable());
  EXPECT_EQ(f.reasons(), "coverage_gap");
  EXPECT_EQ(f.d_mean_m, 0.0);
  EXPECT_EQ(f.deflection_pct, 0.0);
}

TEST(SectionFitter, RadiusFarFromNominalIsFlagged) {
  SectionFitOptions o;
  o.nominal_diameter_m = 0.9;  // configured for a 0.9 m pipe; the points say 0.46 m
  SectionFitter fitter(o);
  const SectionFit f = fitter.fit(make_section(40, [](double, double) { return 0.23; }), nominal_base(0.9));
  EXPECT_TRUE(f.fitted);
  EXPECT_FALSE(f.reliable());
  EXPECT_EQ(f.reasons(), "radius_far_from_points");
}

TEST(SectionFitter, GarbagePointsAreTooManyOutliers) {
  SectionFitter fitter;
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  Section s = make_section(40, [](double, double) { return 0.23; });
  for (std::size_t i = 0; i < 40; ++i) s.points[i].pipe_m = Eigen::Vector2d(u(gen), u(gen));
  const SectionFit f = fitter.fit(s, nominal_base(0.46));
  EXPECT_FALSE(f.reliable()) << f.reasons();
}

TEST(SectionFitter, OptionsNameTheBrokenField) {
  SectionFitOptions o;
  o.bins = 70;
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "SectionFitOptions::bins = 70: must be a multiple of 4 in [8, kMaxBins]");
  EXPECT_THROW(SectionFitter{o}, std::invalid_argument);
}

TEST(ClockHour, RoundsToTheNearestHourWithTwelveAtTheTop) {
  EXPECT_EQ(clock_hour(0.0), 12);
  EXPECT_EQ(clock_hour(kPi / 2), 3);
  EXPECT_EQ(clock_hour(kPi), 6);
  EXPECT_EQ(clock_hour(1.5 * kPi), 9);
  EXPECT_EQ(clock_hour(2.0 * kPi - 0.01), 12);
  EXPECT_EQ(clock_hour(-kPi / 2), 9);
}

TEST(SectionConventions, EveryCsvMetricNamesItsConvention) {
  int found = 0;
  for (const auto& [field, text] : section_conventions()) {
    if (field == "ovality_pct") {
      EXPECT_NE(text.find("F1216"), std::string_view::npos);
      ++found;
    }
    if (field == "out_of_roundness_pct") {
      EXPECT_NE(text.find("ISO 3162"), std::string_view::npos);
      ++found;
    }
    if (field == "d_mean_m" || field == "d_min_m" || field == "d_max_m" || field == "area_loss_pct") ++found;
  }
  EXPECT_EQ(found, 6);
}

}  // namespace
}  // namespace pipescan::core
