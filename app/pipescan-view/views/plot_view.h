#pragma once
// A view drawn as a viz::Plot of the document (waterfall, centre track, along the pipe, section,
// A-scan): the plot is rebuilt when the analysis or the view's key changes and rendered at the
// widget's size; the cursor is a line on it; a click seeks; a right-drag is a ruler; the hover
// readout is emitted for the status bar.
#include <QComboBox>
#include <QImage>
#include <QWidget>
#include <optional>

#include "../document.h"
#include "pipescan/viz/plot.h"

namespace pipescan::view {

class PlotView : public QWidget {
  Q_OBJECT
 public:
  PlotView(Document& document, QWidget* parent = nullptr);
  // The view as it is drawn, at any size (PNG export, screenshots).
  QImage render_image(QSize size);
  // Data coordinates of a widget pixel, when a plot is shown.
  std::optional<QPointF> data_at(QPointF pixel) const;
  std::optional<QPointF> pixel_of(QPointF at) const;
  // The legend's box in the last image (none: left out); the cursor line goes round it.
  std::optional<QRectF> legend_box() const { return plot_ ? plot_->legend_box() : std::nullopt; }

 signals:
  void hovered(const QString& readout);

 protected:
  // The plot from the document; nullopt while there is nothing to show.
  virtual std::optional<viz::Plot> build() = 0;
  // What the plot depends on beyond the analysis (a section index, a ping): a change rebuilds it.
  virtual long long key() const { return 0; }
  // The cursor's x in the plot's units (time by default); nullopt = no cursor line.
  virtual std::optional<double> cursor_x() const { return document_.cursor_s(); }
  virtual void clicked(QPointF at) { document_.set_cursor(at.x()); }
  virtual QString readout(QPointF at) const;
  // Drawn over the plot (a labeling mark, a metrics table).
  virtual void decorate(QPainter& /*painter*/, QSize /*size*/) {}
  // Pixels kept free at the right of the plot for decorate()'s side table.
  virtual int side_px() const { return 0; }
  // A view that draws one of several plots: a chooser in its corner, and which one it shows.
  void set_modes(const QStringList& names);
  int mode() const;
  void set_mode(int index);
  void invalidate();

  void paintEvent(QPaintEvent* event) override;
  void resizeEvent(QResizeEvent* event) override;
  void mouseMoveEvent(QMouseEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;
  void mouseReleaseEvent(QMouseEvent* event) override;

  Document& document_;

 private:
  void ensure(QSize size);
  void draw_overlays(QPainter& painter, QSize size);
  std::optional<viz::Plot> plot_;
  QImage image_;
  QString legend_tip_;  // for image_'s size: empty when the plot draws its legend
  bool stale_ = true;
  long long built_key_ = -1;
  std::optional<QPointF> ruler_from_, ruler_to_;  // data coordinates
  QComboBox* modes_ = nullptr;
};

}  // namespace pipescan::view
