#include "pipescan/reports/pipe_surface.h"

#include <QPainter>
#include <QPolygonF>
#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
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

}  // namespace

PipeSurfaceImage render_pipe_surface(const InspectionResult& r, const PipeSurfaceView& v, QSize size) {
  PipeSurfaceImage out{QImage(size, QImage::Format_RGB32), 0};
  out.image.fill(kBackground);
  QPainter painter(&out.image);
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setPen(Qt::white);
  if (!v.title.empty())
    painter.drawText(QRect(kMarginPx, 4, size.width() - 2 * kMarginPx, kTitlePx),
                     Qt::AlignLeft | Qt::AlignVCenter, QString::fromStdString(v.title));
  const std::vector<std::size_t> rows = rows_in(r, v);
  if (rows.size() < 2 || r.section_bins == 0) {
    painter.drawText(QRect(0, 0, size.width(), size.height()), Qt::AlignCenter,
                     "no reliable section to draw");
    return out;
  }
  const double mid = 0.5 * (r.sections[rows.front()].fit.station_m + r.sections[rows.back()].fit.station_m);
  const std::size_t step = std::max<std::size_t>(1, r.section_bins / kMaxColumns);
  const Camera cam(v);
  const double base_r = r.base.diameter_m > 0.0 ? 0.5 * r.base.diameter_m : r.radius_m;
  const double span = kDeviationSpanFraction * base_r;
  const auto& table = viz::colour_table(viz::ColourMap::Diverging);
  // Patches in camera space, then fitted to the image.
  std::vector<std::array<std::array<double, 3>, 4>> quads;
  std::vector<Patch> patches;
  std::vector<Vertex> ring0, ring1;
  std::vector<double> dev0, dev1;
  ring_of(r.section(rows[0]).fit, mid, v.along_scale, step, ring0, dev0);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ring_of(r.section(rows[i]).fit, mid, v.along_scale, step, ring1, dev1);
    const std::size_t n = std::min(ring0.size(), ring1.size());
    for (std::size_t b = 0; b < n; ++b) {
      const std::size_t c = (b + 1) % n;
      const std::array<Vertex, 4> w = {ring0[b], ring0[c], ring1[c], ring1[b]};
      std::array<std::array<double, 3>, 4> q;
      for (int k = 0; k < 4; ++k) q[k] = cam.apply(w[k]);
      // The outward normal (radial at the patch's middle) in camera space: drawn only where it faces
      // the camera (+depth in this camera), so the far wall never paints over the near one.
      const double mx = w[0].x + w[1].x + w[2].x + w[3].x, mz = w[0].z + w[1].z + w[2].z + w[3].z;
      const double len = std::hypot(mx, mz);
      if (!(len > 0.0)) continue;
      const auto nrm = cam.apply({mx / len, 0.0, mz / len});
      if (nrm[2] <= 0.0) continue;
      const double d = 0.25 * (dev0[b] + dev0[c] + dev1[c] + dev1[b]);
      const auto idx = static_cast<std::size_t>(std::clamp((d / span + 1.0) * 127.5, 0.0, 255.0));
      const double light = nrm[0] * kLight[0] + nrm[1] * kLight[1] + nrm[2] * kLight[2];
      Patch p;
      p.depth = 0.25 * (q[0][2] + q[1][2] + q[2][2] + q[3][2]);
      p.colour = shaded(table[idx], light);
      quads.push_back(q);
      patches.push_back(p);
    }
    std::swap(ring0, ring1);
    std::swap(dev0, dev1);
  }
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& q : quads)
    for (const auto& c : q) {
      x0 = std::min(x0, c[0]), x1 = std::max(x1, c[0]), y0 = std::min(y0, c[1]), y1 = std::max(y1, c[1]);
    }
  const double w_px = size.width() - kColourBarMarginPx - 3.0 * kMarginPx;
  const double h_px = size.height() - kTitlePx - 3.0 * kMarginPx;
  const double scale = std::min(w_px / std::max(1e-9, x1 - x0), h_px / std::max(1e-9, y1 - y0));
  const QPointF origin(kMarginPx + 0.5 * (w_px - scale * (x1 - x0)) - scale * x0,
                       kTitlePx + 2.0 * kMarginPx + 0.5 * (h_px - scale * (y1 - y0)) + scale * y1);
  auto to_px = [&](const std::array<double, 3>& c) {
    return QPointF(origin.x() + scale * c[0], origin.y() - scale * c[1]);
  };
  std::vector<std::size_t> order(patches.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return patches[a].depth < patches[b].depth; });
  for (const std::size_t i : order) {
    QPolygonF poly;
    for (const auto& c : quads[i]) poly << to_px(c);
    painter.setPen(QPen(patches[i].colour, 0.8));
    painter.setBrush(patches[i].colour);
    painter.drawPolygon(poly);
  }
  out.patches = patches.size();
  // The cursor's section ring, and each defect's code at its worst station.
  if (v.cursor_station_m) {
    const auto it = std::min_element(rows.begin(), rows.end(), [&](std::size_t a, std::size_t b) {
      return std::abs(r.sections[a].fit.station_m - *v.cursor_station_m) <
             std::abs(r.sections[b].fit.station_m - *v.cursor_station_m);
    });
    std::vector<Vertex> ring;
    std::vector<double> dev;
    ring_of(r.section(*it).fit, mid, v.along_scale, step, ring, dev);
    QPolygonF poly;
    for (const Vertex& p : ring) {
      const auto c = cam.apply(p);
      poly << to_px(c);
    }
    painter.setPen(QPen(kCursorRing, 2.0));
    painter.setBrush(Qt::NoBrush);
    painter.drawPolygon(poly);
  }
  painter.setPen(kMarker);
  for (const core::Defect& d : r.defects) {
    if (d.max_station_m < r.sections[rows.front()].fit.station_m ||
        d.max_station_m > r.sections[rows.back()].fit.station_m)
      continue;
    const double a = kTwoPi * (d.clock % 12) / 12.0;
    const auto c = cam.apply(
        {1.15 * base_r * std::sin(a), (d.max_station_m - mid) * v.along_scale, 1.15 * base_r * std::cos(a)});
    const QPointF at = to_px(c);
    painter.drawEllipse(at, 3.0, 3.0);
    const std::string code =
        core::pacp_code(d.kind).empty() ? "not measured" : std::string(core::pacp_code(d.kind));
    painter.drawText(at + QPointF(5, -5), QString::fromStdString(code));
  }
  colour_bar(painter, size, span * 1e3);
  return out;
}

}  // namespace pipescan::reports
