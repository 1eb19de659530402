#include "label_panel.h"

#include <QHBoxLayout>
#include <QShortcut>
#include <QVBoxLayout>
#include <cmath>

namespace pipescan::view {
namespace {

constexpr double kMsPerS = 1e3;
constexpr int kFanShare = 2, kAscanShare = 3;  // of the panel's width

}  // namespace

LabelPanel::LabelPanel(Document& document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* column = new QVBoxLayout(this);
  auto* row = new QHBoxLayout;
  ascan_ = new AscanView(document_, this);
  ascan_->set_labeling(true);
  fan_ = new FanView(document_, this);
  row->addWidget(ascan_, kAscanShare);
  row->addWidget(fan_, kFanShare);
  status_ = new QLabel(this);
  status_->setTextFormat(Qt::PlainText);
  // Wrapped, and never wider than the window: one long line made the labeling window 1900 px wide.
  status_->setWordWrap(true);
  status_->setSizePolicy(QSizePolicy::Ignored, QSizePolicy::Preferred);
  column->addLayout(row, 1);
  column->addWidget(status_);
  connect(ascan_, &AscanView::rangePicked, this, &LabelPanel::label_range);
  connect(this, &LabelPanel::failed, this, [this](const QString& message) {
    status_->setText(tr("NOT SAVED: ") + message);
    status_->setStyleSheet("color: #b00");
    document_.add_problem(tr("labels: ") + message);
  });
  // Another log opened: this session's pings are not its pings.
  connect(&document_, &Document::opened, this, [this] {
    if (!session_) return;
    session_.reset();
    ascan_->set_ping(std::nullopt);
    ascan_->set_marks(std::nullopt, std::nullopt);
    status_->setText(tr("Labeling ended: another log was opened."));
  });
  fan_->set_labeling(true);
  connect(fan_, &FanView::rangePicked, this, &LabelPanel::label_range);
  const std::pair<QKeySequence, void (LabelPanel::*)()> keys[] = {
      {Qt::Key_Return, &LabelPanel::accept},
      {Qt::Key_Enter, &LabelPanel::accept},
      {Qt::Key_N, &LabelPanel::no_wall},
      {Qt::Key_U, &LabelPanel::unsure},
      {Qt::Key_Backspace, &LabelPanel::back},
      {QKeySequence::Undo, &LabelPanel::undo},
      {QKeySequence(Qt::CTRL | Qt::SHIFT | Qt::Key_Z), &LabelPanel::redo},
  };
  for (const auto& [key, action] : keys) {
    auto* s = new QShortcut(key, this);
    s->setContext(Qt::WindowShortcut);
    connect(s, &QShortcut::activated, this, action);
  }
  clock_.start();
}

bool LabelPanel::start(const std::filesystem::path& labels_file, const pipeline::LabelSessionOptions& options,
                       QString* error) {
  document_.wait_until_ready();
  if (!document_.result()) {
    *error = tr("the log could not be analysed: ") + document_.problems().join("; ");
    return false;
  }
  std::vector<pipeline::LabelCandidate> candidates;
  const auto& entries = document_.index().entries();
  for (std::size_t i = 0; i < entries.size(); ++i) {
    pipeline::LabelCandidate c;
    c.ping_index = i;
    c.t_s = entries[i].t_s;
    c.angle_grad = entries[i].angle_grad;
    if (const auto rec = document_.record(i); rec && std::isfinite(rec->raw_range_m)) {
      c.suggestion_m = rec->raw_range_m;
      c.confidence = rec->confidence;
    }
    candidates.push_back(c);
  }
  auto s = pipeline::LabelSession::open(labels_file, document_.session().ping360->filename().string(),
                                        std::move(candidates), options);
  if (!s) {
    *error = QString::fromStdString(io::to_string(s.error()));
    return false;
  }
  session_ = std::move(*s);
  show_current();
  return true;
}

double LabelPanel::now_s() const { return static_cast<double>(clock_.elapsed()) / kMsPerS; }

void LabelPanel::check(const io::Result<void>& ok) {
  show_current();
  if (!ok) emit failed(QString::fromStdString(io::to_string(ok.error())));
  status_->setStyleSheet(ok ? QString() : status_->styleSheet());
  emit labelChanged();
}

void LabelPanel::label_range(double range_m) {
  if (session_) check(session_->set_range(range_m, now_s()));
}
void LabelPanel::accept() {
  if (session_) check(session_->accept_suggestion(now_s()));
}
void LabelPanel::no_wall() {
  if (session_) check(session_->set_no_wall(now_s()));
}
void LabelPanel::unsure() {
  if (session_) check(session_->set_unsure(now_s()));
}
void LabelPanel::back() {
  if (!session_) return;
  session_->back();
  show_current();
}
void LabelPanel::undo() {
  if (session_) check(session_->undo());
}
void LabelPanel::redo() {
  if (session_) check(session_->redo());
}

void LabelPanel::show_current() {
  if (!session_) return;
  const pipeline::LabelCandidate* c = session_->current();
  QString text = tr("%1 / %2 labelled").arg(session_->done()).arg(session_->total());
  if (const double rate = session_->rate_per_minute(); rate > 0)
    text += tr(", %1 a minute").arg(rate, 0, 'f', 1);
  if (const auto eta = session_->eta_s()) text += tr(", %1 min to go").arg(*eta / 60.0, 0, 'f', 1);
  text += tr("  —  file %1").arg(QString::fromStdString(session_->file().string()));
  if (!c) {
    status_->setText(tr("All done: ") + text);
    ascan_->set_marks(std::nullopt, std::nullopt);
    return;
  }
  document_.set_cursor_ping(c->ping_index);
  ascan_->set_ping(c->ping_index);
  const auto label = session_->label_of(c->ping_index);
  ascan_->set_marks(c->suggestion_m, label ? label->range_m : std::nullopt);
  text = tr("Ping %1 (head %2 grad, %3 s), suggestion %4.  ")
             .arg(c->ping_index)
             .arg(c->angle_grad)
             .arg(c->t_s, 0, 'f', 2)
             .arg(c->suggestion_m ? QString("%1 m").arg(*c->suggestion_m, 0, 'f', 3) : tr("none")) +
         text + "\n" +
         tr("Enter accept · click/drag label · N no wall · U unsure · Backspace back · Ctrl+Z undo");
  if (session_->not_this_log() > 0)
    text +=
        "\n" + tr("%1 rows of the labels file name this log's file but not its pings (another log of that "
                  "name): kept, not resumed")
                   .arg(session_->not_this_log());
  status_->setText(text);
}

}  // namespace pipescan::view
