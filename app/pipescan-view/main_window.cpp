#include "main_window.h"

#include <QApplication>
#include <QDockWidget>
#include <QDragEnterEvent>
#include <QFileDialog>
#include <QInputDialog>
#include <QLabel>
#include <QListWidget>
#include <QMenuBar>
#include <QMessageBox>
#include <QMimeData>
#include <QProgressBar>
#include <QSettings>
#include <QShortcut>
#include <QStatusBar>
#include <QVBoxLayout>

#include "label_panel.h"
#include "open_dialog.h"
#include "pipescan/pipeline/review/label_comparison.h"
#include "pipescan/reports/inspection_files.h"
#include "pipescan/viz/png_file.h"
#include "timeline_bar.h"
#include "tuning_panel.h"
#include "views/along_pipe_view.h"
#include "views/ascan_view.h"
#include "views/cloud_view.h"
#include "views/defect_table.h"
#include "views/fan_view.h"
#include "views/section_view.h"
#include "views/track_view.h"
#include "views/waterfall_view.h"

namespace pipescan::view {
namespace {

constexpr int kMaxRecent = 10;
constexpr double kBigStep_s = 10.0, kSmallStep_s = 1.0;
constexpr int kProgressSteps = 1000;
// The first layout: side docks' share of the width, top and bottom docks' of the height.
constexpr double kSideShare = 0.3, kTopShare = 0.18, kBottomShare = 0.24;
// The left docks (defects, 3D) against the right: wide enough for a defect's kind, worst and grade.
constexpr double kDefectsShare = 0.9;

}  // namespace

MainWindow::MainWindow(Document& document, const pipeline::InspectionOptions& base, QWidget* parent)
    : QMainWindow(parent), document_(document), base_(base), playback_(document) {
  setWindowTitle("pipescan-view");
  setAcceptDrops(true);
  build_views();
  build_menus();
  build_keys();
  connect(&document_, &Document::opened, this,
          [this] { setWindowTitle("pipescan-view — " + QString::fromStdString(document_.path().string())); });
}

QStringList MainWindow::view_names() {
  return {"fan", "waterfall", "ascan", "track", "section", "along", "defects", "3d", "tuning"};
}

void MainWindow::build_views() {
  auto* fan = new FanView(document_, this);
  fan->setFocusPolicy(Qt::ClickFocus);  // a click on a view takes the focus from a text field
  views_["fan"] = fan;
  auto* centre = new QWidget(this);
  auto* column = new QVBoxLayout(centre);
  column->setContentsMargins(0, 0, 0, 0);
  column->addWidget(fan, 1);
  column->addWidget(new TimelineBar(document_, playback_, centre));
  setCentralWidget(centre);
  views_["waterfall"] = new WaterfallView(document_, this);
  views_["ascan"] = new AscanView(document_, this);
  views_["track"] = new TrackView(document_, this);
  views_["section"] = new SectionView(document_, this);
  views_["along"] = new AlongPipeView(document_, this);
  views_["defects"] = new DefectTable(document_, this);
  views_["3d"] = new CloudView(document_, this);
  problems_ = new QListWidget(this);
  const std::pair<const char*, Qt::DockWidgetArea> docks[] = {
      {"waterfall", Qt::TopDockWidgetArea}, {"ascan", Qt::RightDockWidgetArea},
      {"section", Qt::RightDockWidgetArea}, {"track", Qt::BottomDockWidgetArea},
      {"along", Qt::BottomDockWidgetArea},  {"defects", Qt::LeftDockWidgetArea},
      {"3d", Qt::LeftDockWidgetArea},
  };
  for (const auto& [name, area] : docks) {
    auto* dock = new QDockWidget(name, this);
    dock->setObjectName(name);
    dock->setWidget(views_[name]);
    views_[name]->setFocusPolicy(Qt::ClickFocus);  // a click on a view takes the focus from a text field
    addDockWidget(area, dock);
  }
  auto* dock = new QDockWidget(tr("notes and problems"), this);
  dock->setObjectName("problems");
  dock->setWidget(problems_);
  addDockWidget(Qt::LeftDockWidgetArea, dock);
  tabifyDockWidget(findChild<QDockWidget*>("3d"), dock);
  findChild<QDockWidget*>("3d")->raise();
  tuning_ = new TuningPanel(document_, this);
  views_["tuning"] = tuning_;
  auto* tuning = new QDockWidget(tr("tuning"), this);
  tuning->setObjectName("tuning");
  tuning->setWidget(tuning_);
  addDockWidget(Qt::RightDockWidgetArea, tuning);
  tabifyDockWidget(findChild<QDockWidget*>("section"), tuning);
  findChild<QDockWidget*>("section")->raise();
  hover_ = new QLabel(this);
  statusBar()->addWidget(hover_, 1);
  auto* progress = new QProgressBar(this);
  progress->setRange(0, kProgressSteps);
  progress->setMaximumWidth(220);
  problem_count_ = new QLabel(this);
  problem_count_->setStyleSheet("color: #b00");
  statusBar()->addPermanentWidget(problem_count_);
  statusBar()->addPermanentWidget(progress);
  connect(&document_, &Document::progressChanged, this, [progress](const QString& what, double f) {
    progress->setFormat(what + " %p%");
    progress->setValue(static_cast<int>(f * kProgressSteps));
  });
  connect(&document_, &Document::analysisChanged, this, [this, progress] {
    if (document_.analysing()) return;
    progress->setFormat(document_.result() ? tr("Ready") : tr("No analysis"));
    progress->setValue(kProgressSteps);
  });
  problems_->setWordWrap(true);
  connect(&document_, &Document::problemsChanged, this, [this] {
    problems_->clear();
    problems_->addItems(document_.problems());
    const auto n = document_.problems().size();
    problem_count_->setText(n == 0 ? QString() : tr("%n note(s) and problem(s): see their tab", "", n));
  });
  for (auto* v : views_) {
    if (auto* p = qobject_cast<PlotView*>(v)) connect(p, &PlotView::hovered, hover_, &QLabel::setText);
    if (auto* f = qobject_cast<FanView*>(v)) connect(f, &FanView::hovered, hover_, &QLabel::setText);
  }
}

void MainWindow::build_menus() {
  QMenu* file = menuBar()->addMenu(tr("&File"));
  file->addAction(tr("&Open log…"), QKeySequence::Open, this, [this] {
    const QString p = QFileDialog::getOpenFileName(this, tr("Open a Ping360 log"), {},
                                                   tr("Ping Viewer logs (*.bin);;All files (*)"));
    if (!p.isEmpty()) open_path(p);
  });
  file->addAction(tr("Open session &folder…"), this, [this] {
    const QString p = QFileDialog::getExistingDirectory(this, tr("Open a session folder"));
    if (!p.isEmpty()) open_path(p);
  });
  file->addAction(tr("Open &with options…"), this, [this] {
    OpenDialog dialog(this);
    while (dialog.exec() == QDialog::Accepted) {
      if (const auto options = dialog.options()) {
        base_ = *options;
        open_path(dialog.path());
        return;
      }
      QMessageBox::warning(this, tr("Invalid options"), dialog.error());
    }
  });
  recent_ = file->addMenu(tr("Open &recent"));
  add_recent({});
  file->addSeparator();
  file->addAction(tr("Export view as &PNG…"), this, &MainWindow::export_png);
  file->addAction(tr("Export &CSV…"), this, &MainWindow::export_csv);
  file->addAction(tr("Compare &labels…"), this, [this] {
    const QStringList files =
        QFileDialog::getOpenFileNames(this, tr("Two labels files"), {}, tr("CSV (*.csv)"));
    if (files.size() != 2) return;
    QMessageBox box(QMessageBox::Information, tr("Agreement between labelers"),
                    compare_labels(files[0], files[1]), QMessageBox::Ok, this);
    box.setStyleSheet("QLabel { font-family: monospace; }");
    box.exec();
  });
  file->addSeparator();
  file->addAction(tr("&Quit"), QKeySequence::Quit, qApp, &QApplication::quit);
  QMenu* viewMenu = menuBar()->addMenu(tr("&View"));
  for (auto* dock : findChildren<QDockWidget*>()) viewMenu->addAction(dock->toggleViewAction());
  QMenu* play = menuBar()->addMenu(tr("&Playback"));
  play->addAction(tr("Play / pause (Space)"), &playback_, &Playback::toggle);
  play->addAction(tr("Faster (+: 0.25, 0.5, 1, 2 … 16×)"), &playback_, &Playback::faster);
  play->addAction(tr("Slower (−)"), &playback_, &Playback::slower);
  play->addAction(tr("Loop from here to…"), this, [this] {
    bool ok = false;
    const double to = QInputDialog::getDouble(this, tr("Loop"), tr("Loop until (s)"), document_.end_s(),
                                              document_.start_s(), document_.end_s(), 2, &ok);
    if (ok) playback_.set_loop(document_.cursor_s(), to);
  });
  play->addAction(tr("No loop"), &playback_, &Playback::clear_loop);
}

void MainWindow::build_keys() {
  const std::pair<QKeySequence, std::function<void()>> keys[] = {
      {Qt::Key_Space, [this] { playback_.toggle(); }},
      {Qt::Key_Left, [this] { document_.set_cursor(document_.cursor_s() - kBigStep_s); }},
      {Qt::Key_Right, [this] { document_.set_cursor(document_.cursor_s() + kBigStep_s); }},
      {Qt::SHIFT | Qt::Key_Left, [this] { document_.step_pings(-1); }},
      {Qt::SHIFT | Qt::Key_Right, [this] { document_.step_pings(+1); }},
      {Qt::CTRL | Qt::Key_Left, [this] { document_.set_cursor(document_.cursor_s() - kSmallStep_s); }},
      {Qt::CTRL | Qt::Key_Right, [this] { document_.set_cursor(document_.cursor_s() + kSmallStep_s); }},
      {Qt::Key_Home, [this] { document_.set_cursor(document_.start_s()); }},
      {Qt::Key_End, [this] { document_.set_cursor(document_.end_s()); }},
      {Qt::Key_Plus, [this] { playback_.faster(); }},
      {Qt::Key_Equal, [this] { playback_.faster(); }},
      {Qt::Key_Minus, [this] { playback_.slower(); }},
  };
  for (const auto& [key, action] : keys) {
    auto* s = new QShortcut(key, this);
    s->setContext(Qt::ApplicationShortcut);
    connect(s, &QShortcut::activated, this, action);
  }
}

bool MainWindow::open_path(const QString& path) {
  QString error;
  if (!document_.open(path.toStdString(), base_, &error)) {
    document_.add_problem(error);
    open_error_ = error;
    if (isVisible()) showEvent(nullptr);  // else when the window is shown
    return false;
  }
  add_recent(path);
  return true;
}

void MainWindow::add_recent(const QString& path) {
  QSettings settings("pipescan", "pipescan-view");
  QStringList list = settings.value("recent").toStringList();
  if (!path.isEmpty()) {
    list.removeAll(path);
    list.prepend(path);
    while (list.size() > kMaxRecent) list.removeLast();
    settings.setValue("recent", list);
  }
  recent_->clear();
  for (const QString& p : list) recent_->addAction(p, this, [this, p] { open_path(p); });
}

void MainWindow::dragEnterEvent(QDragEnterEvent* event) {
  if (event->mimeData()->hasUrls()) event->acceptProposedAction();
}

void MainWindow::dropEvent(QDropEvent* event) {
  const auto urls = event->mimeData()->urls();
  if (!urls.isEmpty()) open_path(urls.front().toLocalFile());
}

void MainWindow::arrange(QSize size) {
  resize(size);
  const auto dock = [this](const char* name) { return findChild<QDockWidget*>(name); };
  resizeDocks({dock("ascan"), dock("defects")},
              {static_cast<int>(size.width() * kSideShare),
               static_cast<int>(size.width() * kSideShare * kDefectsShare)},
              Qt::Horizontal);
  resizeDocks({dock("waterfall"), dock("track")},
              {static_cast<int>(size.height() * kTopShare), static_cast<int>(size.height() * kBottomShare)},
              Qt::Vertical);
  QApplication::processEvents();
}

QImage MainWindow::render(const QString& name, QSize size) {
  if (name == "window") {
    arrange(size);
    return grab().toImage();
  }
  QWidget* w = view(name);
  if (auto* p = qobject_cast<PlotView*>(w)) return p->render_image(size);
  if (auto* f = qobject_cast<FanView*>(w)) return f->render_image(size);
  if (auto* c = qobject_cast<CloudView*>(w)) return c->render_image(size);
  if (!w) return {};
  const QSize old = w->size();
  w->resize(size);
  QImage image = w->grab().toImage();
  w->resize(old);
  return image;
}

void MainWindow::export_png() {
  bool ok = false;
  const QString name =
      QInputDialog::getItem(this, tr("Export PNG"), tr("View"), view_names() << "window", 0, false, &ok);
  if (!ok) return;
  const QString size =
      QInputDialog::getText(this, tr("Export PNG"), tr("Size (WxH)"), QLineEdit::Normal, "1600x1000", &ok);
  const QStringList wh = size.split('x');
  if (!ok || wh.size() != 2) return;
  const QString file = QFileDialog::getSaveFileName(this, tr("Save PNG"), name + ".png", tr("PNG (*.png)"));
  if (!file.isEmpty() && !export_png_to(name, QSize(wh[0].toInt(), wh[1].toInt()), file))
    QMessageBox::warning(this, tr("Export failed"), tr("See the problems list."));
}

bool MainWindow::export_png_to(const QString& name, QSize size, const QString& file) {
  const auto written = viz::write_png(render(name, size), file.toStdString());
  if (!written) document_.add_problem(QString::fromStdString(io::to_string(written.error())));
  return written.has_value();
}

bool MainWindow::export_csv_to(const QString& folder) {
  const auto* r = document_.result();
  if (!r) {
    document_.add_problem(tr("CSV export: no analysis yet"));
    return false;
  }
  reports::TimeWindow window;
  if (const auto& loop = playback_.loop()) window = {loop->first, loop->second};
  const std::filesystem::path out = folder.toStdString();
  auto ok = reports::write_pings_csv(out / "pings.csv", *r, window);
  if (ok) ok = reports::write_sections_csv(out / "sections.csv", *r, window);
  if (!ok) document_.add_problem(QString::fromStdString(io::to_string(ok.error())));
  return ok.has_value();
}

void MainWindow::export_csv() {
  const QString dir = QFileDialog::getExistingDirectory(this, tr("Export pings.csv and sections.csv into"));
  if (!dir.isEmpty() && !export_csv_to(dir))
    QMessageBox::warning(this, tr("Export failed"), tr("See the problems list."));
}

QString MainWindow::compare_labels(const QString& a, const QString& b) {
  const std::string log = document_.session().ping360 ? document_.session().ping360->filename().string() : "";
  const auto c = pipeline::compare_labels(a.toStdString(), b.toStdString(), log);
  return QString::fromStdString(c ? pipeline::comparison_text(*c) : io::to_string(c.error()));
}

LabelPanel& MainWindow::enter_labeling() {
  if (!label_panel_) {
    label_panel_ = new LabelPanel(document_, this);
    views_["label"] = label_panel_;
    auto* old = takeCentralWidget();
    old->deleteLater();
    views_.remove("fan");
    setCentralWidget(label_panel_);
  }
  return *label_panel_;
}

QString MainWindow::status_text() const { return hover_->text(); }

QString MainWindow::problems_text() const { return problem_count_->text(); }

void MainWindow::showEvent(QShowEvent* event) {
  if (event) QMainWindow::showEvent(event);
  if (open_error_.isEmpty()) return;
  // Not modal-blocking (open(), not exec()): the window stays usable behind it, and tests go on.
  auto* box = new QMessageBox(QMessageBox::Warning, tr("Cannot open"), open_error_, QMessageBox::Ok, this);
  box->setAttribute(Qt::WA_DeleteOnClose);
  box->open();
  open_error_.clear();
}

}  // namespace pipescan::view
