#pragma once
// The cross-section at the cursor: the wall's radial profile, the circle and ellipse fits and the
// nominal circle (the report's figure), with the section's metrics in a table beside it; a
// right-drag measures distance and angle.
#include "plot_view.h"

namespace pipescan::view {

class SectionView : public PlotView {
  Q_OBJECT
 public:
  using PlotView::PlotView;
  std::optional<std::size_t> section() const;

 protected:
  std::optional<viz::Plot> build() override;
  long long key() const override;
  std::optional<double> cursor_x() const override { return std::nullopt; }
  void clicked(QPointF) override {}
  QString readout(QPointF at) const override;
  void decorate(QPainter& painter, QSize size) override;
  int side_px() const override;
};

}  // namespace pipescan::view
