#include "waterfall_view.h"

#include "pipescan/reports/report_figures.h"

namespace pipescan::view {

WaterfallView::WaterfallView(Document& document, QWidget* parent) : PlotView(document, parent) {
  set_modes({tr("Range over time"), tr("Range by angle over time")});
}

std::optional<viz::Plot> WaterfallView::build() {
  const auto* r = document_.result();
  if (!r) return std::nullopt;
  return mode() == 1 ? reports::angle_waterfall_plot(*r) : reports::waterfall_plot(*r);
}

QString WaterfallView::readout(QPointF at) const {
  if (mode() == 1) return tr("time %1 s, head %2 grad").arg(at.x(), 0, 'f', 2).arg(at.y(), 0, 'f', 1);
  return tr("time %1 s, range %2 m").arg(at.x(), 0, 'f', 2).arg(at.y(), 0, 'f', 3);
}

}  // namespace pipescan::view
