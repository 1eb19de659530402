#include "pipescan/viz/sonar_fan.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "headless_gui.h"

namespace pipescan::viz {
namespace {

constexpr double kPi = std::numbers::pi;

// A full turn of 40 profiles whose only echo is at sample `echo`: a ring of that range.
std::vector<std::uint8_t> ring_profile(std::size_t samples, std::size_t echo) {
  std::vector<std::uint8_t> v(samples, 0);
  for (std::size_t i = echo; i < echo + 6 && i < samples; ++i) v[i] = 255;
  return v;
}

// Range rings stand at round ranges: 0.575 m at the edge gives rings at 0.2 and 0.4 m, none between.
// Reusing one fan (clear()) draws what a fresh one draws.
TEST(SonarFan, RangeRingsStandAtRoundRangesAndClearStartsAfresh) {
  test::ensure_headless_gui();
  SonarFanOptions options;
  options.size_px = 400;
  options.max_range_m = 0.575;
  options.ring_count = 4;
  SonarFan fan(options);
  const QImage image = fan.render();
  const auto lit_at = [&](double r_m) {
    const int col = 200 + static_cast<int>(std::lround(r_m / 0.575 * 200.0));
    int lit = 0;
    for (int c = col - 1; c <= col + 1; ++c) lit = std::max(lit, qGray(image.pixel(std::min(c, 399), 200)));
    return lit;
  };
  EXPECT_GT(lit_at(0.2), 40);
  EXPECT_GT(lit_at(0.4), 40);
  EXPECT_LT(lit_at(0.3), 10);
  EXPECT_LT(lit_at(0.144), 10);  // where a quarter of the edge range would have put one
  const auto data = ring_profile(400, 200);
  core::SonarProfile p;
  p.sample_period_s = 2e-6;
  p.intensity = data;
  fan.add_profile(p, 0.3);
  fan.add_point(0.0, 0.1);
  fan.clear();
  EXPECT_EQ(fan.render(), image);
}

// A wall of markers just inside the 0.2 m ring's top, where its label used to be: the label moves to
// a clear place on its ring, and no label box holds a marker.
TEST(SonarFan, RingLabelsAvoidTheWallPoints) {
  test::ensure_headless_gui();
  SonarFanOptions options;
  options.size_px = 400;
  options.max_range_m = 0.575;
  options.ring_count = 4;
  SonarFan fan(options);
  (void)fan.render();
  ASSERT_FALSE(fan.ring_label_boxes().empty());
  const QRectF free_place = fan.ring_label_boxes().front();
  for (int k = -20; k <= 20; ++k)
    for (double r : {0.16, 0.17, 0.18, 0.19}) fan.add_point(0.01 * k, r);  // head 0 at 12 o'clock
  (void)fan.render();
  std::vector<QPointF> markers;
  for (int k = -20; k <= 20; ++k)
    for (double r : {0.16, 0.17, 0.18, 0.19}) {
      double x = 0, z = 0, px = 0, py = 0;
      fan.to_display(0.01 * k, r, x, z);
      fan.to_pixel(x, z, px, py);
      markers.emplace_back(px, py);
    }
  bool moved = false;
  for (const QRectF& box : fan.ring_label_boxes()) {
    for (const QPointF& m : markers) EXPECT_FALSE(box.contains(m)) << m.x() << "," << m.y();
    moved = moved || box != free_place;
  }
  EXPECT_TRUE(moved) << "the 0.2 m label stayed under the markers";
}

TEST(SonarFan, AFullTurnWithOneEchoDrawsARingAtThatRange) {
  SonarFanOptions options;
  options.size_px = 400;
  options.ring_count = 0;
  options.colour_map = ColourMap::Gray;
  SonarFan fan(options);
  const auto data = ring_profile(400, 200);  // 400 samples; echo at half the range
  for (int k = 0; k < 40; ++k) {
    core::SonarProfile p;
    p.angle_rad = k * 2 * kPi / 40;
    p.sample_period_s = 2e-6;  // 1.5 mm a sample at 1500 m/s: 0.6 m range
    p.intensity = data;
    fan.add_profile(p, 2 * kPi / 40);
  }
  EXPECT_NEAR(fan.max_range_m(), 0.6, 1e-9);
  const QImage image = fan.render();
  ASSERT_EQ(image.width(), 400);
  // Half the range is 100 px from the centre (200 px = 0.6 m): bright there, dark elsewhere.
  for (double phi = 0; phi < 2 * kPi; phi += 0.3) {
    const int col = static_cast<int>(200 + 101 * std::sin(phi));
    const int row = static_cast<int>(200 - 101 * std::cos(phi));
    EXPECT_GT(qGray(image.pixel(col, row)), 200) << phi;
    const int col_in = static_cast<int>(200 + 60 * std::sin(phi));
    const int row_in = static_cast<int>(200 - 60 * std::cos(phi));
    EXPECT_LT(qGray(image.pixel(col_in, row_in)), 30) << phi;
  }
}

TEST(SonarFan, HeadAngleZeroIsDrawnAtTheConfiguredClockHour) {
  SonarFanOptions options;
  options.size_px = 200;
  options.ring_count = 0;
  options.colour_map = ColourMap::Gray;
  options.zero_clock_hour = 3.0;  // angle 0 points right
  SonarFan fan(options);
  const auto data = ring_profile(100, 50);
  core::SonarProfile p;
  p.angle_rad = 0.0;
  p.sample_period_s = 2e-6;
  p.intensity = data;
  fan.add_profile(p, 0.1);
  const QImage image = fan.render();
  EXPECT_GT(qGray(image.pixel(151, 100)), 200);  // to the right of the centre
  EXPECT_LT(qGray(image.pixel(100, 49)), 30);    // not above it
  double x = 0, z = 0;
  fan.to_display(kPi / 2, 1.0, x, z);  // clockwise quarter turn from 3 o'clock: 6 o'clock
  EXPECT_NEAR(x, 0.0, 1e-12);
  EXPECT_NEAR(z, -1.0, 1e-12);
}

TEST(SonarFan, InvalidOptionsAreRejectedWithTheField) {
  SonarFanOptions options;
  options.size_px = 3;
  const auto errors = validate(options);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("SonarFanOptions::size_px = 3"), std::string::npos);
  EXPECT_THROW(SonarFan{options}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::viz
