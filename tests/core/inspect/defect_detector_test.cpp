// Defect detector: rules per section, classification (MSC / DFE / DFBI), minimum length, merging,
// unreliable sections, grades and clock positions; on sections fitted from synthetic shapes.
#include "pipescan/core/inspect/defect_detector.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <random>
#include <vector>

#include "pipescan/core/inspect/base_diameter.h"

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kD = 0.46;

using Shape = std::function<double(double clock_rad)>;

// A fitted section at `station_m` of a pipe whose wall is `shape` (40 points, 2 mm noise).
SectionFit fitted(double station_m, const Shape& shape, unsigned seed = 1) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> noise(0.0, 0.002);
  Section s;
  s.point_count = s.pings = 40;
  s.station_m = s.station_start_m = s.station_end_m = station_m;
  for (std::size_t i = 0; i < 40; ++i) {
    const double t = 2.0 * kPi * (static_cast<double>(i) + 0.5) / 40.0;
    s.points[i].pipe_m = (shape(t) + noise(gen)) * Eigen::Vector2d(std::sin(t), std::cos(t));
    s.points[i].station_m = station_m;
  }
  SectionFitOptions o;
  o.nominal_diameter_m = kD;
  SectionFitter fitter(o);
  return fitter.fit(s, {kD, polygon_area_m2(kD, 72), BaseSource::Nominal});
}

Shape round(double r) {
  return [r](double) { return r; };
}
Shape oval(double a, double b, double major_clock) {
  return [=](double t) {
    const double p = t - major_clock;
    return a * b / std::sqrt(std::pow(b * std::cos(p), 2) + std::pow(a * std::sin(p), 2));
  };
}
Shape dent(double depth, double clock, double width = 1.2) {
  return [=](double t) {
    const double d = std::remainder(t - clock, 2.0 * kPi);
    return 0.23 - (std::abs(d) < width / 2 ? depth * 0.5 * (1.0 + std::cos(2.0 * kPi * d / width)) : 0.0);
  };
}

// Feed sections every 0.07 m from `from_m` to `to_m` with `inside` shape on [a, b], round elsewhere.
std::vector<Defect> run(DefectDetector& det, double a, double b, const Shape& inside, double to_m = 6.0) {
  std::vector<Defect> out;
  unsigned seed = 1;
  for (double s = 0.0; s <= to_m; s += 0.07) {
    const SectionFit f = fitted(s, s >= a && s <= b ? inside : round(0.23), seed++);
    for (const Defect& d : det.update(f)) out.push_back(d);
  }
  for (const Defect& d : det.finish()) out.push_back(d);
  return out;
}

TEST(DefectDetector, RoundCleanPipeGivesNothing) {
  DefectDetector det;
  EXPECT_TRUE(run(det, 0.0, 6.0, round(0.23)).empty());
}

TEST(DefectDetector, ConstrictionRingIsMscWithItsAreaLossExtentAndGrade) {
  DefectDetector det;
  const auto defects = run(det, 2.0, 3.0, round(0.23 * 0.9));  // 10 % radius loss: 19 % area
  ASSERT_EQ(defects.size(), 1u);
  const Defect& d = defects[0];
  EXPECT_EQ(d.kind, DefectKind::Constriction);
  EXPECT_EQ(pacp_code(d.kind), "MSC");
  EXPECT_NEAR(d.start_m, 2.0, 0.07);
  EXPECT_NEAR(d.end_m, 3.0, 0.07);
  EXPECT_NEAR(d.max_value, 19.0, 1.0);  // 100 (1 - 0.9^2)
  EXPECT_NEAR(d.max_deflection_pct, 10.0, 0.7);
  EXPECT_EQ(d.severity, 3);  // 10..20 %
}

TEST(DefectDetector, ShortConstrictionBelowTheMinimumLengthIsDropped) {
  DefectDetector det;
  EXPECT_TRUE(run(det, 2.0, 2.1, round(0.23 * 0.9)).empty());
}

TEST(DefectDetector, OvalSectionIsDfeWithItsMinorAxisClocks) {
  DefectDetector det;
  const double k = 1.15;  // area-preserving, major axis at 3 o'clock: compressed top and bottom
  const auto defects = run(det, 1.0, 3.0, oval(0.23 * std::sqrt(k), 0.23 / std::sqrt(k), kPi / 2));
  ASSERT_EQ(defects.size(), 1u);
  const Defect& d = defects[0];
  EXPECT_EQ(d.kind, DefectKind::Elliptical);
  EXPECT_EQ(pacp_code(d.kind), "DFE");
  EXPECT_EQ(d.clock, 12);
  EXPECT_EQ(d.clock_opposite, 6);
  EXPECT_GT(d.max_value, 6.0);
  EXPECT_LT(d.max_value, 8.5);
  EXPECT_LT(d.max_area_loss_pct, 1.0);  // an oval keeps its area: not a constriction
}

TEST(DefectDetector, LocalDentIsDfbiAtItsClockNotAConstrictionOrAnOval) {
  DefectDetector det;
  const auto defects = run(det, 2.0, 2.3, dent(0.05, 2.0 / 12.0 * 2.0 * kPi));
  ASSERT_EQ(defects.size(), 1u);
  const Defect& d = defects[0];
  EXPECT_EQ(d.kind, DefectKind::InwardBulge);
  EXPECT_EQ(pacp_code(d.kind), "DFBI");
  EXPECT_EQ(d.clock, 2);
  EXPECT_GT(d.max_value, 8.0);  // 5 cm of 0.46 m = 10.9 %, the three-point minimum a little less
  EXPECT_LT(d.max_value, 11.5);
}

TEST(DefectDetector, NeighboursMergeAcrossShortGapsAndUnreliableSections) {
  DefectDetector det;
  std::vector<Defect> out;
  unsigned seed = 1;
  for (double s = 0.0; s <= 6.0; s += 0.07) {
    const bool in_first = s >= 1.0 && s <= 2.0, in_second = s >= 2.2 && s <= 3.0;  // 0.2 m clean gap
    SectionFit f = fitted(s, in_first || in_second ? round(0.207) : round(0.23), seed++);
    if (s > 1.4 && s < 1.6) f.flags |= static_cast<SectionFlags>(SectionFlag::CoverageGap);
    for (const Defect& d : det.update(f)) out.push_back(d);
  }
  for (const Defect& d : det.finish()) out.push_back(d);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_NEAR(out[0].start_m, 1.0, 0.07);
  EXPECT_NEAR(out[0].end_m, 3.0, 0.07);
}

// Sections every 0.3 m whose windows span a 1.2 m helix pitch (a fast pass with a slow head).
std::vector<Defect> run_long_pitch(double a, double b, const Shape& inside) {
  DefectDetector det;
  std::vector<Defect> out;
  unsigned seed = 1;
  for (double s = 0.0; s <= 8.0; s += 0.3) {
    SectionFit f = fitted(s, s >= a && s <= b ? inside : round(0.23), seed++);
    f.station_start_m = s - 0.6;
    f.station_end_m = s + 0.6;
    for (const Defect& d : det.update(f)) out.push_back(d);
  }
  for (const Defect& d : det.finish()) out.push_back(d);
  return out;
}

TEST(DefectDetector, SectionsFartherApartThanTheMergeGapStillMergeWhenTheirWindowsOverlap) {
  const auto defects = run_long_pitch(2.0, 4.0, round(0.23 * 0.9));
  ASSERT_EQ(defects.size(), 1u);
  EXPECT_EQ(defects[0].kind, DefectKind::Constriction);
  EXPECT_NEAR(defects[0].start_m, 2.0, 0.3);
  EXPECT_NEAR(defects[0].end_m, 4.0, 0.3);
}

TEST(DefectDetector, AnOvalShorterThanATurnOfPipeIsNotADeformation) {
  const double k = 1.15;
  const Shape ellipse = oval(0.23 * std::sqrt(k), 0.23 / std::sqrt(k), kPi / 2);
  EXPECT_TRUE(run_long_pitch(2.0, 2.7, ellipse).empty());  // 3 sections over 0.6 m, the pitch 1.2 m
  const auto defects = run_long_pitch(2.0, 5.0, ellipse);
  ASSERT_EQ(defects.size(), 1u);
  EXPECT_EQ(defects[0].kind, DefectKind::Elliptical);
}

// A section too thin in coverage to fit (a coverage gap) whose points lie on a circle of radius r.
SectionFit unfitted(double station_m, double r) {
  Section s;
  s.point_count = s.pings = 20;
  s.station_m = station_m;
  s.station_start_m = station_m - 0.2;
  s.station_end_m = station_m + 0.2;
  s.flags = static_cast<SectionFlags>(SectionFlag::CoverageGap);
  for (std::size_t i = 0; i < 20; ++i) {
    const double t = kPi * (static_cast<double>(i) + 0.5) / 20.0;  // one half of the wall only
    s.points[i].pipe_m = r * Eigen::Vector2d(std::sin(t), std::cos(t));
    s.points[i].station_m = station_m;
  }
  SectionFitOptions o;
  o.nominal_diameter_m = kD;
  return SectionFitter(o).fit(s, {kD, polygon_area_m2(kD, 72), BaseSource::Nominal});
}

TEST(DefectDetector, AStretchTooThinToMeasureInsideTheBaseIsFlaggedWithHowFar) {
  DefectDetector det;
  std::vector<Defect> out;
  for (double s = 0.0; s <= 6.0; s += 0.1) {
    const bool inside = s >= 2.0 && s <= 3.0;
    const SectionFit f = inside               ? unfitted(s, 0.23 * 0.85)
                         : s > 1.0 && s < 4.0 ? unfitted(s, 0.23)
                                              : fitted(s, round(0.23));
    ASSERT_FALSE(inside && f.reliable());
    for (const Defect& d : det.update(f)) out.push_back(d);
  }
  for (const Defect& d : det.finish()) out.push_back(d);
  ASSERT_EQ(out.size(), 1u);  // the unfitted stretch at the nominal radius is not flagged
  EXPECT_EQ(out[0].kind, DefectKind::InsideNotMeasured);
  EXPECT_EQ(to_string(out[0].kind), "wall_inside_not_measured");
  EXPECT_NEAR(out[0].start_m, 2.0, 0.1);
  EXPECT_NEAR(out[0].end_m, 3.0, 0.1);
  EXPECT_NEAR(out[0].max_value, 15.0, 0.5);  // the median point radius 15 % inside
  EXPECT_EQ(value_name(out[0].kind), "median_radius_loss_pct");
}

TEST(DefectDetector, GradesFollowTheLimits) {
  DefectDetector det;
  EXPECT_EQ(det.grade(2.0), 1);
  EXPECT_EQ(det.grade(5.0), 2);
  EXPECT_EQ(det.grade(12.0), 3);
  EXPECT_EQ(det.grade(25.0), 4);
  EXPECT_EQ(det.grade(45.0), 5);
}

TEST(DefectDetector, JudgeIgnoresUnreliableSections) {
  DefectDetector det;
  SectionFit f = fitted(1.0, round(0.18));
  EXPECT_TRUE(det.judge(f).constricted);
  f.flags |= static_cast<SectionFlags>(SectionFlag::TooManyOutliers);
  const SectionVerdict v = det.judge(f);
  EXPECT_FALSE(v.constricted || v.elliptical || v.inward_bulge);
}

TEST(DefectDetector, OptionsNameTheBrokenFieldAndRulesAreDescribed) {
  DefectDetectorOptions o;
  o.grade_limits_pct = {5.0, 4.0, 20.0, 30.0};
  const auto errors = validate(o);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "DefectDetectorOptions::grade_limits_pct = 4: must be increasing");
  EXPECT_THROW(DefectDetector{o}, std::invalid_argument);
  EXPECT_NE(describe_rules({}).find("DFE"), std::string::npos);
}

TEST(BaseDiameter, CleanSectionsReplaceTheNominalOnceEnoughWereSeen) {
  BaseDiameterOptions o;
  o.nominal_diameter_m = kD;
  o.min_clean_sections = 5;
  BaseDiameterTracker base(o);
  EXPECT_EQ(base.current().source, BaseSource::Nominal);
  EXPECT_NEAR(base.current().area_m2, polygon_area_m2(kD, 72), 1e-15);
  // The pipe is really 0.454 m (1.3 % under nominal): clean, so it becomes the base.
  for (int i = 0; i < 5; ++i)
    EXPECT_TRUE(base.add(fitted(0.1 * i, round(0.227), static_cast<unsigned>(i + 1))));
  EXPECT_FALSE(base.add(fitted(1.0, round(0.20))));            // constricted: not clean
  EXPECT_FALSE(base.add(fitted(1.1, oval(0.25, 0.21, 0.0))));  // oval: not clean
  const SectionBase b = base.current();
  EXPECT_EQ(b.source, BaseSource::CleanSections);
  EXPECT_NEAR(b.diameter_m, 0.454, 0.002);
  EXPECT_EQ(to_string(b.source), "clean_sections");
}

// A defect just over its threshold, within its uncertainty, is listed as possible and not graded; the
// same defect well over it is flagged with a grade; each states its value's uncertainty.
TEST(DefectDetector, ADefectWithinItsUncertaintyOfTheThresholdIsPossibleAndUngraded) {
  // The ring loses 19 % of its area, 1 pp over the threshold: 2 mm noise on 40 points gives an area
  // loss sd of ~0.3 pp, so a margin of 3-4 sigma.
  auto ring_with_margin = [](double flag_margin_sigmas) {
    DefectDetectorOptions o;
    o.constriction_area_loss_pct = 18.0;
    o.constriction_deflection_pct = 10.5;  // its 10 % deflection: under this rule
    o.flag_margin_sigmas = flag_margin_sigmas;
    DefectDetector det(o);
    const auto defects = run(det, 2.0, 3.0, round(0.23 * 0.9));
    EXPECT_EQ(defects.size(), 1u);
    return defects.empty() ? Defect{} : defects[0];
  };
  const Defect possible = ring_with_margin(10.0);
  EXPECT_TRUE(possible.possible);
  EXPECT_EQ(status(possible), "possible");
  EXPECT_EQ(possible.severity, 0);
  EXPECT_GT(possible.max_value_sd, 0.1);
  EXPECT_LT(possible.max_value_sd, 1.0);
  EXPECT_GT(possible.margin_sigmas, 1.0);
  EXPECT_LT(possible.margin_sigmas, 10.0);
  const Defect flagged = ring_with_margin(1.0);
  EXPECT_FALSE(flagged.possible);
  EXPECT_EQ(status(flagged), "flagged");
  EXPECT_EQ(flagged.severity, 3);
}

// The clean sections' mean states its uncertainty from their scatter, counting the overlapping
// sections of one window as one.
TEST(BaseDiameter, TheCleanMeanCarriesItsScatterOverTheIndependentSections) {
  BaseDiameterOptions o;
  o.min_clean_sections = 8;
  o.sections_per_window = 2.0;
  BaseDiameterTracker base(o);
  const double diameters[] = {0.452, 0.456};  // scatter sd 2 mm
  for (int i = 0; i < 8; ++i) {
    SectionFit f = fitted(0.1 * i, round(0.227), static_cast<unsigned>(i + 1));
    f.d_mean_m = diameters[i % 2];
    ASSERT_TRUE(base.add(f));
  }
  const SectionBase b = base.current();
  EXPECT_NEAR(b.diameter_m, 0.454, 1e-12);
  EXPECT_NEAR(b.diameter_sd_m, 0.002 / 2.0, 1e-9);  // 8 sections, 2 a window: 4 independent
  EXPECT_NEAR(b.area_sd_m2 / b.area_m2, 2.0 * b.diameter_sd_m / b.diameter_m, 1e-12);
}

TEST(BaseDiameter, PolygonAreaIsTheRegularPolygonOnTheCircle) {
  // 72-gon: 1/2 * 72 * r^2 * sin(5 deg) = 0.99873 pi r^2.
  EXPECT_NEAR(polygon_area_m2(0.46, 72) / (kPi * 0.23 * 0.23), 0.998731, 1e-6);
}

}  // namespace
}  // namespace pipescan::core
