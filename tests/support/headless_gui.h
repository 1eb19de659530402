#pragma once
// Tests that draw text need a QGuiApplication; this makes one on Qt's offscreen platform the first
// time it is called (never at static initialisation, so test discovery needs no display either).
#include <QGuiApplication>
#include <cstdlib>

namespace pipescan::test {

inline void ensure_headless_gui() {
  static int argc = 1;
  static char name[] = "pipescan-test";
  static char* argv[] = {name, nullptr};
  if (QGuiApplication::instance()) return;
  setenv("QT_QPA_PLATFORM", "offscreen", 1);
  static QGuiApplication app(argc, argv);
}

}  // namespace pipescan::test
