#pragma once
// File > Open with options: the path and the inspection options `report` takes (pipe radius,
// mounting, telemetry, Ping1D log, stations, config), checked by the same command-line declaration
// (app/common/inspection_cli.h) the CLI parses, so a value the CLI refuses is refused here with the
// CLI's message. A session's session.toml still fills what is left unset.
#include <QDialog>
#include <QString>
#include <optional>

#include "pipescan/pipeline/inspection_options.h"

class QLineEdit;
class QComboBox;
class QCheckBox;
class QLabel;

namespace pipescan::view {

class OpenDialog : public QDialog {
  Q_OBJECT
 public:
  explicit OpenDialog(QWidget* parent = nullptr);
  QString path() const;
  // The options of the fields, or nullopt with the reason in error().
  std::optional<pipeline::InspectionOptions> options();
  QString error() const { return error_; }
  // The fields as the command line they stand for ("--radius 0.3 --ping360-ccw ...").
  QStringList arguments() const;
  void set_field(const QString& name, const QString& value);  // scripted use and tests

 private:
  QLineEdit* field(const QString& name, const QString& hint);
  QLineEdit* path_;
  QComboBox* station_;
  QCheckBox* ccw_;
  QMap<QString, QLineEdit*> fields_;
  QString error_;
};

}  // namespace pipescan::view
