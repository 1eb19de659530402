#include "pipescan/viz/plot.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "headless_gui.h"
#include "pipescan/viz/raster.h"

namespace pipescan::viz {
namespace {

class PlotTest : public testing::Test {
 protected:
  void SetUp() override { test::ensure_headless_gui(); }
};

// 400 x 300 px over data 0..10 on both axes, no legend.
PlotOptions ten_by_ten() {
  PlotOptions o;
  o.width_px = 400;
  o.height_px = 300;
  o.x_min = 0;
  o.x_max = 10;
  o.y_min = 0;
  o.y_max = 10;
  o.legend = false;
  return o;
}

TEST(NiceTicks, AreRoundNumbersCoveringTheRange) {
  EXPECT_EQ(nice_ticks(0.0, 1.0, 5), (std::vector<double>{0.0, 0.2, 0.4, 0.6, 0.8, 1.0}));
  EXPECT_EQ(nice_ticks(-3.0, 7.0, 5), (std::vector<double>{-2.0, 0.0, 2.0, 4.0, 6.0}));
  EXPECT_EQ(nice_ticks(0.0, 360.0, 6), (std::vector<double>{0.0, 100.0, 200.0, 300.0}));
  EXPECT_TRUE(nice_ticks(1.0, 1.0).empty());
}

TEST_F(PlotTest, SeriesAndBandsLandWhereTheirDataSays) {
  Plot plot(ten_by_ten());
  plot.add_band({6.0, 8.0, QColor(255, 0, 0), "alarm"});
  PlotSeries s;
  s.x = {0, 10};
  s.y = {2, 2};
  s.colour = QColor(0, 0, 255);
  s.width_px = 3;
  plot.add_series(s);
  const QImage image = plot.render();
  ASSERT_EQ(image.size(), QSize(400, 300));
  const QPointF on_line = plot.to_pixel(5, 2);
  EXPECT_EQ(image.pixelColor(on_line.toPoint()), QColor(0, 0, 255));
  const QPointF in_band = plot.to_pixel(3.3, 7.1);  // away from grid lines
  EXPECT_EQ(image.pixelColor(in_band.toPoint()), QColor(255, 0, 0));
  const QPointF outside = plot.to_pixel(3.3, 4.9);
  EXPECT_EQ(image.pixelColor(outside.toPoint()), QColor(255, 255, 255));
}

// A long series (many points per pixel column, as an hour of pings is) is drawn through each
// column's first, lowest, highest and last points: a signal alternating between 2 and 8 at every
// point must still paint the whole span 2..8 in every column, and a single spike must survive.
TEST_F(PlotTest, ALongSeriesKeepsEveryColumnsExtremes) {
  Plot plot(ten_by_ten());
  PlotSeries s;
  constexpr int kPoints = 200000;
  for (int i = 0; i < kPoints; ++i) {
    s.x.push_back(10.0 * i / kPoints);
    s.y.push_back(i % 2 == 0 ? 2.0 : 8.0);
  }
  s.y[kPoints * 3 / 4] = 9.5;  // one spike at x = 7.5
  s.colour = QColor(0, 0, 255);
  s.width_px = 1;
  plot.add_series(s);
  const QImage image = plot.render();
  // The line's colour, up to antialiasing: mostly blue.
  auto line_at = [&](double x, double y) {
    const QColor c = image.pixelColor(plot.to_pixel(x, y).toPoint());
    return c.blue() > 200 && c.red() < 80 && c.green() < 80;
  };
  for (const double x : {1.3, 4.1, 6.2, 8.7}) {
    for (const double y : {2.5, 5.1, 7.5}) EXPECT_TRUE(line_at(x, y)) << x << ", " << y;
    EXPECT_EQ(image.pixelColor(plot.to_pixel(x, 9.3).toPoint()), QColor(255, 255, 255)) << x;
  }
  // The spike is a sub-pixel-wide vertical line: antialiased over the two pixels around x = 7.5.
  const QPoint spike = plot.to_pixel(7.5, 9.0).toPoint();
  int tinted = 0;
  for (int dx = -1; dx <= 1; ++dx) tinted += image.pixelColor(spike + QPoint(dx, 0)).red() < 200 ? 1 : 0;
  EXPECT_GE(tinted, 1);
}

TEST_F(PlotTest, EqualAspectKeepsOneScale) {
  PlotOptions o;
  o.width_px = 600;
  o.height_px = 300;
  o.equal_aspect = true;
  Plot plot(o);
  PlotSeries s;
  s.x = {-1, 1};
  s.y = {-1, 1};
  plot.add_series(s);
  const QPointF a = plot.to_pixel(0, 0), b = plot.to_pixel(1, 1);
  EXPECT_NEAR(b.x() - a.x(), a.y() - b.y(), 1e-6);
}

}  // namespace
}  // namespace pipescan::viz

namespace pipescan::viz {
namespace {

TEST(Raster, ColourisesCellsAndMarksMissingOnes) {
  const std::vector<double> v = {0.0, 1.0, std::nan(""), 0.5};
  const QImage image = colourise(v, 2, 2, ColourMap::Gray, 0.0, 1.0, QColor(255, 0, 0));
  ASSERT_EQ(image.size(), QSize(2, 2));
  EXPECT_EQ(image.pixelColor(0, 0), QColor(0, 0, 0));
  EXPECT_EQ(image.pixelColor(1, 0), QColor(255, 255, 255));
  EXPECT_EQ(image.pixelColor(0, 1), QColor(255, 0, 0));
  EXPECT_EQ(qGray(image.pixel(1, 1)), 128);
  EXPECT_THROW(colourise(v, 3, 2, ColourMap::Gray, 0.0, 1.0), std::invalid_argument);
}

TEST_F(PlotTest, ARasterFillsTheChartAndTheColourBarShowsTheScale) {
  PlotOptions o;
  o.width_px = 500;
  o.height_px = 300;
  o.legend = false;
  Plot plot(o);
  const std::vector<double> v = {0.0, 1.0};  // left cell black, right cell white
  plot.set_raster({colourise(v, 1, 2, ColourMap::Gray, 0.0, 1.0), 0.0, 2.0, 0.0, 1.0});
  plot.set_colour_bar({ColourMap::Gray, 0.0, 1.0, "value"});
  const QImage image = plot.render();
  EXPECT_EQ(image.pixelColor(plot.to_pixel(0.3, 0.3).toPoint()), QColor(0, 0, 0));
  EXPECT_EQ(image.pixelColor(plot.to_pixel(1.7, 0.7).toPoint()), QColor(255, 255, 255));
  const auto l = plot.limits();
  EXPECT_DOUBLE_EQ(l[0], 0.0);
  EXPECT_DOUBLE_EQ(l[1], 2.0);
}

// The legend's key colour where the legend's first row would be in a corner (key at 18 x 4 px).
bool key_near(const QImage& image, QRectF corner_area, QColor key) {
  for (int y = static_cast<int>(corner_area.top()); y < corner_area.bottom(); ++y)
    for (int x = static_cast<int>(corner_area.left()); x < corner_area.right(); ++x)
      if (image.pixelColor(x, y) == key) return true;
  return false;
}

TEST_F(PlotTest, TheLegendTakesTheCornerThatHidesTheFewestPoints) {
  PlotOptions o = ten_by_ten();
  o.legend = true;
  Plot plot(o);
  PlotSeries busy{"rising", {}, {}, QColor(0, 160, 0)};  // fills the top right and the bottom left
  for (int i = 0; i <= 100; ++i) busy.x.push_back(i / 10.0), busy.y.push_back(i / 10.0);
  plot.add_series(busy);
  const QImage image = plot.render();
  const QPointF top_left = plot.to_pixel(0, 10), top_right = plot.to_pixel(10, 10);
  EXPECT_TRUE(key_near(image, QRectF(top_left, QSizeF(40, 20)), QColor(0, 160, 0))) << "top left is free";
  EXPECT_FALSE(key_near(image, QRectF(top_right - QPointF(140, 0), QSizeF(40, 20)), QColor(0, 160, 0)));
  EXPECT_TRUE(plot.legend_shown());
}

TEST_F(PlotTest, ASmallPlotLeavesOutALegendThatWouldHideItsData) {
  PlotOptions o = ten_by_ten();
  o.legend = true;
  o.width_px = 220;
  o.height_px = 160;
  Plot plot(o);
  for (int k = 0; k < 6; ++k) {
    PlotSeries s{"a series with a long name " + std::to_string(k),
                 {0, 10},
                 {k + 2.0, k + 2.0},
                 QColor(10 * k, 0, 200)};
    plot.add_series(s);
  }
  EXPECT_FALSE(plot.legend_shown());
  EXPECT_EQ(plot.legend_entries().size(), 6U);
  plot.options().width_px = 1000;
  plot.options().height_px = 600;
  EXPECT_TRUE(plot.legend_shown());
}

TEST_F(PlotTest, ALongTitleStaysRightOfTheInsetAndInsideTheImage) {
  PlotOptions o = ten_by_ten();
  o.title = std::string(200, 'W');
  o.title_inset_left_px = 120;
  const QImage image = Plot(o).render();
  int inked_left = 0, inked = 0;
  for (int y = 4; y < 30; ++y)
    for (int x = 0; x < image.width(); ++x)
      if (image.pixelColor(x, y).lightness() < 128) (x < 120 ? inked_left : inked) += 1;
  EXPECT_EQ(inked_left, 0) << "nothing under the controls";
  EXPECT_GT(inked, 100) << "the title is drawn, elided";
}

}  // namespace
}  // namespace pipescan::viz
