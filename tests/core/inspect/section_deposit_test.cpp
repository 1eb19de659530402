// Settled deposits in section fits: a level top in the lower part is found, measured against the wall
// and kept out of the shape; a round pipe, an oval and a dent at the invert have none.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_fit.h"

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kR = 0.3;
constexpr std::size_t kPoints = 40;  // a 10-gradian scan

// n points of a turn on r(theta) about the origin with radial noise, stations station_m + [0, length_m).
template <class RadiusFn>
Section section_of(RadiusFn radius, double noise_m, unsigned seed, double station_m = 5.0,
                   double length_m = 0.0) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal(0.0, noise_m);
  Section s;
  s.point_count = s.pings = kPoints;
  for (std::size_t i = 0; i < kPoints; ++i) {
    const double t = 2.0 * kPi * (static_cast<double>(i) + 0.3) / static_cast<double>(kPoints);
    s.points[i].pipe_m = (radius(t) + normal(gen)) * Eigen::Vector2d(std::sin(t), std::cos(t));
    s.points[i].station_m = station_m + length_m * static_cast<double>(i) / static_cast<double>(kPoints);
  }
  s.station_m = station_m + 0.5 * length_m;
  s.station_start_m = station_m;
  s.station_end_m = station_m + length_m;
  return s;
}

// A round wall with a level top h above the invert.
double silted(double t, double h) {
  const double down = -std::cos(t);
  return down > 0.0 ? std::min(kR, (kR - h) / down) : kR;
}

// The wall's area below the top of a round pipe: a circular segment.
double segment_m2(double h) {
  const double half = std::acos((kR - h) / kR);
  return kR * kR * (half - std::sin(half) * std::cos(half));
}

SectionBase base() { return {2 * kR, polygon_area_m2(2 * kR, 72), BaseSource::Nominal}; }

TEST(SectionDeposit, ALevelTopIsMeasuredAgainstTheWallAndLeftOutOfTheShape) {
  SectionFitOptions o;
  o.nominal_diameter_m = 2 * kR;
  SectionFitter fitter(o);
  for (double h : {0.045, 0.09, 0.15}) {
    const SectionFit f = fitter.fit(section_of([&](double t) { return silted(t, h); }, 0.003, 7), base());
    ASSERT_TRUE(f.fitted && f.reliable()) << h << " " << f.reasons();
    ASSERT_TRUE(f.deposit) << h;
    EXPECT_NEAR(f.deposit_height_m, h, 0.006) << h;
    EXPECT_NEAR(f.deposit_height_pct, 100 * h / (2 * kR), 1.0) << h;
    EXPECT_NEAR(f.deposit_area_m2, segment_m2(h), 0.15 * segment_m2(h) + 0.001) << h;
    EXPECT_NEAR(f.flow_area_m2, kPi * kR * kR - segment_m2(h), 0.01) << h;
    // The wall is the pipe's: round, its full size, no dent where the deposit lies.
    EXPECT_NEAR(f.d_mean_m, 2 * kR, 0.01) << h;
    EXPECT_LT(f.ovality_pct, 1.5) << h;
    EXPECT_LT(f.area_loss_pct, 2.0) << h;
    EXPECT_LT(f.inward_depth_m, 0.012) << h;
    EXPECT_GT(f.sd.deposit_height_m, 0.0) << h;
  }
}

TEST(SectionDeposit, RoundOvalAndAnInvertDentHaveNone) {
  SectionFitOptions o;
  o.nominal_diameter_m = 2 * kR;
  SectionFitter fitter(o);
  const SectionFit round = fitter.fit(section_of([](double) { return kR; }, 0.003, 3), base());
  EXPECT_FALSE(round.deposit);
  EXPECT_NEAR(round.flow_area_m2, round.area_m2, 1e-12);
  // A 10 % oval with its minor axis vertical: its bottom is curved, not level.
  const double a = kR * 1.1, b = kR / 1.1;
  const SectionFit oval = fitter.fit(
      section_of(
          [&](double t) { return a * b / std::hypot(b * std::sin(t - kPi / 2), a * std::cos(t - kPi / 2)); },
          0.003, 4),
      base());
  EXPECT_FALSE(oval.deposit);
  // A 60-degree dent 5 cm deep at 6 o'clock: a hump, neither level nor whole.
  const SectionFit dent =
      fitter.fit(section_of(
                     [](double t) {
                       const double u = std::remainder(t - kPi, 2 * kPi);
                       return std::abs(u) < kPi / 6 ? kR - 0.05 * 0.5 * (1 + std::cos(6 * u)) : kR;
                     },
                     0.003, 5),
                 base());
  EXPECT_FALSE(dent.deposit);
  EXPECT_GT(dent.inward_depth_m, 0.03);
}

TEST(SectionDeposit, TheDetectorReportsOneDepositWithItsVolumeAndNoWallFlag) {
  SectionFitOptions o;
  o.nominal_diameter_m = 2 * kR;
  SectionFitter fitter(o);
  DefectDetector detector;
  std::vector<Defect> out;
  const double h = 0.09;
  // 4 m of pipe, sections every 0.075 m, the deposit from 1 to 3 m.
  for (int k = 0; k < 54; ++k) {
    const double s = 0.075 * k;
    const double here = s >= 1.0 && s <= 3.0 ? h : 0.0;
    const SectionFit f = fitter.fit(
        section_of([&](double t) { return here > 0 ? silted(t, here) : kR; }, 0.003, 100 + k, s), base());
    for (const Defect& d : detector.update(f)) out.push_back(d);
  }
  for (const Defect& d : detector.finish()) out.push_back(d);
  ASSERT_EQ(out.size(), 1u);
  const Defect& d = out[0];
  EXPECT_EQ(d.kind, DefectKind::Deposit);
  EXPECT_EQ(pacp_code(d.kind), "DSZ");
  EXPECT_NEAR(d.height_m, h, 0.005);
  EXPECT_NEAR(d.start_m, 1.0, 0.3);
  EXPECT_NEAR(d.end_m, 3.0, 0.3);
  EXPECT_NEAR(d.volume_m3, 2.0 * segment_m2(h), 0.15 * 2.0 * segment_m2(h));
  EXPECT_GT(d.volume_sd_m3, 0.0);
  EXPECT_FALSE(d.possible);
}

}  // namespace
}  // namespace pipescan::core
