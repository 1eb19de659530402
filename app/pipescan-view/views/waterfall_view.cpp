#include "waterfall_view.h"

#include "pipescan/reports/report_figures.h"

namespace pipescan::view {

WaterfallView::WaterfallView(Document& document, QWidget* parent) : PlotView(document, parent) {
  mode_ = new QComboBox(this);
  mode_->addItems({tr("Range over time"), tr("Range by angle over time")});
  mode_->move(4, 2);
  connect(mode_, &QComboBox::currentIndexChanged, this, [this] { invalidate(); });
}

void WaterfallView::set_by_angle(bool on) { mode_->setCurrentIndex(on ? 1 : 0); }

std::optional<viz::Plot> WaterfallView::build() {
  const auto* r = document_.result();
  if (!r) return std::nullopt;
  return mode_->currentIndex() == 1 ? reports::angle_waterfall_plot(*r) : reports::waterfall_plot(*r);
}

QString WaterfallView::readout(QPointF at) const {
  if (mode_->currentIndex() == 1)
    return tr("time %1 s, head %2 grad").arg(at.x(), 0, 'f', 2).arg(at.y(), 0, 'f', 1);
  return tr("time %1 s, range %2 m").arg(at.x(), 0, 'f', 2).arg(at.y(), 0, 'f', 3);
}

}  // namespace pipescan::view
