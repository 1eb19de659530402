#include "fan_view.h"

#include <QActionGroup>
#include <QMenu>
#include <QMouseEvent>
#include <QPainter>
#include <QToolButton>
#include <algorithm>
#include <cmath>

#include "pipescan/io/ping_protocol/ping360_device.h"
#include "pipescan/io/ping_protocol/ping360_units.h"

namespace pipescan::view {
namespace {

// The fan shows 2.5 pipe radii, as the report's polar images do.
constexpr double kRangeRadii = 2.5;
constexpr double kMinRange_m = 0.1;
constexpr int kRings = 6;  // about this many, at round ranges
constexpr double kGains[] = {0.5, 1.0, 2.0, 4.0};
constexpr double kContrasts[] = {0.0, 10.0, 20.0, 40.0};
constexpr double kSigmas = 2.0;  // the confidence ellipse
constexpr double kMaxCount = 255.0;
const QColor kWall(255, 60, 60), kSection(80, 255, 80), kNominal(255, 255, 255, 120), kCentre(255, 220, 0),
    kRuler(255, 0, 255);

// The angle a profile covers: the head's step from the ping before, the short way round; one
// gradian for the first ping and a parked head (rad).
double head_step_rad(const pipeline::ProfileIndex& index, std::size_t i) {
  if (i == 0 || i >= index.size()) return io::ping::grad_to_rad(1.0);
  const int d = io::ping::head_step_grad(static_cast<int>(index.entries()[i - 1].angle_grad),
                                         static_cast<int>(index.entries()[i].angle_grad));
  return io::ping::grad_to_rad(std::max(1, d));
}

}  // namespace

FanView::FanView(Document& document, QWidget* parent) : QWidget(parent), document_(document) {
  setMouseTracking(true);
  setMinimumSize(240, 240);
  build_look_menu();
  connect(&document_, &Document::cursorChanged, this, [this] { update(); });
  connect(&document_, &Document::opened, this, [this] { fan_.reset(); });
  for (auto signal : {&Document::analysisChanged, &Document::indexChanged})
    connect(&document_, signal, this, [this] {
      cache_key_ = -1;  // a new result redraws the same ping's turn
      update();
    });
}

// The look button in the corner: palette, gain, contrast, range.
void FanView::build_look_menu() {
  auto* button = new QToolButton(this);
  button->setText(tr("Look"));
  button->setPopupMode(QToolButton::InstantPopup);
  look_menu_ = new QMenu(button);
  // Each choice is checkable in an exclusive group, its value in the action's data.
  const auto choices = [this](const QString& title, const char* key, const auto& values, auto label,
                              auto apply) {
    QMenu* sub = look_menu_->addMenu(title);
    auto* group = new QActionGroup(sub);
    for (const auto v : values) {
      QAction* a = sub->addAction(label(v), this, [this, v, apply] {
        FanLook l = look_;
        apply(l, v);
        set_look(l);
      });
      a->setCheckable(true);
      a->setData(QVariant::fromValue(static_cast<double>(v)));
      a->setProperty("look", key);
      group->addAction(a);
    }
  };
  choices(
      tr("Palette"), "palette", viz::kSonarColourMaps,
      [](viz::ColourMap m) { return QString::fromStdString(viz::to_string(m)); },
      [](FanLook& l, viz::ColourMap m) { l.palette = m; });
  choices(
      tr("Gain"), "gain", kGains, [](double g) { return QString("×%1").arg(g); },
      [](FanLook& l, double g) { l.gain = g; });
  choices(
      tr("Contrast (counts off)"), "contrast", kContrasts, [](double c) { return QString::number(c); },
      [](FanLook& l, double c) { l.contrast = c; });
  QAction* fit = look_menu_->addAction(tr("Fit the pipe (2.5 radii)"));
  fit->setCheckable(true);
  fit->setProperty("look", "fit");
  connect(fit, &QAction::triggered, this, [this](bool on) {
    FanLook l = look_;
    l.fit_pipe = on;
    set_look(l);
  });
  button->setMenu(look_menu_);
  button->move(4, 4);
  tick_look_menu();
}

void FanView::tick_look_menu() {
  if (!look_menu_) return;
  for (QAction* a : look_menu_->findChildren<QAction*>()) {
    const QString key = a->property("look").toString();
    const double v = a->data().toDouble();
    if (key == "palette") a->setChecked(static_cast<int>(v) == static_cast<int>(look_.palette));
    if (key == "gain") a->setChecked(v == look_.gain);
    if (key == "contrast") a->setChecked(v == look_.contrast);
    if (key == "fit") a->setChecked(look_.fit_pipe);
  }
}

void FanView::set_look(const FanLook& look) {
  look_ = look;
  tick_look_menu();
  fan_.reset();
  cache_key_ = -1;
  update();
}

double FanView::max_range_m() {
  const double pipe_m = std::max(kMinRange_m, kRangeRadii * document_.options().radius_m);
  if (look_.fit_pipe) return pipe_m;
  const auto ping = document_.cursor_ping();
  const auto p = ping ? document_.profile(*ping) : nullptr;
  return p ? std::max(kMinRange_m, p->view().max_range_m()) : pipe_m;
}

viz::SonarFan FanView::make_fan(int size_px) {
  viz::SonarFanOptions o;
  o.size_px = size_px;
  o.max_range_m = max_range_m();
  o.colour_map = look_.palette;
  o.ring_count = kRings;
  o.zero_clock_hour = document_.options().tracker.mounting.ping360.zero_clock_hour;
  o.clockwise = !document_.options().tracker.mounting.ping360.counter_clockwise;
  return viz::SonarFan(o);
}

viz::SonarFan& FanView::frame_fan(int size_px) {
  if (!fan_ || fan_side_px_ != size_px || fan_->max_range_m() != max_range_m()) {
    fan_ = make_fan(size_px);
    fan_side_px_ = size_px;
  }
  fan_->clear();
  return *fan_;
}

QImage FanView::draw(int size_px) {
  viz::SonarFan& fan = frame_fan(size_px);
  const auto last = document_.cursor_ping();
  std::optional<reports::PingRecord> last_record;
  if (last) {
    const auto& index = document_.index();
    const std::size_t first = index.turn_start(*last);
    std::vector<std::uint8_t> adjusted;
    for (std::size_t i = first; i <= *last; ++i) {
      const auto p = document_.profile(i);
      if (!p) continue;
      core::SonarProfile view = p->view();
      adjusted.resize(p->samples.size());
      for (std::size_t k = 0; k < adjusted.size(); ++k)
        adjusted[k] = static_cast<std::uint8_t>(
            std::clamp((p->samples[k] - look_.contrast) * look_.gain, 0.0, kMaxCount));
      view.intensity = adjusted;
      fan.add_profile(view, head_step_rad(index, i));
      if (const auto rec = document_.record(i)) {
        if (std::isfinite(rec->range_m)) fan.add_point(view.angle_rad, rec->range_m, kWall);
        last_record = rec;
      }
    }
  }
  const auto* r = document_.result();
  if (r && last_record && std::isfinite(last_record->e_x_m)) {
    const double cx = last_record->e_x_m, cz = last_record->e_z_m;
    if (const auto k = document_.section_at(document_.cursor_s()); k && r->sections[*k].fit.fitted)
      fan.add_circle(cx, cz, r->sections[*k].fit.circle.radius_m, kSection);
    fan.add_circle(cx, cz, r->radius_m, kNominal);
  }
  QImage image = fan.render();
  if (last_record && std::isfinite(last_record->e_x_m)) {
    QPainter painter(&image);
    draw_centre(painter, fan, *last_record);
  }
  return image;
}

void FanView::draw_centre(QPainter& painter, const viz::SonarFan& fan, const reports::PingRecord& rec) const {
  double cx = 0, cy = 0, ex = 0, ey = 0;
  fan.to_pixel(rec.e_x_m, rec.e_z_m, cx, cy);
  fan.to_pixel(rec.e_x_m + 1.0, rec.e_z_m, ex, ey);
  const double px_per_m = ex - cx;
  painter.setRenderHint(QPainter::Antialiasing);
  painter.setPen(QPen(kCentre, 2.0));
  painter.drawLine(QPointF(cx - 6, cy), QPointF(cx + 6, cy));
  painter.drawLine(QPointF(cx, cy - 6), QPointF(cx, cy + 6));
  const double sx = kSigmas * std::sqrt(std::max(0.0f, rec.var_x_m2)) * px_per_m;
  const double sz = kSigmas * std::sqrt(std::max(0.0f, rec.var_z_m2)) * px_per_m;
  painter.setBrush(Qt::NoBrush);
  painter.drawEllipse(QPointF(cx, cy), std::max(1.0, sx), std::max(1.0, sz));
}

QImage FanView::render_image(QSize size) {
  const int side = std::min(size.width(), size.height());
  QImage out(size, QImage::Format_RGB32);
  out.fill(Qt::black);
  QPainter painter(&out);
  painter.drawImage(offset(size, side), draw(side));
  if (ruler_from_ && ruler_to_) {
    viz::SonarFan fan = make_fan(side);
    double ax = 0, ay = 0, bx = 0, by = 0;
    fan.to_pixel(ruler_from_->x(), ruler_from_->y(), ax, ay);
    fan.to_pixel(ruler_to_->x(), ruler_to_->y(), bx, by);
    const QPointF o = offset(size, side);
    painter.setPen(QPen(kRuler, 2.0));
    painter.drawLine(QPointF(ax, ay) + o, QPointF(bx, by) + o);
    const QPointF d = *ruler_to_ - *ruler_from_;
    painter.drawText(QPointF(bx, by) + o + QPointF(6, -6),
                     tr("%1 m, %2°")
                         .arg(std::hypot(d.x(), d.y()), 0, 'f', 3)
                         .arg(std::atan2(d.y(), d.x()) * 180 / M_PI, 0, 'f', 1));
  }
  return out;
}

// The profile of the shown turn nearest in angle to a display point, and its sample there.
QString FanView::readout(QPointF m) {
  const double range = std::hypot(m.x(), m.y());
  const auto last = document_.cursor_ping();
  QString text =
      tr("range %1 m, x %2 m, z %3 m").arg(range, 0, 'f', 3).arg(m.x(), 0, 'f', 3).arg(m.y(), 0, 'f', 3);
  if (!last) return text;
  const viz::SonarFan fan = make_fan(std::max(1, std::min(width(), height())));
  const double want = std::atan2(m.x(), m.y());
  std::optional<std::size_t> best;
  double best_d = INFINITY;
  for (std::size_t i = document_.index().turn_start(*last); i <= *last; ++i) {
    const auto p = document_.profile(i);
    if (!p) continue;
    double x = 0, z = 0;
    fan.to_display(p->meta.angle_rad, 1.0, x, z);
    const double d = std::abs(std::remainder(std::atan2(x, z) - want, 2.0 * M_PI));
    if (d < best_d) best_d = d, best = i;
  }
  if (!best) return text;
  const auto p = document_.profile(*best);
  const auto sample = static_cast<std::size_t>(range / p->meta.range_step_m());
  const QString intensity =
      sample < p->samples.size() ? QString::number(p->samples[sample]) : tr("beyond the profile");
  text += tr(": ping %1, head %2 grad, t %3 s, intensity %4")
              .arg(*best)
              .arg(p->angle_grad)
              .arg(p->meta.t_s, 0, 'f', 3)
              .arg(intensity);
  if (const auto st = document_.station_at(p->meta.t_s)) text += tr(", station %1 m").arg(*st, 0, 'f', 2);
  return text;
}

QPointF FanView::offset(QSize size, int side) const {
  return QPointF((size.width() - side) / 2.0, (size.height() - side) / 2.0);
}

std::optional<QPointF> FanView::pixel_of(double angle_rad, double range_m, QSize size) {
  const int side = std::min(size.width(), size.height());
  viz::SonarFan fan = make_fan(side);
  double x = 0, z = 0, c = 0, r = 0;
  fan.to_display(angle_rad, range_m, x, z);
  fan.to_pixel(x, z, c, r);
  return QPointF(c, r) + offset(size, side);
}

void FanView::paintEvent(QPaintEvent*) {
  const auto ping = document_.cursor_ping();
  const long long key = (ping ? static_cast<long long>(*ping) : -1) * 4096 + width() * 64 + height() % 64 +
                        (document_.result() ? 1 : 0);
  if (key != cache_key_ || cache_.size() != size()) {
    cache_ = render_image(size());
    cache_key_ = key;
  }
  QPainter painter(this);
  painter.drawImage(0, 0, cache_);
}

void FanView::mouseMoveEvent(QMouseEvent* event) {
  const int side = std::min(width(), height());
  const QPointF p = event->position() - offset(size(), side);
  const double scale = max_range_m() / (side / 2.0);
  const QPointF m((p.x() - side / 2.0) * scale, (side / 2.0 - p.y()) * scale);
  emit hovered(readout(m));
  if (event->buttons() & Qt::RightButton) {
    ruler_to_ = m;
    cache_key_ = -1;
    update();
  }
}

void FanView::mousePressEvent(QMouseEvent* event) {
  const int side = std::min(width(), height());
  const QPointF p = event->position() - offset(size(), side);
  const double scale = max_range_m() / (side / 2.0);
  const QPointF m((p.x() - side / 2.0) * scale, (side / 2.0 - p.y()) * scale);
  if (event->button() == Qt::LeftButton && labeling_) emit rangePicked(std::hypot(m.x(), m.y()));
  if (event->button() != Qt::RightButton) return;
  ruler_from_ = m;
  ruler_to_ = ruler_from_;
}

}  // namespace pipescan::view
