#pragma once
// Labeling mode: walks the log's profiles in the chosen order with the detector's suggestion shown
// and pre-selected. Click or drag on the A-scan (or click on the fan) labels the range, Enter accepts the
// suggestion, N = no wall, U = unsure, Backspace = back, Ctrl+Z / Ctrl+Shift+Z undo and redo; the fan shows
// the turn around the profile. Every label is on disk at once (pipeline/review/label_session.h).
#include <QElapsedTimer>
#include <QLabel>
#include <QWidget>
#include <memory>
#include <optional>

#include "document.h"
#include "pipescan/pipeline/review/label_session.h"
#include "views/ascan_view.h"
#include "views/fan_view.h"

namespace pipescan::view {

class LabelPanel : public QWidget {
  Q_OBJECT
 public:
  LabelPanel(Document& document, QWidget* parent = nullptr);
  // Starts labeling into labels_file once the document is indexed and analysed; false with *error.
  bool start(const std::filesystem::path& labels_file, const pipeline::LabelSessionOptions& options,
             QString* error);
  const pipeline::LabelSession* session() const { return session_ ? &*session_ : nullptr; }
  AscanView& ascan() { return *ascan_; }

  // The actions the keys and the mouse take (public for scripted use).
  void label_range(double range_m);
  void accept();
  void no_wall();
  void unsure();
  void back();
  void undo();
  void redo();

 signals:
  void labelChanged();
  void failed(const QString& message);

 private:
  void show_current();
  void check(const io::Result<void>& ok);
  double now_s() const;
  Document& document_;
  std::optional<pipeline::LabelSession> session_;
  AscanView* ascan_;
  FanView* fan_;
  QLabel* status_;
  QElapsedTimer clock_;
};

}  // namespace pipescan::view
