#pragma once
// The centre track over time: e_x, e_z with their spread, or the control confidence weights (the
// report's figures), the cursor as a line; a click seeks. The hover readout gives the ping's
// estimate, variances, weights and flags by name.
#include "plot_view.h"

namespace pipescan::view {

class TrackView : public PlotView {
  Q_OBJECT
 public:
  TrackView(Document& document, QWidget* parent = nullptr);
  void set_weights(bool on) { set_mode(on ? 1 : 0); }

 protected:
  std::optional<viz::Plot> build() override;
  QString readout(QPointF at) const override;
};

}  // namespace pipescan::view
