#include "pipescan/reports/pipe_surface.h"

#include <QPainter>
#include <QPolygonF>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <utility>
#include <vector>

#include "pipescan/viz/colour_map.h"

namespace pipescan::reports {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// At most this many rows (sections) and columns (bins) of patches: a picture, not the data.
constexpr std::size_t kMaxRows = 400, kMaxColumns = 72;
// The colour scale spans this fraction of the base radius either way (the PLY mesh's).
constexpr double kDeviationSpanFraction = 0.05;
// Shading: ambient share and the light's direction (camera frame: from the upper left, in front).
constexpr double kAmbient = 0.45;
const std::array<double, 3> kLight = {-0.45, 0.6, 0.66};
constexpr int kColourBarPx = 18, kColourBarMarginPx = 95, kTitlePx = 24, kMarginPx = 12;
const QColor kBackground(24, 24, 32), kCursorRing(255, 220, 0), kMarker(255, 255, 255);
// Pens and markers (px); a defect's marker sits this many base radii out from the axis.
constexpr double kSeamPenPx = 0.8, kRingPenPx = 2.0, kMarkerPx = 3.0, kMarkerLabelPx = 5.0;
constexpr double kMarkerOutside = 1.15;
constexpr int kClockHours = 12;
// A projected extent below this is a point (m): the scale stays finite.
constexpr double kTinyExtent_m = 1e-9;

struct Vertex {
  double x, y, z;  // world, m (y along the pipe, scaled)
};

struct Camera {
  double cy, sy, cp, sp;
  explicit Camera(const PipeSurfaceView& v)
      : cy(std::cos(v.yaw_rad)),
        sy(std::sin(v.yaw_rad)),
        cp(std::cos(v.pitch_rad)),
        sp(std::sin(v.pitch_rad)) {}
  // Screen x, screen up, depth (larger = nearer the camera).
  std::array<double, 3> apply(const Vertex& p) const {
    const double x1 = cy * p.x - sy * p.y, y1 = sy * p.x + cy * p.y;
    return {x1, cp * p.z - sp * y1, sp * p.z + cp * y1};
  }
};

struct Patch {
  std::array<QPointF, 4> corner;
  double depth = 0.0;
  QColor colour;
};

// The sections drawn: reliable ones in the stretch, thinned to kMaxRows.
std::vector<std::size_t> rows_in(const InspectionResult& r, const PipeSurfaceView& v) {
  std::vector<std::size_t> rows;
  const bool whole = !(v.station_to_m > v.station_from_m);
  for (const std::size_t k : r.reliable_sections()) {
    const double s = r.sections[k].fit.station_m;
    if (whole || (s >= v.station_from_m && s <= v.station_to_m)) rows.push_back(k);
  }
  if (rows.size() <= kMaxRows) return rows;
  std::vector<std::size_t> thin;
  for (std::size_t i = 0; i < kMaxRows; ++i) thin.push_back(rows[i * (rows.size() - 1) / (kMaxRows - 1)]);
  return thin;
}

// One section's ring of world vertices and deviations, every `step` bins, at the section's station
// and about the axis (its bins' own stations follow the helix and its fitted centre the vehicle's
// wander: joined, they would twist and scale the surface; the profile is about that centre).
void ring_of(const core::SectionFit& f, double mid_m, double along_scale, std::size_t step,
             std::vector<Vertex>& ring, std::vector<double>& deviation) {
  ring.clear();
  deviation.clear();
  for (std::size_t b = 0; b < f.bins; b += step) {
    const double a = kTwoPi * static_cast<double>(b) / static_cast<double>(f.bins);
    const double rr = f.radius_m[b];
    ring.push_back({rr * std::sin(a), (f.station_m - mid_m) * along_scale, rr * std::cos(a)});
    deviation.push_back(f.deviation_m[b]);
  }
}

QColor shaded(QRgb base, double light) {
  const double k = kAmbient + (1.0 - kAmbient) * std::clamp(light, 0.0, 1.0);
  return QColor(static_cast<int>(qRed(base) * k), static_cast<int>(qGreen(base) * k),
                static_cast<int>(qBlue(base) * k));
}

void colour_bar(QPainter& p, QSize size, double span_mm) {
  const auto& table = viz::colour_table(viz::ColourMap::Diverging);
  const int x = size.width() - kColourBarMarginPx, top = kTitlePx + kMarginPx;
  const int h = size.height() - top - 2 * kMarginPx;
  for (int y = 0; y < h; ++y) {
    const auto c = static_cast<std::size_t>(std::lround(255.0 * (1.0 - static_cast<double>(y) / (h - 1))));
    p.fillRect(x, top + y, kColourBarPx, 1, QColor(table[c]));
  }
  p.setPen(Qt::white);
  const int tx = x + kColourBarPx + 4;
  p.drawText(tx, top + 10, QString("+%1 mm").arg(span_mm, 0, 'f', 0));
  p.drawText(tx, top + h / 2 + 4, "0");
  p.drawText(tx, top + h, QString("-%1 mm").arg(span_mm, 0, 'f', 0));
}

// The surface's patches in camera space, fitted to the image, then painted far to near with the
// cursor's ring and the defects' codes over them.
class Scene {
 public:
  Scene(const InspectionResult& r, const PipeSurfaceView& v, std::vector<std::size_t> rows)
      : r_(r),
        v_(v),
        rows_(std::move(rows)),
        mid_m_(0.5 * (r.sections[rows_.front()].fit.station_m + r.sections[rows_.back()].fit.station_m)),
        step_(std::max<std::size_t>(1, r.section_bins / kMaxColumns)),
        cam_(v),
        base_r_(r.base.diameter_m > 0.0 ? 0.5 * r.base.diameter_m : r.radius_m),
        span_m_(kDeviationSpanFraction * base_r_) {}

  void build() {
    std::vector<Vertex> ring0, ring1;
    std::vector<double> dev0, dev1;
    ring_of(r_.section(rows_[0]).fit, mid_m_, v_.along_scale, step_, ring0, dev0);
    for (std::size_t i = 1; i < rows_.size(); ++i) {
      ring_of(r_.section(rows_[i]).fit, mid_m_, v_.along_scale, step_, ring1, dev1);
      const std::size_t n = std::min(ring0.size(), ring1.size());
      for (std::size_t b = 0; b < n; ++b) {
        const std::size_t c = (b + 1) % n;
        add_patch({ring0[b], ring0[c], ring1[c], ring1[b]}, 0.25 * (dev0[b] + dev0[c] + dev1[c] + dev1[b]));
      }
      std::swap(ring0, ring1);
      std::swap(dev0, dev1);
    }
  }

  void fit(QSize size) {
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const auto& q : quads_)
      for (const auto& c : q) {
        x0 = std::min(x0, c[0]), x1 = std::max(x1, c[0]), y0 = std::min(y0, c[1]), y1 = std::max(y1, c[1]);
      }
    const double w_px = size.width() - kColourBarMarginPx - 3.0 * kMarginPx;
    const double h_px = size.height() - kTitlePx - 3.0 * kMarginPx;
    scale_ = std::min(w_px / std::max(kTinyExtent_m, x1 - x0), h_px / std::max(kTinyExtent_m, y1 - y0));
    origin_ = QPointF(kMarginPx + 0.5 * (w_px - scale_ * (x1 - x0)) - scale_ * x0,
                      kTitlePx + 2.0 * kMarginPx + 0.5 * (h_px - scale_ * (y1 - y0)) + scale_ * y1);
  }

  void paint_patches(QPainter& painter) const {
    std::vector<std::size_t> order(patches_.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return patches_[a].depth < patches_[b].depth; });
    for (const std::size_t i : order) {
      QPolygonF poly;
      for (const auto& c : quads_[i]) poly << to_px(c);
      painter.setPen(QPen(patches_[i].colour, kSeamPenPx));
      painter.setBrush(patches_[i].colour);
      painter.drawPolygon(poly);
    }
  }

  void paint_cursor_ring(QPainter& painter) const {
    if (!v_.cursor_station_m) return;
    const double at = *v_.cursor_station_m;
    const auto it = std::min_element(rows_.begin(), rows_.end(), [&](std::size_t a, std::size_t b) {
      return std::abs(r_.sections[a].fit.station_m - at) < std::abs(r_.sections[b].fit.station_m - at);
    });
    std::vector<Vertex> ring;
    std::vector<double> dev;
    ring_of(r_.section(*it).fit, mid_m_, v_.along_scale, step_, ring, dev);
    QPolygonF poly;
    for (const Vertex& p : ring) poly << to_px(cam_.apply(p));
    painter.setPen(QPen(kCursorRing, kRingPenPx));
    painter.setBrush(Qt::NoBrush);
    painter.drawPolygon(poly);
  }

  // Each defect's code just outside the wall at its worst station and clock.
  void paint_defects(QPainter& painter) const {
    painter.setPen(kMarker);
    const double first = r_.sections[rows_.front()].fit.station_m,
                 last = r_.sections[rows_.back()].fit.station_m;
    for (const core::Defect& d : r_.defects) {
      if (d.max_station_m < first || d.max_station_m > last) continue;
      const double a = kTwoPi * (d.clock % kClockHours) / kClockHours;
      const double out = kMarkerOutside * base_r_;
      const QPointF at = to_px(
          cam_.apply({out * std::sin(a), (d.max_station_m - mid_m_) * v_.along_scale, out * std::cos(a)}));
      painter.drawEllipse(at, kMarkerPx, kMarkerPx);
      const std::string code =
          core::pacp_code(d.kind).empty() ? "not measured" : std::string(core::pacp_code(d.kind));
      painter.drawText(at + QPointF(kMarkerLabelPx, -kMarkerLabelPx), QString::fromStdString(code));
    }
  }

  std::size_t patches() const { return patches_.size(); }
  double span_m() const { return span_m_; }

 private:
  // A patch in camera space when its outward normal (radial at its middle) faces the camera (+depth
  // here): the far wall never paints over the near one.
  void add_patch(const std::array<Vertex, 4>& w, double deviation_m) {
    const double mx = w[0].x + w[1].x + w[2].x + w[3].x, mz = w[0].z + w[1].z + w[2].z + w[3].z;
    const double len = std::hypot(mx, mz);
    if (!(len > 0.0)) return;
    const auto nrm = cam_.apply({mx / len, 0.0, mz / len});
    if (nrm[2] <= 0.0) return;
    std::array<std::array<double, 3>, 4> q;
    for (int k = 0; k < 4; ++k) q[k] = cam_.apply(w[k]);
    const auto& table = viz::colour_table(viz::ColourMap::Diverging);
    const double t = std::clamp(deviation_m / span_m_, -1.0, 1.0);
    const auto idx = static_cast<std::size_t>(std::lround((t + 1.0) * 0.5 * (table.size() - 1)));
    Patch p;
    p.depth = 0.25 * (q[0][2] + q[1][2] + q[2][2] + q[3][2]);
    p.colour = shaded(table[idx], nrm[0] * kLight[0] + nrm[1] * kLight[1] + nrm[2] * kLight[2]);
    quads_.push_back(q);
    patches_.push_back(p);
  }

  QPointF to_px(const std::array<double, 3>& c) const {
    return QPointF(origin_.x() + scale_ * c[0], origin_.y() - scale_ * c[1]);
  }

  const InspectionResult& r_;
  const PipeSurfaceView& v_;
  std::vector<std::size_t> rows_;
  double mid_m_;
  std::size_t step_;
  Camera cam_;
  double base_r_, span_m_;
  std::vector<std::array<std::array<double, 3>, 4>> quads_;
  std::vector<Patch> patches_;
  QPointF origin_;
  double scale_ = 1.0;
};

}  // namespace

PipeSurfaceImage render_pipe_surface(const InspectionResult& r, const PipeSurfaceView& v, QSize size) {
  PipeSurfaceImage out{QImage(size, QImage::Format_RGB32), 0};
  out.image.fill(kBackground);
  QPainter painter(&out.image);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setPen(Qt::white);
  if (!v.title.empty()) {
    const QRect box(kMarginPx, 4, size.width() - 2 * kMarginPx, kTitlePx);
    painter.drawText(
        box, Qt::AlignLeft | Qt::AlignVCenter,
        painter.fontMetrics().elidedText(QString::fromStdString(v.title), Qt::ElideRight, box.width()));
  }
  std::vector<std::size_t> rows = rows_in(r, v);
  if (rows.size() < 2 || r.section_bins == 0) {
    painter.drawText(QRect(0, 0, size.width(), size.height()), Qt::AlignCenter,
                     "no reliable section to draw");
    return out;
  }
  Scene scene(r, v, std::move(rows));
  scene.build();
  scene.fit(size);
  scene.paint_patches(painter);
  scene.paint_cursor_ring(painter);
  scene.paint_defects(painter);
  colour_bar(painter, size, scene.span_m() * 1e3);
  out.patches = scene.patches();
  return out;
}

}  // namespace pipescan::reports
