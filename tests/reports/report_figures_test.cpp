// The deviation map's grid: one column per reliable section up to the cap; past it, each column
// pools its sections keeping the largest deviation, so a one-section dent stays on the map.
#include "pipescan/reports/report_figures.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

namespace pipescan::reports {
namespace {

// n reliable sections 0.1 m apart, all on the base circle but section `dent`, 20 mm inward at bins 10-12.
InspectionResult pipe_with_one_dent(std::size_t n, std::size_t dent) {
  InspectionResult r;
  r.section_bins = 72;
  r.section_profiles = SectionProfiles(72);
  for (std::size_t k = 0; k < n; ++k) {
    SectionRecord s;
    s.fit.index = k;
    s.fit.station_m = 0.1 * static_cast<double>(k);
    s.fit.fitted = true;
    s.fit.resize_bins(72);
    if (k == dent)
      for (std::size_t b = 10; b <= 12; ++b) s.fit.deviation_m[b] = -0.020;
    r.section_profiles.take(s.fit);
    r.sections.push_back(s);
  }
  return r;
}

double most_inward(const DeviationGrid& g) {
  double v = 0.0;
  for (const double x : g.values_mm) v = std::min(v, x);
  return v;
}

TEST(DeviationGrid, OneColumnPerSectionUpToTheCap) {
  const auto r = pipe_with_one_dent(40, 7);
  const DeviationGrid g = deviation_grid(r, 100);
  EXPECT_EQ(g.columns, 40);
  EXPECT_EQ(g.rows, 72);
  EXPECT_DOUBLE_EQ(g.station_last_m, 3.9);
  // Bin 11 of section 7 is row 72 - 1 - 11 = 60.
  EXPECT_DOUBLE_EQ(g.values_mm[60 * 40 + 7], -20.0);
  EXPECT_DOUBLE_EQ(g.values_mm[60 * 40 + 8], 0.0);
}

TEST(DeviationGrid, PoolingPastTheCapKeepsAOneSectionDent) {
  const auto r = pipe_with_one_dent(5400, 3111);  // an hour's sections
  const DeviationGrid g = deviation_grid(r);
  EXPECT_EQ(g.columns, kDeviationMapMaxColumns);
  EXPECT_DOUBLE_EQ(most_inward(g), -20.0);
  const std::size_t c = 3111 * static_cast<std::size_t>(kDeviationMapMaxColumns) / 5400;
  EXPECT_DOUBLE_EQ(g.values_mm[60 * static_cast<std::size_t>(g.columns) + c], -20.0);
  EXPECT_EQ(std::count_if(g.values_mm.begin(), g.values_mm.end(), [](double v) { return v < -1.0; }), 3);
}

}  // namespace
}  // namespace pipescan::reports
