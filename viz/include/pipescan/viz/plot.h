#pragma once
// A plain XY chart for reports and command figures: line or point series, horizontal threshold
// bands and lines, axes with "nice" ticks (1, 2, 5 x 10^k), axis labels, a title and a legend in the
// corner that hides the fewest points; texts too long for a small chart shrink, then are elided.
// Draws into any QPainter (a QImage for PNG, a QPdfWriter page for PDF) within a given rectangle,
// so one drawing serves both. Headless; not thread-safe.
#include <QColor>
#include <QImage>
#include <QPainter>
#include <QRectF>
#include <array>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pipescan/viz/colour_map.h"

namespace pipescan::viz {

struct PlotSeries {
  enum class Style { Line, Points };
  std::string name;
  std::vector<double> x, y;  // same length; non-finite values break a line
  QColor colour = QColor(31, 119, 180);
  Style style = Style::Line;
  double width_px = 1.5;  // line width, or point radius
};

// A shaded horizontal band y in [low, high] (e.g. a threshold zone), drawn under the series.
struct PlotBand {
  double low = 0.0, high = 0.0;
  QColor colour = QColor(255, 0, 0, 40);
  std::string label;
};

// An image drawn under the series, stretched over a data rectangle (row 0 at y_max): a waterfall,
// a deviation map. Pixels are not smoothed, so each cell stays a cell.
struct PlotRaster {
  QImage image;
  double x_min = 0.0, x_max = 1.0, y_min = 0.0, y_max = 1.0;
};

// What the legend lists: a series' name, a band's or a line's label, with its colour.
struct PlotLegendEntry {
  enum class Kind { Series, Band, Line };
  std::string label;
  QColor colour;
  Kind kind = Kind::Series;
};

// A vertical colour scale at the right of the chart for a raster's values.
struct ColourBar {
  ColourMap map = ColourMap::Viridis;
  double low = 0.0, high = 1.0;
  std::string label;
};

struct PlotOptions {
  int width_px = 800;
  int height_px = 450;
  std::string title, x_label, y_label;
  // Axis limits; unset = from the data (with 5 % margin).
  std::optional<double> x_min, x_max, y_min, y_max;
  bool legend = true;
  // Same scale on both axes (for cross-sections: circles stay round).
  bool equal_aspect = false;
  // Room kept free left of the title, for controls laid over the chart (a viewer's mode chooser).
  int title_inset_left_px = 0;
};

// "Nice" tick positions covering [low, high], about `target` of them.
std::vector<double> nice_ticks(double low, double high, int target = 6);

class Plot {
 public:
  explicit Plot(PlotOptions options = {});
  void add_series(PlotSeries series);
  void add_band(PlotBand band);
  void add_hline(double y, QColor colour, const std::string& label = "");
  void set_raster(PlotRaster raster);
  void set_colour_bar(ColourBar bar);
  // Renders into a fresh image of the options' size.
  QImage render() const;
  // Renders into part of any paint device.
  void render(QPainter& painter, const QRectF& area) const;
  // Data range after margins (x_min, x_max, y_min, y_max), as drawn.
  std::array<double, 4> limits() const;
  // Where a data point lands in an image from render() (for tests and overlays), and back.
  QPointF to_pixel(double x, double y) const;
  QPointF from_pixel(QPointF pixel) const;
  // The options, to resize or zoom a plot already built (a viewer's window).
  PlotOptions& options() { return options_; }
  std::vector<PlotLegendEntry> legend_entries() const;
  // Whether the legend fits at the options' size (a small plot leaves it out rather than hide data).
  bool legend_shown() const;
  // Where the last render() drew the legend (pixels; none when it was left out): an overlay drawn
  // over the plot, such as a viewer's cursor, keeps out of it.
  std::optional<QRectF> legend_box() const { return legend_box_; }

 private:
  // Where data lands: the drawn limits (x_min, x_max, y_min, y_max) and the plot area in pixels.
  struct Frame {
    std::array<double, 4> limits;
    QRectF area;
    QPointF px(double x, double y) const;
  };
  QRectF plot_area(const QRectF& area) const;
  // render()'s layers, bottom to top.
  void draw_underlay(QPainter& painter, const Frame& frame) const;  // raster and bands
  void draw_grid(QPainter& painter, const Frame& frame, const std::vector<double>& xt,
                 const std::vector<double>& yt) const;  // and the horizontal lines
  void draw_line(QPainter& painter, const Frame& frame, const PlotSeries& series) const;
  void draw_points(QPainter& painter, const Frame& frame, const PlotSeries& series) const;
  void draw_axes(QPainter& painter, const QRectF& area, const Frame& frame, const std::vector<double>& xt,
                 const std::vector<double>& yt) const;
  void draw_colour_bar(QPainter& painter, const Frame& frame) const;
  void draw_title(QPainter& painter, const QRectF& area, const QFont& font) const;
  void draw_legend(QPainter& painter, const Frame& frame) const;
  static QString elided(const QPainter& painter, const std::string& text, double width_px);
  struct LegendLayout {
    QRectF box;
    int rows = 1;
    double column_px = 0.0;
  };
  std::optional<LegendLayout> legend_layout(const Frame& frame, const QFont& font) const;
  std::pair<QRectF, double> legend_place(const Frame& frame, QSizeF size) const;
  PlotOptions options_;
  mutable std::optional<QRectF> legend_box_;
  std::vector<PlotSeries> series_;
  std::vector<PlotBand> bands_;
  std::optional<PlotRaster> raster_;
  std::optional<ColourBar> colour_bar_;
  struct HLine {
    double y;
    QColor colour;
    std::string label;
  };
  std::vector<HLine> hlines_;
};

}  // namespace pipescan::viz
