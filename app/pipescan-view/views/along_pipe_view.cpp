#include "along_pipe_view.h"

#include <QPainter>
#include <algorithm>
#include <string>

#include "pipescan/reports/report_figures.h"

namespace pipescan::view {
namespace {

const QColor kDefectBand(214, 39, 40, 50);
// The modes' metrics, in the chooser's order (reports::metric_plot's names, then the map).
const std::string kMetrics[] = {"d_mean_m",      "ovality_pct",        "area_loss_pct",
                                "flow_area_pct", "deposit_height_pct", "deviation_map"};
constexpr double kMinBandPx = 3.0;

}  // namespace

AlongPipeView::AlongPipeView(Document& document, QWidget* parent) : PlotView(document, parent) {
  set_modes({tr("Mean diameter"), tr("Ovality (ASTM F1216)"), tr("Area loss"), tr("Flow area (capacity)"),
             tr("Deposit height"), tr("Deviation map")});
}

void AlongPipeView::set_metric_name(const QString& metric) {
  const auto it = std::find(std::begin(kMetrics), std::end(kMetrics), metric.toStdString());
  if (it != std::end(kMetrics)) set_mode(static_cast<int>(it - std::begin(kMetrics)));
}

QString AlongPipeView::metric_name() const { return QString::fromStdString(kMetrics[mode()]); }

std::optional<viz::Plot> AlongPipeView::build() {
  const auto* r = document_.result();
  if (!r || r->sections.empty()) return std::nullopt;
  if (metric_name() == "deviation_map") return reports::deviation_map_plot(*r);
  return reports::metric_plot(*r, metric_name().toStdString(), document_.options().defects);
}

void AlongPipeView::decorate(QPainter& painter, QSize size) {
  const auto* r = document_.result();
  if (!r) return;
  for (const core::Defect& d : r->defects) {
    const auto a = pixel_of({d.start_m, 0.0}), b = pixel_of({d.end_m, 0.0});
    if (!a || !b) continue;
    const double x0 = std::min(a->x(), b->x()), w = std::max(kMinBandPx, std::abs(b->x() - a->x()));
    painter.fillRect(QRectF(x0, 0, w, size.height()), kDefectBand);
  }
}

void AlongPipeView::clicked(QPointF at) {
  if (const auto t = document_.time_at_station(at.x())) document_.set_cursor(*t);
}

QString AlongPipeView::readout(QPointF at) const {
  const auto* r = document_.result();
  const auto t = document_.time_at_station(at.x());
  if (!r || !t) return tr("station %1 m").arg(at.x(), 0, 'f', 2);
  const auto k = document_.section_at(*t);
  const auto& f = r->sections[*k].fit;
  const QString deposit = f.deposit ? tr(", deposit %1 ± %2 % of D")
                                          .arg(f.deposit_height_pct, 0, 'f', 1)
                                          .arg(f.sd.deposit_height_pct, 0, 'f', 1)
                                    : QString();
  return tr("station %1 m: section %2, D_mean %3 ± %4 mm, ovality %5 ± %6 %, area loss %7 ± %8 %, flow area "
            "%9 % of nominal%10%11")
      .arg(f.station_m, 0, 'f', 2)
      .arg(f.index)
      .arg(f.d_mean_m * 1e3, 0, 'f', 1)
      .arg(f.sd.d_mean_m * 1e3, 0, 'f', 1)
      .arg(f.ovality_pct, 0, 'f', 2)
      .arg(f.sd.ovality_pct, 0, 'f', 2)
      .arg(f.area_loss_pct, 0, 'f', 2)
      .arg(f.sd.area_loss_pct, 0, 'f', 2)
      .arg(f.flow_area_pct, 0, 'f', 1)
      .arg(deposit)
      .arg(f.reliable() ? QString() : tr(" (unreliable: %1)").arg(QString::fromStdString(f.reasons())));
}

}  // namespace pipescan::view
