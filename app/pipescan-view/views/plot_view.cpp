#include "plot_view.h"

#include <QMouseEvent>
#include <QPainter>
#include <cmath>

namespace pipescan::view {
namespace {

const QColor kCursorColour(255, 140, 0);
const QColor kRulerColour(220, 0, 220);
constexpr double kCursorWidthPx = 2.0;
constexpr int kChooserMarginPx = 2;

// The legend a plot too small to hold it leaves out, as the view's tooltip: a coloured key a line.
QString legend_tip(const std::vector<pipescan::viz::PlotLegendEntry>& entries) {
  if (entries.empty()) return {};
  QString html = "<b>Legend</b> (enlarge the view to draw it)";
  for (const auto& e : entries)
    html += QString("<br><span style=\"color:%1\">&#9632;</span> %2")
                .arg(e.colour.name(), QString::fromStdString(e.label).toHtmlEscaped());
  return html;
}

}  // namespace

PlotView::PlotView(Document& document, QWidget* parent) : QWidget(parent), document_(document) {
  setMouseTracking(true);
  setMinimumSize(200, 150);
  connect(&document_, &Document::analysisChanged, this, &PlotView::invalidate);
  connect(&document_, &Document::opened, this, &PlotView::invalidate);
  connect(&document_, &Document::cursorChanged, this, [this] { update(); });
  connect(&document_, &Document::indexChanged, this, [this] { update(); });
}

void PlotView::invalidate() {
  stale_ = true;
  update();
}

void PlotView::ensure(QSize size) {
  if (stale_ || key() != built_key_) {
    built_key_ = key();
    plot_ = build();
    stale_ = false;
    image_ = QImage();
  }
  if (!plot_) return;
  if (image_.size() != size) {
    plot_->options().width_px = std::max(1, size.width() - side_px());
    plot_->options().height_px = size.height();
    plot_->options().title_inset_left_px = modes_ ? modes_->width() + 2 * kChooserMarginPx : 0;
    image_ = plot_->render();
    legend_tip_ = plot_->legend_shown() ? QString() : legend_tip(plot_->legend_entries());
  }
}

void PlotView::draw_overlays(QPainter& painter, QSize size) {
  if (!plot_) return;
  if (const auto x = cursor_x()) {
    const auto l = plot_->limits();
    const double px = plot_->to_pixel(*x, l[2]).x();
    const double top = plot_->to_pixel(*x, l[3]).y(), bottom = plot_->to_pixel(*x, l[2]).y();
    painter.setPen(QPen(kCursorColour, kCursorWidthPx));
    // Around the legend, never through its text.
    const auto box = plot_->legend_box();
    if (box && px >= box->left() && px <= box->right()) {
      if (box->top() > top) painter.drawLine(QPointF(px, top), QPointF(px, box->top()));
      if (box->bottom() < bottom) painter.drawLine(QPointF(px, box->bottom()), QPointF(px, bottom));
    } else {
      painter.drawLine(QPointF(px, top), QPointF(px, bottom));
    }
  }
  if (ruler_from_ && ruler_to_) {
    const QPointF a = plot_->to_pixel(ruler_from_->x(), ruler_from_->y());
    const QPointF b = plot_->to_pixel(ruler_to_->x(), ruler_to_->y());
    painter.setPen(QPen(kRulerColour, kCursorWidthPx));
    painter.drawLine(a, b);
    const QPointF d = *ruler_to_ - *ruler_from_;
    const double angle_deg = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
    painter.drawText(b + QPointF(6, -6),
                     QString("%1 (%2°)").arg(std::hypot(d.x(), d.y()), 0, 'g', 4).arg(angle_deg, 0, 'f', 1));
  }
  decorate(painter, size);
}

QImage PlotView::render_image(QSize size) {
  ensure(size);
  QImage out(size, QImage::Format_RGB32);
  out.fill(Qt::white);
  QPainter painter(&out);
  if (plot_) {
    painter.drawImage(0, 0, image_);
    draw_overlays(painter, size);
  } else {
    painter.drawText(out.rect(), Qt::AlignCenter, document_.analysing() ? tr("Analysing…") : tr("No data"));
  }
  painter.end();
  ensure(this->size());  // back to the widget's own size
  return out;
}

void PlotView::paintEvent(QPaintEvent*) {
  ensure(size());
  QPainter painter(this);
  painter.fillRect(rect(), Qt::white);
  if (!plot_) {
    painter.drawText(rect(), Qt::AlignCenter, document_.analysing() ? tr("Analysing…") : tr("No data"));
    return;
  }
  painter.drawImage(0, 0, image_);
  draw_overlays(painter, size());
  // On screen only: an export at another size says nothing about this window's legend.
  if (legend_tip_ != toolTip()) setToolTip(legend_tip_);
}

void PlotView::resizeEvent(QResizeEvent*) { update(); }

std::optional<QPointF> PlotView::data_at(QPointF pixel) const {
  if (!plot_) return std::nullopt;
  return plot_->from_pixel(pixel);
}

std::optional<QPointF> PlotView::pixel_of(QPointF at) const {
  if (!plot_) return std::nullopt;
  return plot_->to_pixel(at.x(), at.y());
}

void PlotView::set_modes(const QStringList& names) {
  modes_ = new QComboBox(this);
  modes_->addItems(names);
  modes_->setSizeAdjustPolicy(QComboBox::AdjustToContents);
  modes_->adjustSize();
  modes_->move(kChooserMarginPx, kChooserMarginPx);
  connect(modes_, &QComboBox::currentIndexChanged, this, [this] { invalidate(); });
}

int PlotView::mode() const { return modes_ ? modes_->currentIndex() : 0; }

void PlotView::set_mode(int index) {
  if (modes_) modes_->setCurrentIndex(index);
}

QString PlotView::readout(QPointF at) const {
  return QString("x %1, y %2").arg(at.x(), 0, 'f', 3).arg(at.y(), 0, 'f', 3);
}

void PlotView::mouseMoveEvent(QMouseEvent* event) {
  const auto d = data_at(event->position());
  if (!d) return;
  emit hovered(readout(*d));
  if (event->buttons() & Qt::RightButton) {
    ruler_to_ = d;
    update();
  } else if (event->buttons() & Qt::LeftButton) {
    clicked(*d);
  }
}

void PlotView::mousePressEvent(QMouseEvent* event) {
  const auto d = data_at(event->position());
  if (!d) return;
  if (event->button() == Qt::RightButton) {
    ruler_from_ = d;
    ruler_to_ = d;
    update();
  } else if (event->button() == Qt::LeftButton) {
    clicked(*d);
  }
}

void PlotView::mouseReleaseEvent(QMouseEvent*) {}

}  // namespace pipescan::view
