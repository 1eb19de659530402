#pragma once
// The centre track over time: e_x, e_z with their spread (the report's figure), the cursor as a line;
// a click seeks. The hover readout gives the ping's estimate, weights and flags.
#include "plot_view.h"

namespace pipescan::view {

class TrackView : public PlotView {
  Q_OBJECT
 public:
  using PlotView::PlotView;

 protected:
  std::optional<viz::Plot> build() override;
  QString readout(QPointF at) const override;
};

}  // namespace pipescan::view
