#include "ascan_view.h"

#include <QPainter>
#include <QWheelEvent>
#include <algorithm>
#include <cmath>

#include "pipescan/io/ping_protocol/ping360_units.h"

namespace pipescan::view {
namespace {

const QColor kRaw(150, 150, 150), kSmoothed(31, 119, 180), kFloor(44, 160, 44), kThreshold(255, 127, 14),
    kStrong(214, 39, 40), kResponse(148, 103, 189), kCandidate(23, 190, 207);
const QColor kPick(214, 39, 40), kFiltered(140, 86, 75), kSuggestion(255, 127, 14), kLabel(0, 160, 0);
constexpr double kZoomStep = 1.25;
constexpr double kMaxCount = 255.0;
constexpr double kMarkLabelPx = 4.0;  // a mark's label, right of and below its top

viz::PlotSeries series(const std::string& name, const QColor& colour, double width = 1.2) {
  return viz::PlotSeries{name, {}, {}, colour, viz::PlotSeries::Style::Line, width};
}

// One stage as a series in range (m), from sample `start`.
void fill(viz::PlotSeries& s, const std::vector<double>& v, std::size_t start, double step_m,
          double scale = 1.0) {
  for (std::size_t i = 0; i < v.size(); ++i) {
    s.x.push_back(static_cast<double>(start + i) * step_m);
    s.y.push_back(v[i] * scale);
  }
}

}  // namespace

void AscanView::set_ping(std::optional<std::size_t> ping) {
  ping_ = ping;
  update();
}

void AscanView::set_marks(std::optional<double> suggestion_m, std::optional<double> label_m) {
  suggestion_m_ = suggestion_m;
  label_m_ = label_m;
  update();
}

std::optional<std::size_t> AscanView::ping() const { return ping_ ? ping_ : document_.cursor_ping(); }

long long AscanView::key() const {
  const auto p = ping();
  return (p ? static_cast<long long>(*p) : -1) * 1024 + zoom_key_ % 1024;
}

std::optional<viz::Plot> AscanView::build() {
  const auto p = ping();
  if (!p) return std::nullopt;
  const auto profile = document_.profile(*p);
  if (!profile) return std::nullopt;
  const core::SonarProfile view = profile->view();
  const double step = view.range_step_m();
  const core::DetectorStages st = document_.stages(*p);
  viz::PlotOptions o;
  // The head's device angle, and where the beam points in the section in the defect list's unit.
  const auto rec = document_.record(*p);
  QString beam;
  if (rec) {
    double hour = std::fmod(rec->beam_clock_rad / (2 * M_PI) * 12.0, 12.0);
    if (hour < 0.0) hour += 12.0;
    if (hour < 0.05) hour += 12.0;  // 12 o'clock, not 0
    beam = tr(", beam at %1 o'clock").arg(hour, 0, 'f', 1);
  }
  title_ =
      tr("Ping %1 at %2 s, head %3 grad%4: detector %5")
          .arg(*p)
          .arg(view.t_s, 0, 'f', 3)
          .arg(profile->angle_grad)
          .arg(beam)
          .arg(QString::fromStdString(std::string(core::to_string(document_.options().ranges.detector))));
  o.title = title_.toStdString();
  // What the sonar was set to for this ping, as recorded (nowhere else on screen).
  settings_ = tr("%1 m range, %2 samples, gain %3, %4 kHz, %5 µs")
                  .arg(view.max_range_m(), 0, 'f', 2)
                  .arg(view.intensity.size())
                  .arg(view.gain_setting)
                  .arg(view.frequency_hz / 1e3, 0, 'f', 0)
                  .arg(view.transmit_duration_s * 1e6, 0, 'f', 0);
  o.x_label = (tr("range (m); ") + settings_).toStdString();
  o.y_label = "intensity (counts)";
  o.y_min = 0.0;
  o.y_max = kMaxCount * 1.05;
  o.x_min = zoom_min_m_.value_or(0.0);
  o.x_max = zoom_max_m_.value_or(view.max_range_m());
  viz::Plot plot(o);
  auto raw = series("raw", kRaw, 1.0);
  for (std::size_t i = 0; i < profile->samples.size(); ++i) {
    raw.x.push_back(static_cast<double>(i) * step);
    raw.y.push_back(profile->samples[i]);
  }
  plot.add_series(raw);
  const std::pair<const std::vector<double>*, viz::PlotSeries> levels[] = {
      {&st.smoothed, series("smoothed", kSmoothed, 1.6)},
      {&st.floor, series("noise floor", kFloor)},
      {&st.threshold, series("candidate threshold", kThreshold)},
      {&st.strong, series("acquire threshold", kStrong, 0.8)},
  };
  for (auto [values, s] : levels) {
    if (values->empty()) continue;
    fill(s, *values, st.start, step);
    plot.add_series(s);
  }
  if (!st.response.empty()) {
    // The edge response in its own units, scaled so its threshold sits at half height.
    const double scale = st.response_threshold > 0 ? kMaxCount / 2 / st.response_threshold : 1.0;
    auto s = series("edge response (threshold at 128)", kResponse);
    fill(s, st.response, st.response_start, step, scale);
    plot.add_series(s);
  }
  if (!st.candidate_bins.empty()) {
    viz::PlotSeries c{"candidates", {}, {}, kCandidate, viz::PlotSeries::Style::Points, 4.0};
    for (double b : st.candidate_bins) {
      c.x.push_back(b * step);
      const auto i = std::min(profile->samples.size() - 1, static_cast<std::size_t>(std::max(0.0, b)));
      c.y.push_back(profile->samples[i]);
    }
    plot.add_series(c);
  }
  return plot;
}

void AscanView::vertical(QPainter& painter, double range_m, const QColor& colour, const QString& label) {
  const auto top = pixel_of({range_m, kMaxCount});
  const auto bottom = pixel_of({range_m, 0.0});
  if (!top || !bottom) return;
  painter.setPen(QPen(colour, 2.0, Qt::DashLine));
  painter.drawLine(*top, *bottom);
  // Below the marks already labelled where it would overlap one (the pick and the suggestion are often
  // the same range).
  const QFontMetricsF m(painter.font());
  QRectF box(*top + QPointF(kMarkLabelPx, kMarkLabelPx), m.size(0, label));
  while (std::any_of(mark_labels_.begin(), mark_labels_.end(),
                     [&](const QRectF& b) { return b.intersects(box); }))
    box.translate(0.0, m.height());
  painter.drawText(box, Qt::AlignLeft | Qt::AlignTop, label);
  mark_labels_.push_back(box);
}

void AscanView::decorate(QPainter& painter, QSize) {
  mark_labels_.clear();
  const auto p = ping();
  if (!p) return;
  if (const auto rec = document_.record(*p)) {
    if (std::isfinite(rec->raw_range_m)) vertical(painter, rec->raw_range_m, kPick, tr("pick"));
    if (std::isfinite(rec->range_m) && rec->range_m != rec->raw_range_m)
      vertical(painter, rec->range_m, kFiltered, tr("filtered"));
  }
  if (labeling_ && suggestion_m_) vertical(painter, *suggestion_m_, kSuggestion, tr("suggestion"));
  if (labeling_ && label_m_) vertical(painter, *label_m_, kLabel, tr("label"));
  if (labeling_ && dragged_m_) vertical(painter, *dragged_m_, kLabel, tr("release to label"));
}

void AscanView::clicked(QPointF at) {
  if (!labeling_) return;
  dragged_m_ = std::max(0.0, at.x());
  update();
}

void AscanView::mouseReleaseEvent(QMouseEvent* event) {
  PlotView::mouseReleaseEvent(event);
  if (!labeling_ || !dragged_m_) return;
  const double range = *dragged_m_;
  dragged_m_.reset();
  emit rangePicked(range);
}

QString AscanView::readout(QPointF at) const {
  const auto p = ping();
  if (!p) return {};
  return tr("ping %1: range %2 m, intensity %3").arg(*p).arg(at.x(), 0, 'f', 3).arg(at.y(), 0, 'f', 0);
}

void AscanView::wheelEvent(QWheelEvent* event) {
  const auto at = data_at(event->position());
  const auto p = ping();
  const auto profile = p ? document_.profile(*p) : nullptr;
  if (!at || !profile) return;
  const double lo = zoom_min_m_.value_or(0.0), hi = zoom_max_m_.value_or(profile->view().max_range_m());
  const double f = event->angleDelta().y() > 0 ? 1.0 / kZoomStep : kZoomStep;
  zoom_min_m_ = std::max(0.0, at->x() - (at->x() - lo) * f);
  zoom_max_m_ = at->x() + (hi - at->x()) * f;
  ++zoom_key_;
  update();
}

void AscanView::mouseDoubleClickEvent(QMouseEvent*) {
  zoom_min_m_.reset();
  zoom_max_m_.reset();
  ++zoom_key_;
  update();
}

}  // namespace pipescan::view
