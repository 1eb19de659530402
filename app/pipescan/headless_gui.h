#pragma once
// Commands that draw need a QGuiApplication (fonts, image I/O) but never a display: this makes one
// on Qt's offscreen platform unless the caller chose a platform. Qt's hashes get a fixed seed: the
// PDF writer embeds fonts in hash order, so a random seed changes report.pdf's bytes run to run.
#include <QGuiApplication>
#include <QHashSeed>
#include <cstdlib>
#include <memory>

namespace pipescan::app {

inline std::unique_ptr<QGuiApplication> make_headless_gui() {
  static int argc = 1;
  static char name[] = "pipescan";
  static char* argv[] = {name, nullptr};
  if (QGuiApplication::instance()) return nullptr;
  QHashSeed::setDeterministicGlobalSeed();
  if (!std::getenv("QT_QPA_PLATFORM")) setenv("QT_QPA_PLATFORM", "offscreen", 0);
  return std::make_unique<QGuiApplication>(argc, argv);
}

}  // namespace pipescan::app
