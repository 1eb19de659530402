#include "cloud_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "pipescan/reports/pipe_surface.h"
#include "pipescan/viz/colour_map.h"

namespace pipescan::view {
namespace {

constexpr std::size_t kMaxPoints = 400000;
// Half the length of pipe shown about the cursor, in pipe diameters, at zoom 1.
constexpr double kHalfWindowDiameters = 4.0;
// The colour scale spans this fraction of the radius either way.
constexpr double kDeviationSpanRadii = 0.15;
constexpr double kOrbitRadPerPx = 0.01;
constexpr double kZoomStep = 1.2, kMinZoom = 0.05, kMaxZoom = 20.0;
constexpr double kPointPx = 2.0, kCursorPointPx = 3.5;
const QColor kBackground(24, 24, 32), kCursorSection(255, 220, 0);

}  // namespace

CloudView::CloudView(Document& document, QWidget* parent) : QWidget(parent), document_(document) {
  setMinimumSize(240, 200);
  connect(&document_, &Document::analysisChanged, this, [this] {
    reload();
    update();
  });
  connect(&document_, &Document::cursorChanged, this, [this] { update(); });
}

void CloudView::reload() {
  points_.clear();
  const auto* r = document_.result();
  if (!r) return;
  const std::size_t stride = std::max<std::size_t>(1, r->pings.size() / kMaxPoints);
  std::size_t k = 0;
  r->pings.for_each([&](const reports::PingRecord& p) {
    if (k++ % stride != 0 || !std::isfinite(p.pipe_x_m) || !std::isfinite(p.pipe_z_m)) return;
    const float radius = std::hypot(p.pipe_x_m, p.pipe_z_m);
    points_.push_back({p.pipe_x_m, p.station_m, p.pipe_z_m, radius - static_cast<float>(r->radius_m)});
  });
}

QImage CloudView::render_image(QSize size) const {
  const auto* result = document_.result();
  if (result) {
    // The wall as a surface from the sections; the points where no section is reliable.
    reports::PipeSurfaceView v;
    const double centre = document_.station_at(document_.cursor_s()).value_or(0.0);
    const double half_m = kHalfWindowDiameters * 2.0 * result->radius_m / zoom_;
    v.station_from_m = centre - half_m;
    v.station_to_m = centre + half_m;
    v.yaw_rad = yaw_rad_;
    v.pitch_rad = pitch_rad_;
    v.cursor_station_m = centre;
    v.title = tr("Wall ±%1 m about the cursor, true scale; colour: deviation from the base; yellow: the "
                 "cursor's section")
                  .arg(half_m, 0, 'f', 1)
                  .toStdString();
    reports::PipeSurfaceImage surface = reports::render_pipe_surface(*result, v, size);
    surfaces_ = surface.patches;
    if (surface.patches > 0) return surface.image;
  }
  return render_points(size);
}

QImage CloudView::render_points(QSize size) const {
  QImage image(size, QImage::Format_RGB32);
  image.fill(kBackground);
  const auto* r = document_.result();
  if (!r || points_.empty()) return image;
  QPainter painter(&image);
  painter.setRenderHint(QPainter::Antialiasing);
  const double centre_y = document_.station_at(document_.cursor_s()).value_or(points_.front().y);
  const double half = kHalfWindowDiameters * 2.0 * r->radius_m / zoom_;
  const double scale = 0.45 * std::min(size.width(), size.height()) / std::max(half, r->radius_m);
  const double cy = std::cos(yaw_rad_), sy = std::sin(yaw_rad_), cp = std::cos(pitch_rad_),
               sp = std::sin(pitch_rad_);
  struct Drawn {
    double depth;
    QPointF at;
    QRgb colour;
    bool cursor;
  };
  std::vector<Drawn> drawn;
  const auto& table = viz::colour_table(viz::ColourMap::Diverging);
  const double span = kDeviationSpanRadii * r->radius_m;
  const auto section = document_.section_at(document_.cursor_s());
  const double s0 = section ? r->sections[*section].fit.station_start_m : 0.0;
  const double s1 = section ? r->sections[*section].fit.station_end_m : -1.0;
  for (const Point& p : points_) {
    const double y = p.y - centre_y;
    if (std::abs(y) > half) continue;
    // Yaw about the vertical, then pitch about the screen's horizontal.
    const double x1 = cy * p.x - sy * y, y1 = sy * p.x + cy * y;
    const double z2 = cp * p.z - sp * y1, depth = sp * p.z + cp * y1;
    const auto c = static_cast<std::size_t>(std::clamp((p.deviation_m / span + 1.0) * 127.5, 0.0, 255.0));
    drawn.push_back({depth, QPointF(size.width() / 2.0 + x1 * scale, size.height() / 2.0 - z2 * scale),
                     table[c], p.y >= s0 && p.y <= s1});
  }
  std::sort(drawn.begin(), drawn.end(), [](const Drawn& a, const Drawn& b) { return a.depth > b.depth; });
  painter.setPen(Qt::NoPen);
  for (const Drawn& d : drawn) {
    painter.setBrush(d.cursor ? kCursorSection : QColor(d.colour));
    const double s = d.cursor ? kCursorPointPx : kPointPx;
    painter.drawEllipse(d.at, s, s);
  }
  painter.setPen(Qt::white);
  painter.drawText(QRect(6, 4, size.width() - 12, 20), Qt::AlignLeft,
                   tr("Wall points ±%1 m about the cursor; blue inward, red outward (±%2 mm)")
                       .arg(half, 0, 'f', 1)
                       .arg(span * 1e3, 0, 'f', 0));
  return image;
}

void CloudView::paintEvent(QPaintEvent*) {
  QPainter painter(this);
  painter.drawImage(0, 0, render_image(size()));
}

void CloudView::mousePressEvent(QMouseEvent* event) { drag_from_ = event->position(); }

void CloudView::mouseMoveEvent(QMouseEvent* event) {
  if (!(event->buttons() & Qt::LeftButton)) return;
  const QPointF d = event->position() - drag_from_;
  drag_from_ = event->position();
  yaw_rad_ += d.x() * kOrbitRadPerPx;
  pitch_rad_ = std::clamp(pitch_rad_ + d.y() * kOrbitRadPerPx, -M_PI / 2, M_PI / 2);
  update();
}

void CloudView::wheelEvent(QWheelEvent* event) {
  zoom_ = std::clamp(zoom_ * (event->angleDelta().y() > 0 ? kZoomStep : 1.0 / kZoomStep), kMinZoom, kMaxZoom);
  update();
}

}  // namespace pipescan::view
