#pragma once
// The profile at the cursor with every stage of its range extraction (raw, smoothed, the floor and
// thresholds or the edge response, the candidates, the pick and the filtered range), the detector
// named. The wheel zooms the range axis, a double-click resets it. In labeling mode a click picks a
// range (rangePicked) instead of seeking, and the suggestion and the label are drawn.
#include <QRectF>
#include <optional>
#include <vector>

#include "plot_view.h"

namespace pipescan::view {

class AscanView : public PlotView {
  Q_OBJECT
 public:
  using PlotView::PlotView;
  // Shows this ping instead of the cursor's (labeling); nullopt follows the cursor.
  void set_ping(std::optional<std::size_t> ping);
  void set_labeling(bool on) { labeling_ = on; }
  void set_marks(std::optional<double> suggestion_m, std::optional<double> label_m);
  std::optional<std::size_t> ping() const;
  // The recorded settings of the profile shown: range, samples, gain, frequency, transmit ("" when none).
  QString settings_text() const { return settings_; }
  // The plot's title: the ping, the head's device angle, the beam's clock position, the detector.
  QString title_text() const { return title_; }
  // Where the last paint put the marks' labels (pick, filtered, suggestion, label): never on each other.
  const std::vector<QRectF>& mark_label_boxes() const { return mark_labels_; }

 signals:
  void rangePicked(double range_m);

 protected:
  std::optional<viz::Plot> build() override;
  long long key() const override;
  std::optional<double> cursor_x() const override { return std::nullopt; }
  void clicked(QPointF at) override;
  QString readout(QPointF at) const override;
  void decorate(QPainter& painter, QSize size) override;
  void wheelEvent(QWheelEvent* event) override;
  void mouseDoubleClickEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

 private:
  QString settings_, title_;
  void vertical(QPainter& painter, double range_m, const QColor& colour, const QString& label);
  std::optional<std::size_t> ping_;
  bool labeling_ = false;
  std::optional<double> suggestion_m_, label_m_;
  std::optional<double> dragged_m_;  // the range under a press or drag, picked on release
  std::optional<double> zoom_min_m_, zoom_max_m_;
  long long zoom_key_ = 0;  // bumped by each zoom, so the plot is rebuilt
  std::vector<QRectF> mark_labels_;
};

}  // namespace pipescan::view
