#include "open_dialog.h"

#include <CLI/CLI.hpp>
#include <QCheckBox>
#include <QComboBox>
#include <QDialogButtonBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QHBoxLayout>
#include <QLineEdit>
#include <QPushButton>
#include <iostream>
#include <sstream>

#include "inspection_cli.h"

namespace pipescan::view {

OpenDialog::OpenDialog(QWidget* parent) : QDialog(parent) {
  setWindowTitle(tr("Open with options"));
  auto* form = new QFormLayout(this);
  path_ = new QLineEdit(this);
  auto* browse = new QPushButton(tr("…"), this);
  connect(browse, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("A Ping360 log (or cancel for a folder)"));
    path_->setText(p.isEmpty() ? QFileDialog::getExistingDirectory(this, tr("A session folder")) : p);
  });
  auto* row = new QHBoxLayout;
  row->addWidget(path_, 1);
  row->addWidget(browse);
  form->addRow(tr("Log or session folder"), row);
  const std::tuple<const char*, QString, QString, bool> fields[] = {
      {"--radius", tr("Pipe radius (m)"), tr("the session's, else 0.23"), false},
      {"--ping360-zero", tr("Ping360 zero (clock hour)"), tr("12 = up"), false},
      {"--ping360-offset", tr("Ping360 position X,Y,Z (m)"), "0,0,0", false},
      {"--ping1d-offset", tr("Ping1D position X,Y,Z (m)"), "", false},
      {"--telemetry", tr("Telemetry (.tlog)"), tr("the session's"), true},
      {"--ping1d", tr("Ping1D log"), tr("the session's"), true},
      {"--telemetry-offset", tr("Telemetry offset (s)"), tr("automatic"), false},
      {"--speed", tr("constant_speed: speed (m/s)"), "0.25", false},
      {"--length", tr("known_length: length (m)"), "", false},
      {"--entry", tr("known_length: entry (s)"), "", false},
      {"--exit", tr("known_length: exit (s)"), "", false},
      {"--station-table", tr("odometer / truth: table"), "", true},
      {"--config", tr("Config (.toml)"), "", true},
  };
  ccw_ = new QCheckBox(tr("Ping360 angles grow counter-clockwise"), this);
  station_ = new QComboBox(this);
  station_->addItems({"constant_speed", "known_length", "odometer", "truth"});
  for (const auto& [name, label, hint, file] : fields) {
    QLineEdit* edit = field(name, hint);
    if (QString(name) == "--ping360-offset") form->addRow(QString(), ccw_);
    if (QString(name) == "--speed") form->addRow(tr("Stations"), station_);
    auto* r = new QHBoxLayout;
    r->addWidget(edit, 1);
    if (file) {
      auto* b = new QPushButton(tr("…"), this);
      connect(b, &QPushButton::clicked, this, [this, edit] {
        const QString p = QFileDialog::getOpenFileName(this);
        if (!p.isEmpty()) edit->setText(p);
      });
      r->addWidget(b);
    }
    form->addRow(label, r);
  }
  auto* buttons = new QDialogButtonBox(QDialogButtonBox::Open | QDialogButtonBox::Cancel, this);
  connect(buttons, &QDialogButtonBox::accepted, this, &QDialog::accept);
  connect(buttons, &QDialogButtonBox::rejected, this, &QDialog::reject);
  form->addRow(buttons);
}

QLineEdit* OpenDialog::field(const QString& name, const QString& hint) {
  auto* edit = new QLineEdit(this);
  edit->setPlaceholderText(hint);
  edit->setObjectName(name);
  fields_[name] = edit;
  return edit;
}

QString OpenDialog::path() const { return path_->text(); }

void OpenDialog::set_field(const QString& name, const QString& value) {
  if (name == "path") path_->setText(value);
  if (name == "--station") station_->setCurrentText(value);
  if (name == "--ping360-ccw") ccw_->setChecked(value == "true");
  if (auto* f = fields_.value(name)) f->setText(value);
}

QStringList OpenDialog::arguments() const {
  QStringList args;
  for (auto it = fields_.begin(); it != fields_.end(); ++it)
    if (!it.value()->text().trimmed().isEmpty()) args << it.key() << it.value()->text().trimmed();
  if (ccw_->isChecked()) args << "--ping360-ccw";
  args << "--station" << station_->currentText();
  return args;
}

std::optional<pipeline::InspectionOptions> OpenDialog::options() {
  CLI::App cli("view");
  app::InspectionArgs args;
  app::add_inspection_options(cli, args);
  std::vector<std::string> words;
  for (const QString& a : arguments()) words.push_back(a.toStdString());
  std::reverse(words.begin(), words.end());  // CLI11 takes a vector in reverse order
  try {
    cli.parse(words);
  } catch (const CLI::ParseError& e) {
    error_ = QString::fromStdString(e.what());
    return std::nullopt;
  }
  std::ostringstream messages;
  auto* old = std::cerr.rdbuf(messages.rdbuf());
  auto options = app::inspection_options(args, "view");
  std::cerr.rdbuf(old);
  if (!options) error_ = QString::fromStdString(messages.str()).trimmed();
  return options;
}

}  // namespace pipescan::view
