#pragma once
// A section metric along the pipe (D_mean, ovality, area loss, or the unrolled deviation map) with
// the defect rules' bands, as the report draws it; the cursor at its station; a click jumps to the
// section nearest the clicked station.
#include "plot_view.h"

namespace pipescan::view {

class AlongPipeView : public PlotView {
  Q_OBJECT
 public:
  AlongPipeView(Document& document, QWidget* parent = nullptr);
  // "d_mean_m", "ovality_pct", "area_loss_pct", "flow_area_pct", "deposit_height_pct" or
  // "deviation_map".
  void set_metric_name(const QString& metric);
  QString metric_name() const;

 protected:
  std::optional<viz::Plot> build() override;
  std::optional<double> cursor_x() const override { return document_.station_at(document_.cursor_s()); }
  void clicked(QPointF at) override;
  QString readout(QPointF at) const override;
  void decorate(QPainter& painter, QSize size) override;  // the defects' station bands
};

}  // namespace pipescan::view
