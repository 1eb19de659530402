#pragma once
// The desktop app's tests: one QApplication per process (offscreen unless the test run chose a
// platform, as the Xvfb run does) and a window opened on a bundled session, analysed.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDockWidget>
#include <QImage>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "document.h"
#include "main_window.h"

namespace pipescan::view::test {

inline const std::filesystem::path kSim = std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";

inline void ensure_app() {
  static int argc = 1;
  static char name[] = "pipescan-view-test";
  static char* argv[] = {name, nullptr};
  if (QApplication::instance()) return;
  setenv("QT_QPA_PLATFORM", "offscreen", 0);
  // Never destroyed: Qt's own statics may be gone by the time a static QApplication's would run.
  static QApplication* app = new QApplication(argc, argv);
  (void)app;
}

struct OpenWindow {
  Document document;
  MainWindow window{document, pipeline::InspectionOptions{}};
};

// Pixels of image (within area, or all of it) for which test(QRgb) holds.
template <class Test>
std::size_t count_pixels(const QImage& image, Test&& test, QRect area = {}) {
  if (area.isNull()) area = image.rect();
  std::size_t n = 0;
  for (int y = area.top(); y <= area.bottom(); ++y)
    for (int x = area.left(); x <= area.right(); ++x) n += test(image.pixel(x, y)) ? 1 : 0;
  return n;
}

// A window on a session, indexed and analysed.
inline std::unique_ptr<OpenWindow> open_window(const std::filesystem::path& path) {
  ensure_app();
  auto w = std::make_unique<OpenWindow>();
  EXPECT_TRUE(w->window.open_path(QString::fromStdString(path.string()))) << path;
  w->document.wait_until_ready();
  EXPECT_NE(w->document.result(), nullptr);
  return w;
}

}  // namespace pipescan::view::test
