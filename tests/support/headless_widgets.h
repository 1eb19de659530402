#pragma once
// Tests and benchmarks of the desktop app need a QApplication (widgets); this makes one on Qt's
// offscreen platform the first time it is called, unless the run chose a platform (the Xvfb run).
// Never destroyed: Qt's own statics may be gone by the time a static QApplication's would run.
#include <QApplication>
#include <cstdlib>

namespace pipescan::test {

inline void ensure_headless_widgets() {
  static int argc = 1;
  static char name[] = "pipescan-view-test";
  static char* argv[] = {name, nullptr};
  if (QApplication::instance()) return;
  setenv("QT_QPA_PLATFORM", "offscreen", 0);
  static QApplication* app = new QApplication(argc, argv);
  (void)app;
}

}  // namespace pipescan::test
