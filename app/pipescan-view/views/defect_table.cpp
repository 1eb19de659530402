#include "defect_table.h"

#include <QHeaderView>

namespace pipescan::view {

DefectTable::DefectTable(Document& document, QWidget* parent) : QTableWidget(parent), document_(document) {
  setColumnCount(7);
  setHorizontalHeaderLabels(
      {tr("Kind"), tr("Code"), tr("From (m)"), tr("To (m)"), tr("Worst"), tr("Clock"), tr("Severity")});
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
  for (int i = 0; i < rowCount(); ++i) {
    const core::Defect& d = r->defects[static_cast<std::size_t>(i)];
    const QStringList cells = {
        QString::fromStdString(std::string(core::to_string(d.kind))),
        QString::fromStdString(std::string(core::pacp_code(d.kind))),
        QString::number(d.start_m, 'f', 2),
        QString::number(d.end_m, 'f', 2),
        QString("%1 %2")
            .arg(d.max_value, 0, 'f', 1)
            .arg(QString::fromStdString(std::string(core::value_name(d.kind)))),
        QString("%1 o'clock").arg(d.clock),
        QString::number(d.severity),
    };
    for (int c = 0; c < cells.size(); ++c) setItem(i, c, new QTableWidgetItem(cells[c]));
  }
}

void DefectTable::go_to(int row) {
  const auto* r = document_.result();
  if (!r || row < 0 || row >= static_cast<int>(r->defects.size())) return;
  if (const auto t = document_.time_at_station(r->defects[static_cast<std::size_t>(row)].max_station_m))
    document_.set_cursor(*t);
}

}  // namespace pipescan::view
