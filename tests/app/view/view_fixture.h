#pragma once
// The desktop app's tests: one QApplication per process (tests/support/headless_widgets.h, offscreen unless
// the run chose a platform, as the Xvfb run does) and a window opened on a bundled session, analysed.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDockWidget>
#include <QImage>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "document.h"
#include "headless_widgets.h"
#include "main_window.h"

namespace pipescan::view::test {

inline const std::filesystem::path kSim = std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";
// The public recordings (the tests fail, never skip, without them).
inline const std::filesystem::path kPublic = std::filesystem::path(PIPESCAN_SHARED_DIR) / "datasets" / "public";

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
  pipescan::test::ensure_headless_widgets();
  auto w = std::make_unique<OpenWindow>();
  EXPECT_TRUE(w->window.open_path(QString::fromStdString(path.string()))) << path;
  w->document.wait_until_ready();
  EXPECT_NE(w->document.result(), nullptr);
  return w;
}

}  // namespace pipescan::view::test
