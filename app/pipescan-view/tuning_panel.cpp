#include "tuning_panel.h"

#include <QFileDialog>
#include <QHBoxLayout>
#include <QPushButton>
#include <QScrollArea>
#include <QVBoxLayout>
#include <cmath>

#include "pipescan/io/config/inspect_options_file.h"
#include "pipescan/io/config/pipeline_config.h"
#include "pipescan/io/output/output_file.h"
#include "pipescan/pipeline/options_toml.h"

namespace pipescan::view {
namespace {

// The tracker's tables the panel leaves out: resolve() tunes the estimator to the pipe radius, and
// the mounting is set where the log is opened.
const std::set<std::string> kSkippedTables = {"track.ping360", "track.ping1d", "track.estimator",
                                              "track.circle_fit"};

template <class S>
void add_problems(QStringList& out, const S& options) {
  for (const auto& p : validate(options)) out << QString::fromStdString(p);
}

// One inspection's totals, for the before/after comparison.
QStringList totals(const reports::InspectionResult& r) {
  std::size_t ranged = 0;
  r.pings.for_each([&](const reports::PingRecord& p) { ranged += std::isfinite(p.raw_range_m) ? 1 : 0; });
  return {QString("%1 / %2").arg(ranged).arg(r.pings.size()),
          QString("%1 / %2").arg(r.reliable_sections().size()).arg(r.sections.size()),
          QString::number(r.defects.size()),
          QString::number(r.worst_reliable(&core::SectionFit::area_loss_pct), 'f', 2),
          QString::number(r.worst_reliable(&core::SectionFit::ovality_pct), 'f', 2)};
}

}  // namespace

TuningPanel::TuningPanel(Document& document, QWidget* parent) : QWidget(parent), document_(document) {
  auto* column = new QVBoxLayout(this);
  auto* buttons = new QHBoxLayout;
  const std::pair<QString, std::function<void()>> actions[] = {
      {tr("Apply"), [this] { apply(); }},
      {tr("Cancel"), [this] { document_.cancel_analysis(); }},
      {tr("Reset"), [this] { reset(); }},
      {tr("Load…"),
       [this] {
         const QString f = QFileDialog::getOpenFileName(this, tr("Load a config"), {}, tr("TOML (*.toml)"));
         if (!f.isEmpty()) load(f);
       }},
      {tr("Save…"),
       [this] {
         const QString f =
             QFileDialog::getSaveFileName(this, tr("Save the config"), "pipescan.toml", tr("TOML (*.toml)"));
         if (!f.isEmpty()) save(f);
       }},
  };
  for (const auto& [text, action] : actions) {
    auto* b = new QPushButton(text, this);
    connect(b, &QPushButton::clicked, this, action);
    buttons->addWidget(b);
  }
  column->addLayout(buttons);
  status_ = new QLabel(this);
  status_->setWordWrap(true);
  comparison_ = new QLabel(this);
  column->addWidget(status_);
  column->addWidget(comparison_);
  auto* scroll = new QScrollArea(this);
  scroll->setWidgetResizable(true);
  column->addWidget(scroll, 1);
  working_ = document_.options();
  form_ = new OptionForm(scroll);
  form_->add_table("ranges", working_.ranges);
  form_->add_table("track", working_.tracker, kSkippedTables);
  form_->add_table("inspect.centre_smoothing", working_.centre_smoothing);
  form_->add_table("inspect.sections", working_.sections);
  form_->add_table("inspect.section_fit", working_.fit);
  form_->add_table("inspect.base_diameter", working_.base);
  form_->add_table("inspect.defects", working_.defects);
  scroll->setWidget(form_);
  connect(&document_, &Document::opened, this, &TuningPanel::reset);
  connect(&document_, &Document::analysisChanged, this, &TuningPanel::show_comparison);
  connect(&document_, &Document::progressChanged, this, [this](const QString& what, double f) {
    if (document_.analysing()) status_->setText(tr("%1 %2 %").arg(what).arg(f * 100.0, 0, 'f', 0));
  });
}

void TuningPanel::reset() {
  working_ = document_.options();
  form_->load();
  status_->clear();
}

QStringList TuningPanel::check() {
  QStringList problems;
  for (const auto& key : form_->store())
    problems << QString::fromStdString(key) + tr(": not a list of numbers");
  add_problems(problems, working_.ranges);
  add_problems(problems, working_.tracker);
  add_problems(problems, working_.centre_smoothing);
  add_problems(problems, working_.sections);
  add_problems(problems, working_.fit);
  add_problems(problems, working_.base);
  add_problems(problems, working_.defects);
  if (problems.isEmpty()) {
    if (auto r = pipeline::resolve(working_, working_.timeline.telemetry.has_value()); !r)
      problems << QString::fromStdString(io::to_string(r.error()));
  }
  return problems;
}

bool TuningPanel::apply() {
  const QStringList problems = check();
  if (!problems.isEmpty()) {
    status_->setText(tr("Not applied: ") + problems.join("; "));
    return false;
  }
  status_->setText(tr("Analysing…"));
  applied_ = true;
  document_.reanalyse(working_);
  return true;
}

void TuningPanel::show_comparison() {
  const auto* after = document_.result();
  const auto* before = document_.previous_result();
  if (document_.analysing() || !after) return;
  if (applied_) {
    applied_ = false;
    const QString error = document_.analysis_error();
    status_->setText(error.isEmpty() ? tr("Analysed with these options.")
                                     : tr("Not analysed (the result shown is the earlier one): ") + error);
    if (!error.isEmpty()) return;
  }
  const QStringList names = {tr("pings with a range"), tr("reliable sections"), tr("defects"),
                             tr("worst area loss %"), tr("worst ovality %")};
  const QStringList a = totals(*after), b = before ? totals(*before) : QStringList();
  QString html = "<table><tr><th></th><th>" + tr("before") + "</th><th>" + tr("after") + "</th></tr>";
  for (int i = 0; i < names.size(); ++i)
    html +=
        "<tr><td>" + names[i] + "</td><td>" + (b.isEmpty() ? "-" : b[i]) + "</td><td>" + a[i] + "</td></tr>";
  comparison_->setText(html + "</table>");
}

bool TuningPanel::save(const QString& file) {
  if (const QStringList problems = check(); !problems.isEmpty()) {
    status_->setText(tr("Not saved: ") + problems.join("; "));
    return false;
  }
  const auto ok = io::write_file(file.toStdString(), pipeline::options_toml(working_));
  status_->setText(ok ? tr("Saved %1").arg(file) : QString::fromStdString(io::to_string(ok.error())));
  return ok.has_value();
}

bool TuningPanel::load(const QString& file) {
  const auto config = io::ConfigFile::load(file.toStdString());
  if (!config) {
    status_->setText(QString::fromStdString(io::to_string(config.error())));
    return false;
  }
  pipeline::InspectionOptions read = working_;
  auto problems = io::read_pipeline_options(*config, read.ranges, read.tracker, read.timeline.nav);
  const auto inspect = io::read_inspect_options(
      *config, {read.centre_smoothing, read.sections, read.fit, read.base, read.defects},
      2.0 * read.radius_m);
  problems.insert(problems.end(), inspect.begin(), inspect.end());
  if (!problems.empty()) {
    QStringList list;
    for (const auto& p : problems) list << QString::fromStdString(p);
    status_->setText(tr("Not loaded: ") + list.join("; "));
    return false;
  }
  working_ = read;
  form_->load();
  status_->setText(tr("Loaded %1; Apply to analyse with it").arg(file));
  return true;
}

}  // namespace pipescan::view
