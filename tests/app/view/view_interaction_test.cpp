// The desktop app driven as a person would, on Qt's offscreen platform: open a session, play, step
// and seek with the keys Ping Viewer's users asked for, jump to a defect from the list, export; the
// picture after a seek equals the picture reached by playing; the views' pixels show the wall ring
// at its radius, the defect bands and a 3D view that is not blank. Damaged logs open with their
// problems listed.
#include <QApplication>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QHeaderView>
#include <QImage>
#include <QLineEdit>
#include <QMessageBox>
#include <QScreen>
#include <QSpinBox>
#include <QTest>
#include <cmath>
#include <fstream>

#include "main_window.h"
#include "open_dialog.h"
#include "pipescan/reports/report_figures.h"
#include "playback.h"
#include "timeline_bar.h"
#include "tuning_panel.h"
#include "view_fixture.h"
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

using test::kPublic;
using test::kSim;
using test::open_window;
using test::OpenWindow;

constexpr double kStep_s = 10.0;

TEST(ViewApp, OpensASessionWithEveryProfileIndexedAndAnalysed) {
  auto w = open_window(kSim / "dent_and_constriction");
  const Document& d = w->document;
  ASSERT_GT(d.index().size(), 500U);
  EXPECT_EQ(d.result()->pings.size(), d.index().size());
  EXPECT_EQ(d.result()->defects.size(), 3U);
  // The cursor starts at the end of the first turn: a full fan at once.
  EXPECT_GT(d.cursor_s(), d.start_s());
  const auto first = d.index().turn_start(*d.cursor_ping());
  EXPECT_EQ(first, 0U);
  // Every record matches its profile's time; every ping can be the cursor's.
  for (std::size_t i = 0; i < d.index().size(); i += 37)
    EXPECT_EQ(d.record(i)->t_s, d.index().entries()[i].t_s);
  for (std::size_t i = 0; i < d.index().size(); i += 53) {
    w->document.set_cursor_ping(i);
    EXPECT_EQ(d.cursor_ping(), i);
  }
}

TEST(ViewApp, KeysStepSeekAndPlayWhereverTheFocusIs) {
  auto w = open_window(kSim / "dent_and_constriction");
  Document& d = w->document;
  w->window.show();
  w->window.activateWindow();
  ASSERT_TRUE(QTest::qWaitForWindowActive(&w->window));
  {
    d.set_cursor(20.0);
    const auto ping = *d.cursor_ping();
    QTest::keyClick(&w->window, Qt::Key_Right, Qt::ShiftModifier);
    EXPECT_EQ(*d.cursor_ping(), ping + 1);
    QTest::keyClick(&w->window, Qt::Key_Left, Qt::ShiftModifier);
    QTest::keyClick(&w->window, Qt::Key_Left, Qt::ShiftModifier);
    EXPECT_EQ(*d.cursor_ping(), ping - 1);
    d.set_cursor(20.0);
    QTest::keyClick(&w->window, Qt::Key_Right);
    EXPECT_DOUBLE_EQ(d.cursor_s(), 20.0 + kStep_s);
    QTest::keyClick(&w->window, Qt::Key_Left, Qt::ControlModifier);
    EXPECT_DOUBLE_EQ(d.cursor_s(), 29.0);
    QTest::keyClick(&w->window, Qt::Key_End);
    EXPECT_DOUBLE_EQ(d.cursor_s(), d.end_s());
    QTest::keyClick(&w->window, Qt::Key_Home);
    EXPECT_DOUBLE_EQ(d.cursor_s(), d.start_s());
  }
  // The keys reach the window with the focus in a child (the defect table).
  w->window.view("defects")->setFocus();
  QTest::keyClick(w->window.view("defects"), Qt::Key_Space);
  EXPECT_TRUE(w->window.playback().playing());
  QTest::keyClick(w->window.view("defects"), Qt::Key_Space);
  EXPECT_FALSE(w->window.playback().playing());
  Playback& p = w->window.playback();
  // The speed ladder: 1x to 16x in four presses, back down the same way.
  for (int i = 0; i < 4; ++i) QTest::keyClick(&w->window, Qt::Key_Plus);
  EXPECT_DOUBLE_EQ(p.speed(), 16.0);
  QTest::keyClick(&w->window, Qt::Key_Minus);
  EXPECT_DOUBLE_EQ(p.speed(), 8.0);
  for (int i = 0; i < 9; ++i) QTest::keyClick(&w->window, Qt::Key_Minus);
  EXPECT_DOUBLE_EQ(p.speed(), Playback::kMinSpeed);
  p.set_speed(100);
  EXPECT_EQ(p.speed(), Playback::kMaxSpeed);
  p.set_speed(2.0);
  d.set_cursor(10.0);
  p.advance(1.5);
  EXPECT_NEAR(d.cursor_s(), 13.0, 1e-9);
  p.set_loop(12.0, 14.0);
  p.advance(1.5);
  EXPECT_NEAR(d.cursor_s(), 12.0, 1e-9);  // past the loop's end: back to its start
}

// After the go-to field or the speed box was used, the window's keys work again; a click on a view
// takes the focus back from a text field.
TEST(ViewApp, TextFieldsGiveTheKeysBackWhenDone) {
  auto w = open_window(kSim / "dent_and_constriction");
  w->window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&w->window));
  Document& d = w->document;
  auto* jump = w->window.findChild<TimelineBar*>()->findChild<QLineEdit*>();
  auto* speed = w->window.findChild<TimelineBar*>()->findChild<QDoubleSpinBox*>();
  ASSERT_TRUE(jump && speed);
  jump->setFocus();
  QTest::keyClicks(jump, "12");
  QTest::keyClick(jump, Qt::Key_Return);
  EXPECT_DOUBLE_EQ(d.cursor_s(), 12.0);
  EXPECT_FALSE(jump->hasFocus());
  QTest::keyClick(&w->window, Qt::Key_Home);
  EXPECT_DOUBLE_EQ(d.cursor_s(), d.start_s());
  speed->setFocus();
  speed->selectAll();
  QTest::keyClicks(speed, "3");
  QTest::keyClick(speed, Qt::Key_Return);
  EXPECT_DOUBLE_EQ(w->window.playback().speed(), 3.0);
  EXPECT_FALSE(speed->hasFocus());
  QTest::keyClick(&w->window, Qt::Key_End);
  EXPECT_DOUBLE_EQ(d.cursor_s(), d.end_s());
  speed->setFocus();
  QTest::keyClick(speed, Qt::Key_Up);  // the arrows walk the ladder
  EXPECT_DOUBLE_EQ(w->window.playback().speed(), 4.0);
  QWidget* fan = w->window.view("fan");
  ASSERT_NE(fan, nullptr);
  QTest::mouseClick(fan, Qt::LeftButton, {}, fan->rect().center());
  EXPECT_FALSE(speed->hasFocus());
  QTest::keyClick(&w->window, Qt::Key_Home);
  EXPECT_DOUBLE_EQ(d.cursor_s(), d.start_s());
}

// The fan's Look menu ticks the palette, gain and contrast in use, and moves the tick with a choice.
TEST(ViewApp, TheLookMenuTicksWhatIsInUse) {
  auto w = open_window(kSim / "dent_and_constriction");
  auto* fan = dynamic_cast<FanView*>(w->window.view("fan"));
  ASSERT_NE(fan, nullptr);
  const auto checked = [fan](const char* key) {
    QStringList names;
    for (QAction* a : fan->findChildren<QAction*>())
      if (a->property("look").toString() == key && a->isChecked()) names << a->text();
    return names;
  };
  EXPECT_EQ(checked("palette"), QStringList{QString::fromStdString(viz::to_string(fan->look().palette))});
  EXPECT_EQ(checked("gain").size(), 1);
  EXPECT_EQ(checked("contrast").size(), 1);
  for (QAction* a : fan->findChildren<QAction*>()) {
    if (a->property("look").toString() == "palette" && !a->isChecked()) {
      a->trigger();
      EXPECT_EQ(checked("palette"), QStringList{a->text()});
      EXPECT_EQ(QString::fromStdString(viz::to_string(fan->look().palette)), a->text());
      break;
    }
  }
  FanLook look = fan->look();
  look.gain = 2.0;
  fan->set_look(look);  // set from elsewhere (the settings): the menu follows
  EXPECT_EQ(checked("gain"), QStringList{"×2"});
}

TEST(ViewApp, TheJumpFieldTakesSecondsOrAStation) {
  auto w = open_window(kSim / "dent_and_constriction");
  auto* bar = w->window.findChild<TimelineBar*>();
  ASSERT_NE(bar, nullptr);
  EXPECT_TRUE(bar->jump("33.5"));
  EXPECT_DOUBLE_EQ(w->document.cursor_s(), 33.5);
  EXPECT_TRUE(bar->jump("8 m"));
  EXPECT_NEAR(*w->document.station_at(w->document.cursor_s()), 8.0, 0.7);
  EXPECT_FALSE(bar->jump("soon"));
}

TEST(ViewApp, ADefectInTheListMovesTheCursorToIt) {
  auto w = open_window(kSim / "dent_and_constriction");
  auto* table = qobject_cast<DefectTable*>(w->window.view("defects"));
  ASSERT_EQ(table->rowCount(), 3);
  // The session's true stations: measured, so the headers say no assumption.
  EXPECT_EQ(table->horizontalHeaderItem(4)->text(), "From (m)");
  for (int row = 0; row < 3; ++row) {
    table->go_to(row);
    const core::Defect& d = w->document.result()->defects[static_cast<std::size_t>(row)];
    const double station = *w->document.station_at(w->document.cursor_s());
    EXPECT_NEAR(station, d.max_station_m, 0.7) << row;  // within one section's span
    // A ring has no clock; a dent has its centre's. The kind reads as a reader says it.
    const QString clock = table->item(row, 3)->text();
    if (d.kind == core::DefectKind::Constriction) {
      EXPECT_EQ(clock, "all round") << row;
      EXPECT_EQ(table->item(row, 0)->text(), "ring constriction");
    } else {
      EXPECT_TRUE(clock.endsWith("o'clock")) << clock.toStdString();
    }
    EXPECT_EQ(table->item(row, 0)->toolTip().toStdString(), core::to_string(d.kind));
    // The worst value with its standard uncertainty; the grade, or "possible" within it.
    EXPECT_TRUE(table->item(row, 1)->text().contains(QString("± %1").arg(d.max_value_sd, 0, 'f', 1)))
        << table->item(row, 1)->text().toStdString();
    EXPECT_GT(d.max_value_sd, 0.0) << row;
    EXPECT_EQ(table->item(row, 2)->text(), d.possible ? QString("possible") : QString::number(d.severity));
  }
  // The clock's column fits its text; at the README's window size, kind, worst value and grade are
  // on screen without scrolling (the dock is narrow: the stations and code may need it).
  w->window.show();
  w->window.arrange(QSize(1400, 900));
  table->resizeColumnsToContents();
  EXPECT_GE(table->horizontalHeader()->sectionSize(3), table->fontMetrics().horizontalAdvance("all round"));
  EXPECT_LE(table->columnViewportPosition(2) + table->columnWidth(2), table->viewport()->width())
      << "the Severity column is off-screen";
}

TEST(ViewApp, ThePictureAfterASeekEqualsThePictureReachedByPlaying) {
  auto w = open_window(kSim / "dent_and_constriction");
  Document& d = w->document;
  const QSize size(500, 500);
  d.set_cursor(d.start_s());
  Playback& p = w->window.playback();
  p.set_speed(16.0);
  for (int i = 0; i < 60; ++i) p.advance(1.0 / 30);
  const double reached = d.cursor_s();
  const QImage played = w->window.render("fan", size), played_ascan = w->window.render("ascan", size);
  d.set_cursor(d.end_s());
  (void)w->window.render("fan", size);
  d.set_cursor(reached);
  EXPECT_EQ(w->window.render("fan", size), played);
  EXPECT_EQ(w->window.render("ascan", size), played_ascan);
}

// Pixels with the fan's wall-point red at each detected point's place; none far inside the ring.
TEST(ViewApp, TheFanShowsTheWallRingAtItsPixelRadius) {
  auto w = open_window(kSim / "straight_clean");
  auto* fan = qobject_cast<FanView*>(w->window.view("fan"));
  const QSize size(600, 600);
  w->document.set_cursor(20.0);
  const QImage image = fan->render_image(size);
  const auto is_red = [](QRgb c) { return qRed(c) > 200 && qGreen(c) < 110 && qBlue(c) < 110; };
  const double ring_px = w->document.options().radius_m / fan->max_range_m() * 300.0;
  std::size_t on_ring = 0, inside = 0;
  for (int y = 0; y < size.height(); ++y)
    for (int x = 0; x < size.width(); ++x) {
      if (!is_red(image.pixel(x, y))) continue;
      const double r = std::hypot(x - 300.0, y - 300.0);
      if (std::abs(r - ring_px) < 0.15 * ring_px)
        ++on_ring;
      else if (r < 0.8 * ring_px)
        ++inside;
    }
  EXPECT_GT(on_ring, 200U);
  EXPECT_EQ(inside, 0U);
}

TEST(ViewApp, TheAlongPipePlotShadesEachDefectAndThe3dViewIsNotBlank) {
  auto w = open_window(kSim / "dent_and_constriction");
  auto* along = qobject_cast<AlongPipeView*>(w->window.view("along"));
  const QSize size(900, 400);
  along->resize(size);  // pixel_of() maps in the widget's own size
  const QImage image = along->render_image(size);
  const core::Defect& constriction = w->document.result()->defects.back();
  const auto px = along->pixel_of({0.5 * (constriction.start_m + constriction.end_m), 0.0});
  ASSERT_TRUE(px);
  const QRgb band = image.pixel(static_cast<int>(px->x()), 40);
  EXPECT_GT(qRed(band), qGreen(band) + 20) << "no defect band at the constriction";
  const auto clear = along->pixel_of({1.0, 0.0});
  const QRgb plain = image.pixel(static_cast<int>(clear->x()), 40);
  EXPECT_EQ(qRed(plain), qGreen(plain));
  auto* cloud = qobject_cast<CloudView*>(w->window.view("3d"));
  EXPECT_GT(cloud->points(), 500U);
  const QImage c = cloud->render_image(QSize(400, 300));
  // A surface of the sections, not a helix of points: patches, the colour bar's ends, the cursor ring.
  EXPECT_GT(cloud->patches(), 300U);  // the faces toward the camera of ±4 diameters of sections
  EXPECT_GT(test::count_pixels(c, [](QRgb p) { return qRed(p) > 200 && qGreen(p) < 40 && qBlue(p) < 40; }),
            20U);
  EXPECT_GT(test::count_pixels(c, [](QRgb p) { return p == QColor(255, 220, 0).rgb(); }), 30U);
  const QRect below_title(0, 30, c.width(), c.height() - 30);
  EXPECT_GT(test::count_pixels(
                c, [](QRgb p) { return qGray(p) > 100; }, below_title),
            500U);
}

// A silted culvert: the section at the deposit draws its top and lists its height, the flow area and
// both ovality formulas; the along-pipe view plots the deposit's height; the list names it.
TEST(ViewApp, ADepositIsDrawnListedAndPlottedAlongThePipe) {
  auto w = open_window(kSim / "silted_culvert");
  const auto& defects = w->document.result()->defects;
  ASSERT_EQ(defects.size(), 1u);
  const core::Defect& d = defects.front();
  ASSERT_EQ(d.kind, core::DefectKind::Deposit);
  auto* table = qobject_cast<DefectTable*>(w->window.view("defects"));
  ASSERT_EQ(table->rowCount(), 1);
  EXPECT_EQ(table->item(0, 0)->text(), "settled deposit");
  table->go_to(0);
  const QImage section = w->window.render("section", QSize(700, 520));
  auto* sv = qobject_cast<SectionView*>(w->window.view("section"));
  ASSERT_NE(sv, nullptr);
  const QString rows = sv->rows().join("\n");
  EXPECT_TRUE(rows.contains("deposit")) << rows.toStdString();
  EXPECT_TRUE(rows.contains("flow area")) << rows.toStdString();
  EXPECT_TRUE(rows.contains("ovality (ASTM)") && rows.contains("out-of-round (ISO)")) << rows.toStdString();
  EXPECT_TRUE(rows.contains("D_x")) << rows.toStdString();
  // The deposit's top: a brown line.
  EXPECT_GT(test::count_pixels(section, [](QRgb p) { return p == QColor(140, 86, 40).rgb(); }), 50U);
  auto* along = qobject_cast<AlongPipeView*>(w->window.view("along"));
  along->set_metric_name("deposit_height_pct");
  EXPECT_EQ(along->metric_name(), "deposit_height_pct");
  const QImage plot = along->render_image(QSize(900, 400));
  EXPECT_GT(test::count_pixels(plot, [](QRgb p) { return p == QColor(31, 119, 180).rgb(); }), 100U);
}

// The cursor's line goes round a plot's legend, never through its text.
TEST(ViewApp, TheCursorLineDoesNotCrossALegend) {
  auto w = open_window(kSim / "dent_and_constriction");
  auto* track = qobject_cast<TrackView*>(w->window.view("track"));
  ASSERT_NE(track, nullptr);
  const QSize size(700, 260);
  track->resize(size);
  (void)track->render_image(size);
  const auto box = track->legend_box();
  ASSERT_TRUE(box) << "the track plot has a legend at this size";
  const auto at = track->data_at(box->center());
  ASSERT_TRUE(at);
  w->document.set_cursor(at->x());  // the cursor's time under the legend's middle
  const QImage image = track->render_image(size);
  const QRect inside = box->toRect().adjusted(1, 1, -1, -1);
  EXPECT_EQ(test::count_pixels(
                image, [](QRgb p) { return p == QColor(255, 140, 0).rgb(); }, inside),
            0U);
  // The line is there above or below the legend.
  const int x = static_cast<int>(std::lround(track->pixel_of({at->x(), 0.0})->x()));
  EXPECT_GT(
      test::count_pixels(
          image, [](QRgb p) { return p == QColor(255, 140, 0).rgb(); }, QRect(x - 1, 0, 3, size.height())),
      10U);
}

TEST(ViewApp, TheAscanNamesTheDetectorAndDrawsItsStages) {
  auto w = open_window(kSim / "straight_clean");
  w->document.set_cursor(20.0);
  // The recorded settings of the ping are on screen (the bundled case: 1 m, gain 0, 750 kHz).
  (void)w->window.render("ascan", QSize(700, 400));
  auto* av = qobject_cast<AscanView*>(w->window.view("ascan"));
  ASSERT_NE(av, nullptr);
  EXPECT_TRUE(av->settings_text().contains("gain 0")) << av->settings_text().toStdString();
  EXPECT_TRUE(av->settings_text().contains("750 kHz")) << av->settings_text().toStdString();
  EXPECT_TRUE(av->settings_text().contains("1.00 m range")) << av->settings_text().toStdString();
  // Positions round the section in one unit, o'clock: the beam's in the A-scan, the deviation map's axis.
  EXPECT_TRUE(av->title_text().contains("o'clock")) << av->title_text().toStdString();
  EXPECT_FALSE(av->title_text().contains("°")) << av->title_text().toStdString();
  EXPECT_NE(reports::deviation_map_plot(*w->document.result()).options().y_label.find("o'clock"),
            std::string::npos);
  const auto stages = w->document.stages(*w->document.cursor_ping());
  EXPECT_FALSE(stages.smoothed.empty());
  EXPECT_FALSE(stages.candidate_bins.empty());
  const QImage a = w->window.render("ascan", QSize(700, 400));
  // The smoothed profile's colour.
  EXPECT_GT(test::count_pixels(a, [](QRgb p) { return p == QColor(31, 119, 180).rgb(); }), 100U);
  // On screen, in a small dock the six stages' legend would hide the profile: it moves to the tooltip.
  QWidget* ascan = w->window.view("ascan");
  ascan->resize(420, 170);
  const QImage small = ascan->grab().toImage();
  EXPECT_GT(test::count_pixels(small, [](QRgb p) { return p == QColor(31, 119, 180).rgb(); }), 50U);
  EXPECT_TRUE(ascan->toolTip().contains("candidate threshold")) << ascan->toolTip().toStdString();
  ascan->resize(900, 500);
  (void)ascan->grab();
  EXPECT_TRUE(ascan->toolTip().isEmpty()) << "drawn in the plot again";
}

TEST(ViewApp, ExportsPngAndTheSelectionsCsv) {
  auto w = open_window(kSim / "dent_and_constriction");
  const auto dir = std::filesystem::temp_directory_path() / "view_export";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  w->window.playback().set_loop(10.0, 20.0);
  ASSERT_TRUE(w->window.export_csv_to(QString::fromStdString(dir.string())));
  ASSERT_TRUE(
      w->window.export_png_to("fan", QSize(800, 800), QString::fromStdString((dir / "fan.png").string())));
  std::ifstream pings(dir / "pings.csv");
  std::string line;
  std::size_t rows = 0;
  double first_t = -1, last_t = -1;
  while (std::getline(pings, line)) {
    if (line.empty() || line[0] == '#' || line.rfind("t_s", 0) == 0) continue;
    const double t = std::stod(line.substr(0, line.find(',')));
    if (first_t < 0) first_t = t;
    last_t = t;
    ++rows;
  }
  EXPECT_GT(rows, 100U);
  EXPECT_GE(first_t, 10.0);
  EXPECT_LE(last_t, 20.0);
  EXPECT_TRUE(std::filesystem::file_size(dir / "sections.csv") > 200);
  const QImage png(QString::fromStdString((dir / "fan.png").string()));
  EXPECT_EQ(png.size(), QSize(800, 800));
}

TEST(ViewApp, ADamagedLogOpensWithItsProblemsListed) {
  pipescan::test::ensure_headless_widgets();
  const auto dir = std::filesystem::temp_directory_path() / "view_damaged";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ifstream in(kSim / "straight_clean" / "ping360.bin", std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t i = bytes.size() / 3; i < bytes.size() / 3 + 900; ++i) bytes[i] = '\x5a';
  bytes.resize(bytes.size() - 333);  // and cut
  std::ofstream(dir / "ping360.bin", std::ios::binary) << bytes;
  auto w = open_window(dir / "ping360.bin");
  EXPECT_GT(w->document.index().size(), 300U);
  const QStringList problems = w->document.problems();
  EXPECT_TRUE(std::any_of(problems.begin(), problems.end(), [](const QString& p) {
    return p.contains("@ 0x");
  })) << problems.join("\n").toStdString();
  // The status bar says there are problems: "Ready" alone would hide them.
  EXPECT_TRUE(w->window.problems_text().contains("see their tab")) << w->window.problems_text().toStdString();
  QString error;
  Document other;
  EXPECT_FALSE(other.open(dir / "missing.bin", {}, &error));
  EXPECT_TRUE(error.contains("missing.bin")) << error.toStdString();
  // A file that is no log, opened before the window is shown: a dialog says why once it is.
  std::ofstream(dir / "notes.txt") << "not a sonar log\n";
  Document d2;
  MainWindow window(d2, {});
  EXPECT_FALSE(window.open_path(QString::fromStdString((dir / "notes.txt").string())));
  EXPECT_EQ(window.findChild<QMessageBox*>(), nullptr);
  window.show();
  auto* box = window.findChild<QMessageBox*>();
  ASSERT_NE(box, nullptr);
  EXPECT_TRUE(box->text().contains("notes.txt")) << box->text().toStdString();
  box->close();
}

}  // namespace
}  // namespace pipescan::view

namespace pipescan::view {
namespace {

// The window as the screen shows it (QScreen::grabWindow: under Xvfb, the X server's pixels): the
// fan's wall ring, the along-pipe plot's defect band and a lit 3D view where those views are.
TEST(ViewAppOnScreen, TheWindowShowsTheWallRingTheDefectBandAndThe3dView) {
  auto w = open_window(kSim / "dent_and_constriction");
  if (const char* want = std::getenv("PIPESCAN_EXPECT_PLATFORM")) {
    ASSERT_EQ(QGuiApplication::platformName().toStdString(), want);
  }
  MainWindow& window = w->window;
  window.show();
  window.arrange(QSize(1600, 1000));
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  w->document.set_cursor(40.0);
  QTest::qWait(200);
  const QImage screen = window.screen()->grabWindow(window.winId()).toImage();
  ASSERT_FALSE(screen.isNull());
  const auto area = [&](const QString& name) {
    QWidget* v = window.view(name);
    return QRect(v->mapTo(&window, QPoint(0, 0)), v->size());
  };
  const auto count = [&](const QRect& r, auto&& test) { return test::count_pixels(screen, test, r); };
  const QRect fan = area("fan");
  const auto red = [](QRgb c) { return qRed(c) > 200 && qGreen(c) < 110 && qBlue(c) < 110; };
  EXPECT_GT(count(fan, red), 150U) << "no wall points in the fan";
  auto* along = qobject_cast<AlongPipeView*>(window.view("along"));
  const core::Defect& constriction = w->document.result()->defects.back();
  const auto band_px = along->pixel_of({0.5 * (constriction.start_m + constriction.end_m), 0.0});
  ASSERT_TRUE(band_px);
  const QPoint at = area("along").topLeft() + QPoint(static_cast<int>(band_px->x()), 30);
  EXPECT_GT(qRed(screen.pixel(at)), qGreen(screen.pixel(at)) + 20) << "no defect band on screen";
  EXPECT_GT(count(area("3d"), [](QRgb c) { return qGray(c) > 100; }), 300U) << "the 3D view is blank";
}

}  // namespace
}  // namespace pipescan::view

namespace pipescan::view {
namespace {

// Tuning: a threshold changed in the form re-analyses in the worker and the ranges change; an
// invalid value is refused with the stage's rule; every key has its header comment as tooltip; the
// saved config loads back.
TEST(ViewTuning, AChangedDetectorReanalysesAndTheRangesChange) {
  auto w = open_window(kSim / "low_snr_interference");
  TuningPanel& t = w->window.tuning();
  const auto keys = t.form().keys();
  ASSERT_GT(keys.size(), 80U);
  for (const auto& [key, tip] : keys) EXPECT_GT(tip.size(), static_cast<qsizetype>(key.size() + 10)) << key;
  const auto ranged = [&] {
    std::size_t n = 0;
    w->document.result()->pings.for_each(
        [&](const reports::PingRecord& p) { n += std::isfinite(p.raw_range_m); });
    return n;
  };
  const std::size_t before = ranged();
  auto* detector = qobject_cast<QComboBox*>(t.form().editor("ranges.detector"));
  ASSERT_NE(detector, nullptr);
  detector->setCurrentText("threshold");
  auto* threshold = qobject_cast<QSpinBox*>(t.form().editor("ranges.threshold.threshold"));
  ASSERT_NE(threshold, nullptr);
  threshold->setValue(-5);
  EXPECT_FALSE(t.apply());
  EXPECT_TRUE(t.status().contains("threshold")) << t.status().toStdString();
  threshold->setValue(250);
  auto* grades = qobject_cast<QLineEdit*>(t.form().editor("inspect.defects.grade_limits_pct"));
  ASSERT_NE(grades, nullptr);
  const QString kept = grades->text();
  grades->setText("5, ten, 20, 30");
  EXPECT_FALSE(t.apply());
  EXPECT_TRUE(t.status().contains("grade_limits_pct")) << t.status().toStdString();
  grades->setText(kept);
  auto* gap = qobject_cast<QDoubleSpinBox*>(t.form().editor("track.gap_s"));
  ASSERT_NE(gap, nullptr);
  gap->setValue(0.0);
  EXPECT_FALSE(t.apply()) << "the tracker's own rules are checked";
  gap->setValue(1.0);
  ASSERT_TRUE(t.apply());
  EXPECT_TRUE(w->document.analysing());
  w->document.wait_until_ready();
  ASSERT_NE(w->document.result(), nullptr);
  ASSERT_NE(w->document.previous_result(), nullptr);
  EXPECT_EQ(w->document.options().ranges.detector, core::Detector::Threshold);
  EXPECT_NE(ranged(), before);
  const auto file = std::filesystem::temp_directory_path() / "view_tuning.toml";
  ASSERT_TRUE(t.save(QString::fromStdString(file.string())));
  detector->setCurrentText("paper");
  ASSERT_TRUE(t.load(QString::fromStdString(file.string())));
  EXPECT_EQ(detector->currentText(), "threshold");
  EXPECT_EQ(threshold->value(), 250);
}

}  // namespace
}  // namespace pipescan::view

namespace pipescan::view {
namespace {

// File > Open with options: the fields parse as the CLI's options (its validators, its messages) and
// the log opens with them.
TEST(ViewOpenDialog, FieldsAreTheCommandLinesOptions) {
  pipescan::test::ensure_headless_widgets();
  OpenDialog dialog;
  dialog.set_field("path", QString::fromStdString((kSim / "straight_clean").string()));
  dialog.set_field("--radius", "-1");
  EXPECT_FALSE(dialog.options());
  EXPECT_TRUE(dialog.error().contains("--radius")) << dialog.error().toStdString();
  dialog.set_field("--radius", "0.3");
  dialog.set_field("--ping360-ccw", "true");
  dialog.set_field("--station", "known_length");
  EXPECT_FALSE(dialog.options());
  EXPECT_TRUE(dialog.error().contains("--length")) << dialog.error().toStdString();
  dialog.set_field("--station", "constant_speed");
  dialog.set_field("--speed", "0.4");
  const auto o = dialog.options();
  ASSERT_TRUE(o) << dialog.error().toStdString();
  EXPECT_DOUBLE_EQ(o->radius_m, 0.3);
  EXPECT_TRUE(o->tracker.mounting.ping360.counter_clockwise);
  OpenWindow w;
  w.window.set_base_options(*o);
  ASSERT_TRUE(w.window.open_path(dialog.path()));
  w.document.wait_until_ready();
  EXPECT_DOUBLE_EQ(w.document.options().radius_m, 0.3);  // given: the session's value does not replace it
  EXPECT_DOUBLE_EQ(w.document.options().station.speed_m_s, 0.4);
}

}  // namespace
}  // namespace pipescan::view

namespace pipescan::view {
namespace {

// The waterfall's second mode (range by angle over time) and the track's (confidence weights) draw
// data, not an empty frame.
// The waterfall over range and time: fewer pings than columns leave no black columns (each ping
// fills the columns up to the next), and a long-range log shows its echoes out to its full range.
TEST(ViewApp, TheWaterfallHasNoEmptyColumnsAndTheLogsWholeRange) {
  auto w = open_window(kSim / "straight_clean");
  auto* waterfall = qobject_cast<WaterfallView*>(w->window.view("waterfall"));
  const QSize size(1200, 400);
  const QImage a = waterfall->render_image(size);
  int black = 0, checked = 0;
  const int x0 = static_cast<int>(waterfall->pixel_of({1.0, 0.0})->x());
  const int x1 = static_cast<int>(waterfall->pixel_of({29.0, 0.0})->x());
  for (int x = x0; x <= x1; ++x) {  // a column with nothing bright in the lower half is empty
    bool lit = false;
    for (int y = size.height() / 2; y < size.height() * 9 / 10 && !lit; ++y) lit = qGray(a.pixel(x, y)) > 60;
    ++checked;
    black += lit ? 0 : 1;
  }
  EXPECT_EQ(black, 0) << "of " << checked;
  // A 50 m range log: the grid reaches the longest profile, not 2.5 pipe diameters.
  auto far = open_window(kPublic / "Ping-Reader" /
                         "\u06f2\u06f0\u06f2\u06f1\u06f0\u06f8\u06f2\u06f9-"
                         "\u06f0\u06f0\u06f2\u06f0\u06f2\u06f3\u06f9\u06f7\u06f5.bin");
  ASSERT_NE(far->document.result(), nullptr);
  EXPECT_GT(far->document.result()->waterfall.max_range_m, 49.0);
}

TEST(ViewApp, TheWaterfallByAngleAndTheWeightsShowData) {
  auto w = open_window(kSim / "oval_and_bend");
  auto* waterfall = qobject_cast<WaterfallView*>(w->window.view("waterfall"));
  waterfall->set_by_angle(true);
  const QImage a = waterfall->render_image(QSize(900, 300));
  // Viridis cells: more green than red, and not the white background.
  const auto viridis = [](QRgb c) { return qGreen(c) > 80 && qRed(c) < qGreen(c) && qGray(c) < 230; };
  EXPECT_GT(test::count_pixels(a, viridis), 20000U);
  auto* track = qobject_cast<TrackView*>(w->window.view("track"));
  track->set_weights(true);
  const QImage t = track->render_image(QSize(700, 250));
  // w_x blue or w_z orange (equal weights overlap).
  const auto line = [](QRgb c) {
    return (qBlue(c) > 150 && qRed(c) < 90) || (qRed(c) > 220 && qBlue(c) < 90);
  };
  EXPECT_GT(test::count_pixels(t, line), 300U);
}

}  // namespace
}  // namespace pipescan::view
