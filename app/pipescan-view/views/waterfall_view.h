#pragma once
// Echo intensity by range over time with the detected ranges (the report's waterfall), or the
// detected range by head angle over time; the cursor as a line; a click seeks to that time.
#include <QComboBox>

#include "plot_view.h"

namespace pipescan::view {

class WaterfallView : public PlotView {
  Q_OBJECT
 public:
  WaterfallView(Document& document, QWidget* parent = nullptr);
  void set_by_angle(bool on);

 protected:
  std::optional<viz::Plot> build() override;
  QString readout(QPointF at) const override;

 private:
  QComboBox* mode_;
};

}  // namespace pipescan::view
