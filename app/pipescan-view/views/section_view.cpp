#include "section_view.h"

#include <QPainter>
#include <cmath>

#include "pipescan/reports/report_figures.h"

namespace pipescan::view {
namespace {

constexpr int kCirclePoints = 180;
constexpr double kMm = 1e3;
constexpr int kTablePx = 200, kMarginPx = 6;
const QColor kCircleColour(44, 160, 44);

}  // namespace

std::optional<std::size_t> SectionView::section() const { return document_.section_at(document_.cursor_s()); }

long long SectionView::key() const {
  const auto k = section();
  return k ? static_cast<long long>(*k) : -1;
}

std::optional<viz::Plot> SectionView::build() {
  const auto* r = document_.result();
  const auto k = section();
  if (!r || !k) return std::nullopt;
  const reports::SectionRecord s = r->section(*k);
  const auto title = "Section " + std::to_string(s.fit.index) + " at " +
                     std::to_string(s.fit.station_m).substr(0, 6) + " m" +
                     (s.fit.reliable() ? "" : " (unreliable: " + s.fit.reasons() + ")");
  viz::Plot plot = reports::section_plot(*r, s, title);
  if (s.fit.fitted) {
    viz::PlotSeries circle{"circle fit", {}, {}, kCircleColour, viz::PlotSeries::Style::Line, 1.0};
    for (int i = 0; i <= kCirclePoints; ++i) {
      const double a = 2.0 * M_PI * i / kCirclePoints;
      circle.x.push_back(s.fit.circle.centre_m.x() + s.fit.circle.radius_m * std::sin(a));
      circle.y.push_back(s.fit.circle.centre_m.y() + s.fit.circle.radius_m * std::cos(a));
    }
    plot.add_series(circle);
  }
  return plot;
}

int SectionView::side_px() const { return kTablePx; }

QString SectionView::readout(QPointF at) const {
  const double r = std::hypot(at.x(), at.y());
  double clock = std::fmod(std::atan2(at.x(), at.y()) / (2 * M_PI) * 12.0 + 12.0, 12.0);
  if (clock < 0.5) clock += 12.0;
  return tr("x %1 mm, z %2 mm: radius %3 mm at %4 o'clock")
      .arg(at.x() * kMm, 0, 'f', 1)
      .arg(at.y() * kMm, 0, 'f', 1)
      .arg(r * kMm, 0, 'f', 1)
      .arg(clock, 0, 'f', 1);
}

void SectionView::decorate(QPainter& painter, QSize size) {
  const auto* r = document_.result();
  const auto k = section();
  if (!r || !k) return;
  const core::SectionFit& f = r->sections[*k].fit;
  QStringList rows = {
      tr("D_mean %1 ± %2 mm").arg(f.d_mean_m * kMm, 0, 'f', 1).arg(f.sd.d_mean_m * kMm, 0, 'f', 1),
      tr("D_min %1 ± %2 mm").arg(f.d_min_m * kMm, 0, 'f', 1).arg(f.sd.d_min_m * kMm, 0, 'f', 1),
      tr("D_max %1 ± %2 mm").arg(f.d_max_m * kMm, 0, 'f', 1).arg(f.sd.d_max_m * kMm, 0, 'f', 1),
      tr("D_x %1, D_y %2 mm").arg(f.d_horizontal_m * kMm, 0, 'f', 1).arg(f.d_vertical_m * kMm, 0, 'f', 1),
      tr("ovality (ASTM) %1 ± %2 %").arg(f.ovality_pct, 0, 'f', 2).arg(f.sd.ovality_pct, 0, 'f', 2),
      tr("out-of-round (ISO) %1 %").arg(f.out_of_roundness_pct, 0, 'f', 2),
      tr("area loss %1 ± %2 %").arg(f.area_loss_pct, 0, 'f', 2).arg(f.sd.area_loss_pct, 0, 'f', 2),
      tr("circle r %1 mm").arg(f.circle.radius_m * kMm, 0, 'f', 1),
      tr("residual %1 mm").arg(f.residual_sigma_m * kMm, 0, 'f', 1),
      tr("points %1 (%2 in)").arg(f.points).arg(f.inliers),
      tr("flow area %1 ± %2 %").arg(f.flow_area_pct, 0, 'f', 1).arg(f.sd.flow_area_pct, 0, 'f', 1),
      tr("nominal D %1 mm").arg(2 * r->radius_m * kMm, 0, 'f', 1),
  };
  if (f.deposit)
    rows.insert(rows.size() - 1, tr("deposit %1 ± %2 mm (%3 %)")
                                     .arg(f.deposit_height_m * kMm, 0, 'f', 0)
                                     .arg(f.sd.deposit_height_m * kMm, 0, 'f', 0)
                                     .arg(f.deposit_height_pct, 0, 'f', 1));
  rows_ = rows;
  const QFontMetrics m(painter.font());
  const int h = m.height() * static_cast<int>(rows.size()) + 2 * kMarginPx;
  const QRect box(size.width() - kTablePx, (size.height() - h) / 2, kTablePx - kMarginPx, h);
  painter.setPen(Qt::black);
  painter.setBrush(QColor(255, 255, 255, 220));
  painter.drawRect(box);
  for (int i = 0; i < rows.size(); ++i)
    painter.drawText(box.adjusted(6, 4 + i * m.height(), 0, 0), Qt::AlignLeft | Qt::AlignTop, rows[i]);
}

}  // namespace pipescan::view
