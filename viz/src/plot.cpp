#include "pipescan/viz/plot.h"

#include <QFontMetricsF>
#include <QPainterPath>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

namespace pipescan::viz {
namespace {

constexpr double kMargin = 0.05;  // fraction of the data span added on each side
constexpr double kLeftPx = 70, kRightPx = 20, kTopPx = 36, kBottomPx = 50;
constexpr int kFontPx = 13;
constexpr double kPointsPerColumn = 4.0;  // a line series over this many points per pixel column is decimated
constexpr double kColourBarPx = 80;       // room for the colour scale and its labels
constexpr int kMinTitleFontPx = 10;       // a title shrinks to this before it is elided
constexpr double kLegendPadPx = 6, kLegendKeyPx = 24, kLegendRowPx = kFontPx + 5;
constexpr std::size_t kLegendSamples = 2000;  // points a series gives to the legend's placement
constexpr double kLegendMaxShare = 0.5;       // of the plot area a legend may cover
constexpr double kLegendMaxHidden = 0.03;     // of the series' points it may hide

bool finite(double v) { return std::isfinite(v); }

QString label_of(double v, double step) {
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return QString::number(v, 'f', std::clamp(decimals, 0, 6));
}

}  // namespace

std::vector<double> nice_ticks(double low, double high, int target) {
  std::vector<double> ticks;
  if (!(high > low) || target < 1 || !std::isfinite(low) || !std::isfinite(high)) return ticks;
  const double raw = (high - low) / target;
  const int exponent = static_cast<int>(std::floor(std::log10(raw)));
  const double magnitude = std::pow(10.0, exponent);
  double multiple = 10.0;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * magnitude >= raw) {
      multiple = m;
      break;
    }
  }
  // k * multiple * 10^exponent, dividing by an exact power of ten for negative exponents so that
  // 0.6 is the double nearest 0.6, not 3 * 0.2.
  const double step = multiple * magnitude;
  const auto first = static_cast<long long>(std::ceil(low / step - 1e-9));
  const auto last = static_cast<long long>(std::floor(high / step + 1e-9));
  const double scale = std::pow(10.0, std::abs(exponent));
  for (long long k = first; k <= last; ++k) {
    const double units = static_cast<double>(k) * multiple;
    ticks.push_back(exponent < 0 ? units / scale : units * scale);
  }
  return ticks;
}

Plot::Plot(PlotOptions options) : options_(std::move(options)) {}
void Plot::add_series(PlotSeries series) { series_.push_back(std::move(series)); }
void Plot::add_band(PlotBand band) { bands_.push_back(std::move(band)); }
void Plot::add_hline(double y, QColor colour, const std::string& label) {
  hlines_.push_back({y, colour, label});
}
void Plot::set_raster(PlotRaster raster) { raster_ = std::move(raster); }
void Plot::set_colour_bar(ColourBar bar) { colour_bar_ = std::move(bar); }

std::array<double, 4> Plot::limits() const {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : series_) {
    for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
      if (!finite(s.x[i]) || !finite(s.y[i])) continue;
      x0 = std::min(x0, s.x[i]);
      x1 = std::max(x1, s.x[i]);
      y0 = std::min(y0, s.y[i]);
      y1 = std::max(y1, s.y[i]);
    }
  }
  for (const auto& h : hlines_) {
    y0 = std::min(y0, h.y);
    y1 = std::max(y1, h.y);
  }
  if (raster_) {
    x0 = std::min(x0, raster_->x_min);
    x1 = std::max(x1, raster_->x_max);
    y0 = std::min(y0, raster_->y_min);
    y1 = std::max(y1, raster_->y_max);
  }
  if (!finite(x0)) x0 = 0, x1 = 1;
  if (!finite(y0)) y0 = 0, y1 = 1;
  if (x1 - x0 <= 0) x0 -= 0.5, x1 += 0.5;
  if (y1 - y0 <= 0) y0 -= 0.5, y1 += 0.5;
  const double margin = raster_ ? 0.0 : kMargin;  // a raster fills the chart exactly
  const double dx = (x1 - x0) * margin, dy = (y1 - y0) * margin;
  std::array<double, 4> l{options_.x_min.value_or(x0 - dx), options_.x_max.value_or(x1 + dx),
                          options_.y_min.value_or(y0 - dy), options_.y_max.value_or(y1 + dy)};
  if (options_.equal_aspect) {
    // Widen the narrower axis so one metre is as many pixels across as up.
    const QRectF area = plot_area(QRectF(0, 0, options_.width_px, options_.height_px));
    const double sx = (l[1] - l[0]) / area.width(), sy = (l[3] - l[2]) / area.height();
    const double s = std::max(sx, sy);
    const double cx = (l[0] + l[1]) / 2, cy = (l[2] + l[3]) / 2;
    l = {cx - s * area.width() / 2, cx + s * area.width() / 2, cy - s * area.height() / 2,
         cy + s * area.height() / 2};
  }
  return l;
}

QRectF Plot::plot_area(const QRectF& area) const {
  const double right = kRightPx + (colour_bar_ ? kColourBarPx : 0.0);
  return QRectF(area.left() + kLeftPx, area.top() + kTopPx, std::max(10.0, area.width() - kLeftPx - right),
                std::max(10.0, area.height() - kTopPx - kBottomPx));
}

QPointF Plot::to_pixel(double x, double y) const {
  const auto l = limits();
  const QRectF a = plot_area(QRectF(0, 0, options_.width_px, options_.height_px));
  return {a.left() + (x - l[0]) / (l[1] - l[0]) * a.width(),
          a.bottom() - (y - l[2]) / (l[3] - l[2]) * a.height()};
}

QPointF Plot::from_pixel(QPointF pixel) const {
  const auto l = limits();
  const QRectF a = plot_area(QRectF(0, 0, options_.width_px, options_.height_px));
  return {l[0] + (pixel.x() - a.left()) / a.width() * (l[1] - l[0]),
          l[2] + (a.bottom() - pixel.y()) / a.height() * (l[3] - l[2])};
}

QImage Plot::render() const {
  QImage image(options_.width_px, options_.height_px, QImage::Format_RGB32);
  image.fill(Qt::white);
  QPainter painter(&image);
  render(painter, QRectF(0, 0, options_.width_px, options_.height_px));
  return image;
}

QPointF Plot::Frame::px(double x, double y) const {
  const auto& l = limits;
  const QRectF& a = area;
  return QPointF(a.left() + (x - l[0]) / (l[1] - l[0]) * a.width(),
                 a.bottom() - (y - l[2]) / (l[3] - l[2]) * a.height());
}

void Plot::render(QPainter& painter, const QRectF& area) const {
  painter.save();
  painter.setRenderHint(QPainter::Antialiasing);
  QFont font = painter.font();
  font.setPixelSize(kFontPx);
  painter.setFont(font);
  const Frame frame{limits(), plot_area(area)};
  const auto xt = nice_ticks(frame.limits[0], frame.limits[1]);
  const auto yt = nice_ticks(frame.limits[2], frame.limits[3]);
  painter.setClipRect(frame.area);
  draw_underlay(painter, frame);
  draw_grid(painter, frame, xt, yt);
  for (const auto& s : series_) {
    if (s.style == PlotSeries::Style::Line) {
      draw_line(painter, frame, s);
    } else {
      draw_points(painter, frame, s);
    }
  }
  painter.setClipping(false);
  draw_axes(painter, area, frame, xt, yt);
  if (colour_bar_) draw_colour_bar(painter, frame);
  draw_title(painter, area, font);
  legend_box_.reset();
  if (options_.legend) draw_legend(painter, frame);
  painter.restore();
}

void Plot::draw_underlay(QPainter& painter, const Frame& frame) const {
  const auto& l = frame.limits;
  if (raster_ && !raster_->image.isNull()) {
    painter.setRenderHint(QPainter::SmoothPixmapTransform, false);
    painter.drawImage(
        QRectF(frame.px(raster_->x_min, raster_->y_max), frame.px(raster_->x_max, raster_->y_min)),
        raster_->image);
  }
  for (const auto& b : bands_) {
    const double lo = std::max(b.low, l[2]), hi = std::min(b.high, l[3]);
    if (hi <= lo) continue;
    painter.fillRect(QRectF(frame.px(l[0], hi), frame.px(l[1], lo)), b.colour);
  }
}

void Plot::draw_grid(QPainter& painter, const Frame& frame, const std::vector<double>& xt,
                     const std::vector<double>& yt) const {
  const auto& l = frame.limits;
  painter.setPen(QPen(QColor(225, 225, 225), 1));
  for (double t : xt) painter.drawLine(frame.px(t, l[2]), frame.px(t, l[3]));
  for (double t : yt) painter.drawLine(frame.px(l[0], t), frame.px(l[1], t));
  for (const auto& h : hlines_) {
    painter.setPen(QPen(h.colour, 1.5, Qt::DashLine));
    painter.drawLine(frame.px(l[0], h.y), frame.px(l[1], h.y));
  }
}

// A series over x in order with many more points than pixel columns (an hour of pings: 54 000)
// is drawn through the first, lowest, highest and last point of each column, in their order:
// each column's envelope and its joins to the next, without stroking the whole polyline (Qt's
// stroker held 50 MB for an hour's centre track). Overdrawn zigzags no longer thicken the line.
void Plot::draw_line(QPainter& painter, const Frame& frame, const PlotSeries& s) const {
  QPainterPath path;
  bool open = false;
  auto add_point = [&](const QPointF& p) {
    if (open) {
      path.lineTo(p);
    } else {
      path.moveTo(p);
      open = true;
    }
  };
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const bool in_order = std::adjacent_find(s.x.begin(), s.x.begin() + static_cast<std::ptrdiff_t>(n),
                                           [](double u, double v) { return v < u; }) ==
                        s.x.begin() + static_cast<std::ptrdiff_t>(n);
  const bool decimate = in_order && static_cast<double>(n) > kPointsPerColumn * frame.area.width();
  constexpr long kNoColumn = std::numeric_limits<long>::min();
  long column = kNoColumn;
  std::array<std::pair<std::size_t, QPointF>, 4> kept{};  // first, lowest, highest, last
  auto flush = [&]() {
    if (column == kNoColumn) return;
    std::sort(kept.begin(), kept.end(), [](const auto& u, const auto& v) { return u.first < v.first; });
    for (std::size_t k = 0; k < kept.size(); ++k)
      if (k == 0 || kept[k].first != kept[k - 1].first) add_point(kept[k].second);
    column = kNoColumn;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(s.x[i]) || !finite(s.y[i])) {
      flush();
      open = false;
      continue;
    }
    const QPointF p = frame.px(s.x[i], s.y[i]);
    if (!decimate) {
      add_point(p);
      continue;
    }
    const auto c = static_cast<long>(std::floor(p.x()));
    if (column != c) {
      flush();
      column = c;
      kept.fill({i, p});
      continue;
    }
    if (p.y() < kept[1].second.y()) kept[1] = {i, p};
    if (p.y() > kept[2].second.y()) kept[2] = {i, p};
    kept[3] = {i, p};
  }
  flush();
  painter.setPen(QPen(s.colour, s.width_px));
  painter.setBrush(Qt::NoBrush);
  painter.drawPath(path);
}

void Plot::draw_points(QPainter& painter, const Frame& frame, const PlotSeries& s) const {
  painter.setPen(Qt::NoPen);
  painter.setBrush(s.colour);
  for (std::size_t i = 0; i < s.x.size() && i < s.y.size(); ++i) {
    if (finite(s.x[i]) && finite(s.y[i]))
      painter.drawEllipse(frame.px(s.x[i], s.y[i]), s.width_px, s.width_px);
  }
}

// The frame, ticks and tick labels, and the axis labels.
void Plot::draw_axes(QPainter& painter, const QRectF& area, const Frame& frame, const std::vector<double>& xt,
                     const std::vector<double>& yt) const {
  const auto& l = frame.limits;
  const QRectF& a = frame.area;
  painter.setPen(QPen(Qt::black, 1));
  painter.setBrush(Qt::NoBrush);
  painter.drawRect(a);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0, ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : xt) {
    const QPointF p = frame.px(t, l[2]);
    painter.drawLine(p, p + QPointF(0, 4));
    painter.drawText(QRectF(p.x() - 40, p.y() + 5, 80, kFontPx + 4), Qt::AlignHCenter | Qt::AlignTop,
                     label_of(t, xstep));
  }
  for (double t : yt) {
    const QPointF p = frame.px(l[0], t);
    painter.drawLine(p, p - QPointF(4, 0));
    painter.drawText(QRectF(area.left(), p.y() - kFontPx, kLeftPx - 8, 2 * kFontPx),
                     Qt::AlignRight | Qt::AlignVCenter, label_of(t, ystep));
  }
  painter.drawText(QRectF(a.left(), a.bottom() + kFontPx + 10, a.width(), kFontPx + 6), Qt::AlignHCenter,
                   elided(painter, options_.x_label, a.width()));
  painter.save();
  painter.translate(area.left() + 14, a.center().y());
  painter.rotate(-90);
  painter.drawText(QRectF(-a.height() / 2, -kFontPx, a.height(), kFontPx + 6), Qt::AlignHCenter,
                   elided(painter, options_.y_label, a.height()));
  painter.restore();
}

void Plot::draw_colour_bar(QPainter& painter, const Frame& frame) const {
  const QRectF& a = frame.area;
  const ColourTable& table = colour_table(colour_bar_->map);
  const QRectF bar(a.right() + 12, a.top(), 16, a.height());
  for (int i = 0; i < 256; ++i) {
    const double y0 = bar.bottom() - (i + 1) * bar.height() / 256.0;
    painter.fillRect(QRectF(bar.left(), y0, bar.width(), bar.height() / 256.0 + 0.5),
                     QColor(table[static_cast<std::size_t>(i)]));
  }
  painter.setPen(QPen(Qt::black, 1));
  painter.drawRect(bar);
  const auto ticks = nice_ticks(colour_bar_->low, colour_bar_->high, 5);
  const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
  for (double t : ticks) {
    const double y =
        bar.bottom() - (t - colour_bar_->low) / (colour_bar_->high - colour_bar_->low) * bar.height();
    painter.drawLine(QPointF(bar.right(), y), QPointF(bar.right() + 4, y));
    painter.drawText(QRectF(bar.right() + 6, y - kFontPx, 60, 2 * kFontPx), Qt::AlignLeft | Qt::AlignVCenter,
                     label_of(t, step));
  }
  painter.save();
  painter.translate(bar.right() + 66, a.center().y());
  painter.rotate(-90);
  painter.drawText(QRectF(-a.height() / 2, -kFontPx, a.height(), kFontPx + 6), Qt::AlignHCenter,
                   elided(painter, colour_bar_->label, a.height()));
  painter.restore();
}

// The title in bold, a little larger, centred right of the inset; a long one shrinks, then is
// elided. The painter keeps `font` afterwards.
void Plot::draw_title(QPainter& painter, const QRectF& area, const QFont& font) const {
  const QRectF room(area.left() + options_.title_inset_left_px, area.top() + 6,
                    std::max(1.0, area.width() - options_.title_inset_left_px - kLegendPadPx), kFontPx + 8);
  const QString text = QString::fromStdString(options_.title);
  QFont title = font;
  title.setBold(true);
  for (int px = kFontPx + 2; px >= kMinTitleFontPx; --px) {
    title.setPixelSize(px);
    if (QFontMetricsF(title).horizontalAdvance(text) <= room.width()) break;
  }
  painter.setFont(title);
  painter.drawText(room, Qt::AlignHCenter,
                   QFontMetricsF(title).elidedText(text, Qt::ElideRight, room.width()));
  painter.setFont(font);
}

QString Plot::elided(const QPainter& painter, const std::string& text, double width_px) {
  return QFontMetricsF(painter.font()).elidedText(QString::fromStdString(text), Qt::ElideRight, width_px);
}

std::vector<PlotLegendEntry> Plot::legend_entries() const {
  std::vector<PlotLegendEntry> entries;
  for (const auto& s : series_)
    if (!s.name.empty()) entries.push_back({s.name, s.colour, PlotLegendEntry::Kind::Series});
  for (const auto& b : bands_)
    if (!b.label.empty()) entries.push_back({b.label, b.colour, PlotLegendEntry::Kind::Band});
  for (const auto& h : hlines_)
    if (!h.label.empty()) entries.push_back({h.label, h.colour, PlotLegendEntry::Kind::Line});
  return entries;
}

// Of the plot area's four corners, the box's place that hides the fewest series points (top right
// first, where a reader looks, then top left, bottom right, bottom left), and the share it hides.
std::pair<QRectF, double> Plot::legend_place(const Frame& frame, QSizeF size) const {
  const QRectF& a = frame.area;
  const double left = a.left() + kLegendPadPx, right = a.right() - kLegendPadPx - size.width();
  const double top = a.top() + kLegendPadPx, bottom = a.bottom() - kLegendPadPx - size.height();
  const std::array<QRectF, 4> corners{QRectF(QPointF(right, top), size), QRectF(QPointF(left, top), size),
                                      QRectF(QPointF(right, bottom), size),
                                      QRectF(QPointF(left, bottom), size)};
  std::array<std::size_t, 4> hidden{};
  std::size_t total = 0;
  for (const auto& s : series_) {
    const std::size_t n = std::min(s.x.size(), s.y.size()),
                      step = std::max<std::size_t>(1, n / kLegendSamples);
    for (std::size_t i = 0; i < n; i += step) {
      if (!finite(s.x[i]) || !finite(s.y[i])) continue;
      const QPointF p = frame.px(s.x[i], s.y[i]);
      ++total;
      for (std::size_t c = 0; c < corners.size(); ++c) hidden[c] += corners[c].contains(p) ? 1 : 0;
    }
  }
  const auto best = static_cast<std::size_t>(std::min_element(hidden.begin(), hidden.end()) - hidden.begin());
  return {corners[best], total ? static_cast<double>(hidden[best]) / static_cast<double>(total) : 0.0};
}

// Rows, in columns when they would not fit the plot's height; none when the box would cover more
// than kLegendMaxShare of the plot or hide more than kLegendMaxHidden of its points.
std::optional<Plot::LegendLayout> Plot::legend_layout(const Frame& frame, const QFont& font) const {
  const auto entries = legend_entries();
  if (!options_.legend || entries.empty()) return std::nullopt;
  const QFontMetricsF metrics(font);
  double text_px = 0.0;
  for (const auto& e : entries)
    text_px = std::max(text_px, metrics.horizontalAdvance(QString::fromStdString(e.label)));
  const QRectF& a = frame.area;
  const auto n = static_cast<int>(entries.size());
  const int rows_fit = std::max(1, static_cast<int>((a.height() - 3 * kLegendPadPx) / kLegendRowPx));
  const int columns = (n + rows_fit - 1) / rows_fit, rows = (n + columns - 1) / columns;
  const double column_px = kLegendKeyPx + text_px + kLegendPadPx;
  const QSizeF size(columns * column_px + kLegendPadPx, rows * kLegendRowPx + kLegendPadPx);
  if (size.width() * size.height() > kLegendMaxShare * a.width() * a.height() ||
      size.width() > a.width() - 2 * kLegendPadPx || size.height() > a.height() - 2 * kLegendPadPx)
    return std::nullopt;
  const auto [box, hidden] = legend_place(frame, size);
  if (hidden > kLegendMaxHidden) return std::nullopt;
  return LegendLayout{box, rows, column_px};
}

bool Plot::legend_shown() const {
  QFont font;
  font.setPixelSize(kFontPx);
  return legend_layout({limits(), plot_area(QRectF(0, 0, options_.width_px, options_.height_px))}, font)
      .has_value();
}

void Plot::draw_legend(QPainter& painter, const Frame& frame) const {
  const auto layout = legend_layout(frame, painter.font());
  legend_box_.reset();
  if (!layout) return;
  legend_box_ = layout->box;
  painter.fillRect(layout->box, QColor(255, 255, 255, 215));
  const auto entries = legend_entries();
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const PlotLegendEntry& e = entries[k];
    const auto row = static_cast<int>(k) % layout->rows, column = static_cast<int>(k) / layout->rows;
    const double x = layout->box.left() + kLegendPadPx + column * layout->column_px;
    const double y = layout->box.top() + 2 + row * kLegendRowPx;
    if (e.kind == PlotLegendEntry::Kind::Line) {
      painter.setPen(QPen(e.colour, 1.5, Qt::DashLine));
      painter.drawLine(QPointF(x, y + 6), QPointF(x + 18, y + 6));
    } else {
      painter.fillRect(
          e.kind == PlotLegendEntry::Kind::Series ? QRectF(x, y + 4, 18, 4) : QRectF(x, y + 1, 18, 10),
          e.colour);
    }
    painter.setPen(Qt::black);
    painter.drawText(QPointF(x + kLegendKeyPx, y + kFontPx - 1), QString::fromStdString(e.label));
  }
}

}  // namespace pipescan::viz
