#pragma once
// Echo intensity by range over time with the detected ranges (the report's waterfall), the cursor
// as a line; a click seeks to that time.
#include "plot_view.h"

namespace pipescan::view {

class WaterfallView : public PlotView {
  Q_OBJECT
 public:
  using PlotView::PlotView;

 protected:
  std::optional<viz::Plot> build() override;
  QString readout(QPointF at) const override;
};

}  // namespace pipescan::view
