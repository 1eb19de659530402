#include "defect_table.h"

#include <QHeaderView>

namespace pipescan::view {
namespace {

// What a reader calls it; the output files' name is the tooltip.
QString kind_label(core::DefectKind kind) {
  switch (kind) {
    case core::DefectKind::Constriction:
      return QObject::tr("ring constriction");
    case core::DefectKind::Elliptical:
      return QObject::tr("oval");
    case core::DefectKind::InwardBulge:
      return QObject::tr("dent");
    case core::DefectKind::InsideNotMeasured:
      return QObject::tr("not measured");
    case core::DefectKind::Deposit:
      return QObject::tr("settled deposit");
  }
  return {};
}

// A ring takes the whole circumference: no clock. An oval's two minor-axis ends; a dent's centre.
QString clock_label(const core::Defect& d) {
  if (d.kind == core::DefectKind::Constriction || d.kind == core::DefectKind::InsideNotMeasured)
    return QObject::tr("all round");
  if (d.kind == core::DefectKind::Elliptical && d.clock_opposite > 0)
    return QObject::tr("%1 and %2 o'clock").arg(d.clock).arg(d.clock_opposite);
  return QObject::tr("%1 o'clock").arg(d.clock);
}

}  // namespace

// The columns, what a reader looks for first leftmost: in a narrow dock kind, worst value and grade
// stay on screen; the code and the stations' sds are in tooltips too.
enum Column { kKind, kWorst, kSeverity, kClock, kFrom, kTo, kCode, kColumns };

DefectTable::DefectTable(Document& document, QWidget* parent) : QTableWidget(parent), document_(document) {
  setColumnCount(kColumns);
  setHorizontalHeaderLabels(
      {tr("Kind"), tr("Worst"), tr("Severity"), tr("Clock"), tr("From (m)"), tr("To (m)"), tr("Code")});
  horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  horizontalHeader()->setStretchLastSection(true);
  setSelectionBehavior(QAbstractItemView::SelectRows);
  setEditTriggers(QAbstractItemView::NoEditTriggers);
  connect(&document_, &Document::analysisChanged, this, &DefectTable::refill);
  connect(this, &QTableWidget::cellClicked, this, [this](int row, int) { go_to(row); });
}

void DefectTable::refill() {
  const auto* r = document_.result();
  setRowCount(r ? static_cast<int>(r->defects.size()) : 0);
  if (!r) return;
  // Stations from a constant speed are an assumption: the headers say so, the tooltip says why.
  const QString unit = r->stations_assumed ? tr("m, assumed") : tr("m");
  setHorizontalHeaderItem(kFrom, new QTableWidgetItem(tr("From (%1)").arg(unit)));
  setHorizontalHeaderItem(kTo, new QTableWidgetItem(tr("To (%1)").arg(unit)));
  for (const int c : {kFrom, kTo})
    horizontalHeaderItem(c)->setToolTip(QString::fromStdString("stations: " + r->station_source));
  for (int i = 0; i < rowCount(); ++i) {
    const core::Defect& d = r->defects[static_cast<std::size_t>(i)];
    QStringList cells(kColumns);
    cells[kKind] = kind_label(d.kind);
    cells[kWorst] = QString("%1 ± %2 %").arg(d.max_value, 0, 'f', 1).arg(d.max_value_sd, 0, 'f', 1);
    cells[kSeverity] = d.possible ? tr("possible") : QString::number(d.severity);
    cells[kClock] = clock_label(d);
    cells[kFrom] = QString::number(d.start_m, 'f', 2);
    cells[kTo] = QString::number(d.end_m, 'f', 2);
    cells[kCode] = QString::fromStdString(std::string(core::pacp_code(d.kind)));
    for (int c = 0; c < kColumns; ++c) setItem(i, c, new QTableWidgetItem(cells[c]));
    item(i, kKind)->setToolTip(QString::fromStdString(std::string(core::to_string(d.kind))));
    item(i, kFrom)->setToolTip(tr("± %1 m (1 sd)").arg(d.start_sd_m, 0, 'f', 2));
    item(i, kTo)->setToolTip(tr("± %1 m (1 sd)").arg(d.end_sd_m, 0, 'f', 2));
    QString worst = tr("%1; ± one standard uncertainty; %2 sd over the threshold")
                        .arg(QString::fromStdString(std::string(core::value_name(d.kind))))
                        .arg(d.margin_sigmas, 0, 'f', 1);
    if (d.kind == core::DefectKind::Deposit)
      worst += tr("; height %1 ± %2 % of D (%3 m), volume %4 ± %5 m³")
                   .arg(d.height_pct, 0, 'f', 1)
                   .arg(d.height_sd_pct, 0, 'f', 1)
                   .arg(d.height_m, 0, 'f', 3)
                   .arg(d.volume_m3, 0, 'f', 3)
                   .arg(d.volume_sd_m3, 0, 'f', 3);
    item(i, kWorst)->setToolTip(worst);
    if (d.possible)
      item(i, kSeverity)
          ->setToolTip(tr("within its uncertainty of the threshold: listed, not graded (docs/inspection.md, "
                          "Uncertainty)"));
  }
}

void DefectTable::go_to(int row) {
  const auto* r = document_.result();
  if (!r || row < 0 || row >= static_cast<int>(r->defects.size())) return;
  if (const auto t = document_.time_at_station(r->defects[static_cast<std::size_t>(row)].max_station_m))
    document_.set_cursor(*t);
}

}  // namespace pipescan::view
