#include "waterfall_view.h"

#include "pipescan/reports/report_figures.h"

namespace pipescan::view {

std::optional<viz::Plot> WaterfallView::build() {
  const auto* r = document_.result();
  if (!r) return std::nullopt;
  return reports::waterfall_plot(*r);
}

QString WaterfallView::readout(QPointF at) const {
  return tr("time %1 s, range %2 m").arg(at.x(), 0, 'f', 2).arg(at.y(), 0, 'f', 3);
}

}  // namespace pipescan::view
