#pragma once
// The inspection's defects as a table (kind and PACP code, stations, peak value, clock, severity);
// selecting a row moves the cursor to the defect's worst section.
#include <QTableWidget>

#include "../document.h"

namespace pipescan::view {

class DefectTable : public QTableWidget {
  Q_OBJECT
 public:
  explicit DefectTable(Document& document, QWidget* parent = nullptr);
  // Moves the cursor to the defect in this row.
  void go_to(int row);

 private:
  void refill();
  Document& document_;
};

}  // namespace pipescan::view
