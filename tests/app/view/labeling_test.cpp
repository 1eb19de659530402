// Labeling in the app, by keys and clicks as a labeler works: 30 profiles labelled with Enter,
// clicks on the A-scan, N and U, Backspace, undo and redo; the file then scores in the evaluation as
// its labels say; 100 profiles by keyboard alone at far more than 20 a minute.
#include <QApplication>
#include <QElapsedTimer>
#include <QTest>
#include <cmath>

#include "label_panel.h"
#include "pipescan/io/labels/ground_truth.h"
#include "pipescan/pipeline/range_evaluation.h"
#include "view_fixture.h"

namespace pipescan::view {
namespace {

using test::kSim;

constexpr double kClickOffset_m = 0.01;

std::filesystem::path fresh_labels(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "view_labeling";
  std::filesystem::create_directories(dir);
  const auto f = dir / name;
  std::filesystem::remove(f);
  std::filesystem::remove(pipeline::LabelSession::unsure_file(f));
  return f;
}

struct Labeling {
  std::unique_ptr<test::OpenWindow> w;
  LabelPanel* panel = nullptr;
};

Labeling start(const std::filesystem::path& file, pipeline::LabelSessionOptions o = {}) {
  Labeling l;
  l.w = test::open_window(kSim / "straight_clean");
  l.panel = &l.w->window.enter_labeling();
  QString error;
  o.labeler = "tester";
  EXPECT_TRUE(l.panel->start(file, o, &error)) << error.toStdString();
  l.w->window.resize(1400, 800);
  l.w->window.show();
  l.w->window.activateWindow();
  EXPECT_TRUE(QTest::qWaitForWindowActive(&l.w->window));
  return l;
}

void key(Labeling& l, int k, Qt::KeyboardModifiers m = Qt::NoModifier) {
  QTest::keyClick(&l.w->window, static_cast<Qt::Key>(k), m);
}

TEST(ViewLabeling, ThirtyProfilesByKeysAndClicksScoreAsTheirLabelsSay) {
  const auto file = fresh_labels("thirty.csv");
  Labeling l = start(file);
  const pipeline::LabelSession& s = *l.panel->session();
  for (int i = 0; i < 10; ++i) key(l, Qt::Key_Return);
  ASSERT_EQ(s.done(), 10U);
  AscanView& ascan = l.panel->ascan();
  std::vector<double> clicked_m;
  for (int i = 0; i < 10; ++i) {
    const auto* c = s.current();
    ASSERT_TRUE(c && c->suggestion_m);
    ascan.repaint();
    const auto px = ascan.pixel_of({*c->suggestion_m + kClickOffset_m, 100.0});
    ASSERT_TRUE(px);
    QTest::mouseClick(&ascan, Qt::LeftButton, {}, px->toPoint());
    clicked_m.push_back(ascan.data_at(px->toPoint())->x());
  }
  for (int i = 0; i < 5; ++i) key(l, Qt::Key_N);
  for (int i = 0; i < 5; ++i) key(l, Qt::Key_U);
  ASSERT_EQ(s.done(), 30U);
  key(l, Qt::Key_Backspace);  // back to the last unsure one, then accept it
  key(l, Qt::Key_Return);
  key(l, Qt::Key_Z, Qt::ControlModifier);
  EXPECT_TRUE(s.is_unsure(s.current()->ping_index));
  key(l, Qt::Key_Z, Qt::ControlModifier | Qt::ShiftModifier);
  ASSERT_EQ(s.done(), 30U);

  const auto truth = io::read_ground_truth(file, "ping360.bin");
  ASSERT_TRUE(truth) << io::to_string(truth.error());
  EXPECT_EQ(truth->pings.size(), 26U);  // 10 + 10 + 5 no wall + 1 relabelled
  const auto rows = io::read_range_labels(pipeline::LabelSession::unsure_file(file));
  ASSERT_TRUE(rows);
  EXPECT_EQ(rows->size(), 4U);
  for (std::size_t i = 0; i < 10; ++i) EXPECT_NEAR(*truth->pings.at(10 + i).range_m, clicked_m[i], 1e-6) << i;
  const auto e = pipeline::evaluate_ranges(kSim / "straight_clean" / "ping360.bin", *truth, {}, 1500.0);
  ASSERT_TRUE(e) << io::to_string(e.error());
  const auto& def = e->scores.back();  // the default detector, whose picks were the suggestions
  // The first profile has no suggestion (no ping before it had its return), so Enter said no wall.
  EXPECT_EQ(def.raw.with_wall, 20U);
  EXPECT_EQ(def.raw.false_detections, 5U);
  // Ten labels on the pick, ten one click-offset past it.
  EXPECT_NEAR(*def.raw.rmse_m, kClickOffset_m * std::sqrt(10.0 / 20.0), 0.002);
  EXPECT_EQ(e->time_mismatches + e->angle_mismatches, 0U);
}

// A click on the fan labels the range from the sonar to the clicked point.
// The pick and the suggestion are the same range for the default detector: their labels do not
// overlap (one is moved below the other).
TEST(ViewLabeling, ThePicksAndTheSuggestionsLabelsAreNotOnEachOther) {
  const auto file = fresh_labels("marks.csv");
  Labeling l = start(file);
  key(l, Qt::Key_Return);  // the first profile has no suggestion
  AscanView& ascan = l.panel->ascan();
  ascan.resize(700, 300);
  ascan.repaint();
  (void)ascan.grab();
  const auto& boxes = ascan.mark_label_boxes();
  ASSERT_GE(boxes.size(), 2U);
  for (std::size_t i = 0; i < boxes.size(); ++i)
    for (std::size_t j = i + 1; j < boxes.size(); ++j)
      EXPECT_FALSE(boxes[i].intersects(boxes[j])) << i << " " << j;
}

// The labeling window fits a 1600 px screen: its status line wraps instead of widening the window.
TEST(ViewLabeling, TheWindowFitsASixteenHundredPixelScreen) {
  const auto file = fresh_labels("narrow.csv");
  Labeling l = start(file);
  l.w->window.resize(1600, 900);
  QApplication::processEvents();
  EXPECT_LE(l.w->window.width(), 1600);
  EXPECT_LE(l.w->window.minimumSizeHint().width(), 1600);
}

TEST(ViewLabeling, AClickOnTheFanLabelsItsRange) {
  const auto file = fresh_labels("fan_click.csv");
  Labeling l = start(file);
  auto* fan = l.panel->findChild<FanView*>();
  ASSERT_NE(fan, nullptr);
  const auto* c = l.panel->session()->current();
  const auto profile = l.w->document.profile(c->ping_index);
  const auto px = fan->pixel_of(profile->meta.angle_rad, 0.2, fan->size());
  ASSERT_TRUE(px);
  QTest::mouseClick(fan, Qt::LeftButton, {}, px->toPoint());
  const auto label = l.panel->session()->label_of(0);
  ASSERT_TRUE(label && label->range_m);
  const double px_m = fan->max_range_m() / (std::min(fan->width(), fan->height()) / 2.0);
  EXPECT_NEAR(*label->range_m, 0.2, 2 * px_m);
}

// Another log opened while labeling ends the session: no label of one log lands on another's pings.
TEST(ViewLabeling, OpeningAnotherLogEndsTheSession) {
  const auto file = fresh_labels("switch.csv");
  Labeling l = start(file);
  key(l, Qt::Key_Return);
  ASSERT_TRUE(l.w->window.open_path(QString::fromStdString((kSim / "dent_and_constriction").string())));
  EXPECT_EQ(l.panel->session(), nullptr);
  key(l, Qt::Key_Return);  // nothing to label now
  const auto rows = io::read_range_labels(file);
  ASSERT_TRUE(rows);
  EXPECT_EQ(rows->size(), 1U);
}

// Two labelers on the same profiles: the app's comparison gives their agreement.
TEST(ViewLabeling, TwoLabelersAgreementIsShownInTheApp) {
  const auto first = fresh_labels("first.csv"), second = fresh_labels("second.csv");
  {
    Labeling l = start(first);
    for (int i = 0; i < 20; ++i) key(l, Qt::Key_Return);
  }
  Labeling l = start(second);
  for (int i = 0; i < 15; ++i) key(l, Qt::Key_Return);
  for (int i = 0; i < 5; ++i) key(l, Qt::Key_N);
  const QString text = l.w->window.compare_labels(QString::fromStdString(first.string()),
                                                  QString::fromStdString(second.string()));
  EXPECT_TRUE(text.contains("labelled by both 20")) << text.toStdString();
  EXPECT_TRUE(text.contains("A only 5")) << text.toStdString();
  EXPECT_TRUE(text.contains("RMSE 0.0 mm")) << text.toStdString();
}

TEST(ViewLabeling, AHundredProfilesByKeyboardAloneAtMoreThanTwentyAMinute) {
  const auto file = fresh_labels("hundred.csv");
  pipeline::LabelSessionOptions o;
  o.order = pipeline::LabelOrder::Stratified;
  o.limit = 100;
  Labeling l = start(file, o);
  QElapsedTimer clock;
  clock.start();
  for (int i = 0; i < 100; ++i) {
    key(l, i % 10 == 9 ? Qt::Key_N : Qt::Key_Return);
    l.w->window.repaint();  // a labeler sees each profile
  }
  const double minutes = static_cast<double>(clock.elapsed()) / 60000.0;
  EXPECT_EQ(l.panel->session()->done(), 100U);
  const double rate = 100.0 / minutes;
  RecordProperty("labels_per_minute", static_cast<int>(rate));
  std::printf("keyboard labeling: %.0f profiles a minute (goal 20)\n", rate);
  EXPECT_GT(rate, 20.0);
  const auto rows = io::read_range_labels(file);
  ASSERT_TRUE(rows);
  EXPECT_EQ(rows->size(), 100U);
}

}  // namespace
}  // namespace pipescan::view
