#include "timeline_bar.h"

#include <QHBoxLayout>
#include <QPainter>
#include <QSignalBlocker>

namespace pipescan::view {
namespace {

constexpr int kSliderSteps = 100000;
constexpr int kSpeedDecimals = 2;

// The speed box's arrows and wheel walk the playback's ladder; typed speeds are taken as they are.
class SpeedBox final : public QDoubleSpinBox {
 public:
  SpeedBox(Playback& playback, QWidget* parent) : QDoubleSpinBox(parent), playback_(playback) {}
  void stepBy(int steps) override {
    for (; steps > 0; --steps) playback_.faster();
    for (; steps < 0; ++steps) playback_.slower();
  }

 protected:
  StepEnabled stepEnabled() const override { return StepUpEnabled | StepDownEnabled; }

 private:
  Playback& playback_;
};
constexpr int kMarkHeightPx = 5;
const QColor kDefectMark(214, 39, 40);

}  // namespace

TimelineBar::TimelineBar(Document& document, Playback& playback, QWidget* parent)
    : QWidget(parent), document_(document), playback_(playback) {
  auto* row = new QHBoxLayout(this);
  row->setContentsMargins(4, kMarkHeightPx + 2, 4, 2);
  play_ = new QPushButton(tr("Play"), this);
  play_->setFocusPolicy(Qt::NoFocus);
  slider_ = new QSlider(Qt::Horizontal, this);
  slider_->setRange(0, kSliderSteps);
  slider_->setFocusPolicy(Qt::NoFocus);
  speed_ = new SpeedBox(playback_, this);
  speed_->setRange(Playback::kMinSpeed, Playback::kMaxSpeed);
  speed_->setDecimals(kSpeedDecimals);
  speed_->setSuffix("×");
  speed_->setValue(playback_.speed());
  time_ = new QLabel(this);
  jump_ = new QLineEdit(this);
  jump_->setPlaceholderText(tr("go to s or m"));
  jump_->setMaximumWidth(110);
  row->addWidget(play_);
  row->addWidget(slider_, 1);
  row->addWidget(time_);
  row->addWidget(speed_);
  row->addWidget(jump_);
  connect(play_, &QPushButton::clicked, &playback_, &Playback::toggle);
  connect(slider_, &QSlider::valueChanged, this, [this](int v) {
    document_.set_cursor(document_.start_s() + (document_.end_s() - document_.start_s()) * v / kSliderSteps);
  });
  connect(speed_, &QDoubleSpinBox::valueChanged, &playback_, &Playback::set_speed);
  // A field done with gives the keys back to the window (Space, Home, the arrows).
  connect(jump_, &QLineEdit::returnPressed, this, [this] {
    if (!jump(jump_->text())) return;
    jump_->clear();
    jump_->clearFocus();
  });
  connect(speed_, &QDoubleSpinBox::editingFinished, speed_, [this] { speed_->clearFocus(); });
  connect(&playback_, &Playback::stateChanged, this, &TimelineBar::sync);
  connect(&document_, &Document::cursorChanged, this, &TimelineBar::sync);
  for (auto signal : {&Document::indexChanged, &Document::analysisChanged})
    connect(&document_, signal, this, &TimelineBar::sync);
  sync();
}

bool TimelineBar::jump(const QString& text) {
  QString t = text.trimmed();
  const bool station = t.endsWith('m');
  if (station) t.chop(1);
  bool ok = false;
  const double v = t.trimmed().toDouble(&ok);
  if (!ok) return false;
  if (!station) {
    document_.set_cursor(v);
    return true;
  }
  const auto at = document_.time_at_station(v);
  if (at) document_.set_cursor(*at);
  return at.has_value();
}

void TimelineBar::sync() {
  play_->setText(playback_.playing() ? tr("Pause") : tr("Play"));
  const QSignalBlocker a(slider_), b(speed_);
  const double span = std::max(1e-9, document_.end_s() - document_.start_s());
  slider_->setValue(static_cast<int>((document_.cursor_s() - document_.start_s()) / span * kSliderSteps));
  speed_->setValue(playback_.speed());
  QString text = tr("%1 / %2 s").arg(document_.cursor_s(), 0, 'f', 2).arg(document_.end_s(), 0, 'f', 1);
  if (const auto st = document_.station_at(document_.cursor_s())) text += tr("  %1 m").arg(*st, 0, 'f', 2);
  time_->setText(text);
  update();
}

void TimelineBar::paintEvent(QPaintEvent*) {
  const auto* r = document_.result();
  if (!r) return;
  QPainter painter(this);
  const QRect g = slider_->geometry();
  const double span = std::max(1e-9, document_.end_s() - document_.start_s());
  for (const auto& d : r->defects) {
    const auto t0 = document_.time_at_station(d.start_m), t1 = document_.time_at_station(d.end_m);
    if (!t0 || !t1) continue;
    const double x0 = g.left() + (std::min(*t0, *t1) - document_.start_s()) / span * g.width();
    const double x1 = g.left() + (std::max(*t0, *t1) - document_.start_s()) / span * g.width();
    painter.fillRect(QRectF(x0, 1, std::max(2.0, x1 - x0), kMarkHeightPx), kDefectMark);
  }
}

}  // namespace pipescan::view
