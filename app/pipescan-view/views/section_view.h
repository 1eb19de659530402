#pragma once
// The cross-section at the cursor: the wall's radial profile, the circle and ellipse fits, a deposit's
// top and the nominal circle (the report's figure), with the section's metrics in a table beside
// it; a right-drag measures distance and angle.
#include "plot_view.h"

namespace pipescan::view {

class SectionView : public PlotView {
  Q_OBJECT
 public:
  using PlotView::PlotView;
  std::optional<std::size_t> section() const;
  // The metrics table as last drawn (diameters, ovality by both formulas, flow area, a deposit).
  const QStringList& rows() const { return rows_; }

 protected:
  std::optional<viz::Plot> build() override;
  long long key() const override;
  std::optional<double> cursor_x() const override { return std::nullopt; }
  void clicked(QPointF) override {}
  QString readout(QPointF at) const override;
  void decorate(QPainter& painter, QSize size) override;
  int side_px() const override;

 private:
  QStringList rows_;
};

}  // namespace pipescan::view
