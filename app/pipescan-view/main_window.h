#pragma once
// The window: the fan in the middle, the other views in docks around it, all on the document's one
// cursor; the timeline bar under them; File (open, recent, export), View and Playback menus; the
// keys work wherever the focus is. It wires views to the document and holds no method code.
#include <QMainWindow>
#include <QMap>
#include <QStringList>

#include "document.h"
#include "playback.h"

class QListWidget;
class QLabel;

namespace pipescan::view {

class LabelPanel;
class TuningPanel;

class MainWindow : public QMainWindow {
  Q_OBJECT
 public:
  MainWindow(Document& document, const pipeline::InspectionOptions& base, QWidget* parent = nullptr);
  Playback& playback() { return playback_; }
  // The view names --view and export take: fan, waterfall, ascan, track, section, along, defects, 3d.
  static QStringList view_names();
  QWidget* view(const QString& name) const { return views_.value(name); }
  // One view (or the whole window, name "window") drawn at a size.
  QImage render(const QString& name, QSize size);
  bool open_path(const QString& path);
  // Options for what is opened next (File > Open with options sets them).
  void set_base_options(const pipeline::InspectionOptions& base) { base_ = base; }
  // Turns the window into labeling mode (the label panel replaces the fan in the middle).
  LabelPanel& enter_labeling();
  QString status_text() const;
  // The status bar's count of notes and problems ("" when there are none).
  QString problems_text() const;
  TuningPanel& tuning() { return *tuning_; }
  // The exports without their dialogs: the selection's pings.csv and sections.csv into a folder (the
  // loop range, else everything), and one view as a PNG. False with the error in the problems list.
  bool export_csv_to(const QString& folder);
  bool export_png_to(const QString& name, QSize size, const QString& file);
  // Two labelers' files for the open log compared (kappa, range differences), as text; the error
  // text when one cannot be read.
  QString compare_labels(const QString& a, const QString& b);
  // The first layout at a window size: the docks' shares of it.
  void arrange(QSize size);

 protected:
  void dragEnterEvent(QDragEnterEvent* event) override;
  void dropEvent(QDropEvent* event) override;
  void showEvent(QShowEvent* event) override;  // shows an open error from before the window was

 private:
  void build_views();
  void build_menus();
  void build_keys();
  void add_recent(const QString& path);
  void export_png();
  void export_csv();
  Document& document_;
  pipeline::InspectionOptions base_;
  Playback playback_;
  QMap<QString, QWidget*> views_;
  QListWidget* problems_ = nullptr;
  QLabel* hover_ = nullptr;
  QLabel* problem_count_ = nullptr;  // in the status bar: nothing reads "Ready" over a damaged log
  QString open_error_;               // an open that failed before the window was shown
  QMenu* recent_ = nullptr;
  LabelPanel* label_panel_ = nullptr;
  TuningPanel* tuning_ = nullptr;
};

}  // namespace pipescan::view
