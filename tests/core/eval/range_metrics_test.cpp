#include "pipescan/core/eval/range_metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace pipescan::core {
namespace {

TEST(RangeMetrics, ComputesRmseMaeP95AndDetectionRate) {
  RangeMetricsAccumulator acc;
  // Errors +0.01, -0.02, +0.03 on three detected pings; one miss; one false detection.
  acc.add(1.00, 1.01);
  acc.add(2.00, 1.98);
  acc.add(0.50, 0.53);
  acc.add(0.70, std::nullopt);
  acc.add(std::nullopt, 0.4);
  acc.add(std::nullopt, std::nullopt);
  const RangeMetrics m = acc.result();
  EXPECT_EQ(m.pings, 6u);
  EXPECT_EQ(m.with_wall, 4u);
  EXPECT_EQ(m.detected, 3u);
  EXPECT_EQ(m.false_detections, 1u);
  EXPECT_DOUBLE_EQ(m.detection_rate(), 0.75);
  // Independent: sqrt((1e-4 + 4e-4 + 9e-4) / 3), (0.01 + 0.02 + 0.03) / 3, nearest rank ceil(0.95*3)=3 -> 0.03.
  EXPECT_NEAR(*m.rmse_m, std::sqrt(14e-4 / 3.0), 1e-12);
  EXPECT_NEAR(*m.mae_m, 0.02, 1e-12);
  EXPECT_NEAR(*m.p95_abs_error_m, 0.03, 1e-12);
  EXPECT_NEAR(*m.mean_error_m, 0.02 / 3.0, 1e-12);
}

TEST(RangeMetrics, CountsTheRangesWithinTheTolerance) {
  RangeMetricsAccumulator acc;
  acc.add(1.00, 1.02);  // 2 cm: right
  acc.add(1.00, 0.95);  // 5 cm: wrong
  acc.add(1.00, 1.0);   // exact
  acc.add(std::nullopt, 0.3);
  const RangeMetrics m = acc.result();
  EXPECT_EQ(m.within_tolerance, 2u);
  EXPECT_DOUBLE_EQ(RangeMetrics::kTolerance_m, 0.03);
}

TEST(RangeMetrics, NoDetectionsGivesNoErrorFigures) {
  RangeMetricsAccumulator acc;
  acc.add(1.0, std::nullopt);
  const RangeMetrics m = acc.result();
  EXPECT_FALSE(m.rmse_m.has_value());
  EXPECT_DOUBLE_EQ(m.detection_rate(), 0.0);
}

}  // namespace
}  // namespace pipescan::core
