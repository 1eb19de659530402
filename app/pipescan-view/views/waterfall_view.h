#pragma once
// Echo intensity by range over time with the detected ranges (the report's waterfall), or the
// detected range by head angle over time; the cursor as a line; a click seeks to that time.
#include "plot_view.h"

namespace pipescan::view {

class WaterfallView : public PlotView {
  Q_OBJECT
 public:
  WaterfallView(Document& document, QWidget* parent = nullptr);
  void set_by_angle(bool on) { set_mode(on ? 1 : 0); }

 protected:
  std::optional<viz::Plot> build() override;
  QString readout(QPointF at) const override;
};

}  // namespace pipescan::view
