#pragma once
// The tuning dock: the range-extraction, tracking and inspection options as a form generated from
// their field lists (tooltips from their header comments), checked by each stage's validate()
// before anything runs; Apply re-analyses in the document's worker (progress, Cancel; the views keep
// the old result until the new one is in), with the before/after totals side by side. Load and Save
// read and write the TOML config the CLI's --config takes.
#include <QLabel>
#include <QWidget>

#include "document.h"
#include "option_form.h"

namespace pipescan::view {

class TuningPanel : public QWidget {
  Q_OBJECT
 public:
  explicit TuningPanel(Document& document, QWidget* parent = nullptr);
  OptionForm& form() { return *form_; }
  // The form's values, checked: every stage's rules broken (empty = valid).
  QStringList check();
  // Checks and re-analyses; false (and the problems shown) when the values are not valid.
  bool apply();
  bool save(const QString& file);
  bool load(const QString& file);
  QString status() const { return status_->text(); }

 private:
  void reset();
  void show_comparison();
  Document& document_;
  pipeline::InspectionOptions working_;
  OptionForm* form_ = nullptr;
  QLabel* status_;
  QLabel* comparison_;
  bool applied_ = false;  // an Apply whose analysis has not reported yet
};

}  // namespace pipescan::view
