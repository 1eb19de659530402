#pragma once
// Plays the document's cursor forward at 0.1x to 16x real time, optionally looping a time range; the
// cursor moves by the wall-clock time between ticks times the speed. faster() and slower() walk a
// ladder (0.1, 0.25, 0.5, 1, 2, 4, 8, 16); set_speed() takes any speed in range, to 0.01x.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <array>
#include <optional>

#include "document.h"

namespace pipescan::view {

class Playback : public QObject {
  Q_OBJECT
 public:
  static constexpr double kMinSpeed = 0.1, kMaxSpeed = 16.0, kSpeedResolution = 0.01;
  static constexpr std::array<double, 8> kSpeedLadder = {0.1, 0.25, 0.5, 1.0, 2.0, 4.0, 8.0, 16.0};
  explicit Playback(Document& document, QObject* parent = nullptr);
  bool playing() const { return timer_.isActive(); }
  double speed() const { return speed_; }
  void play();
  void pause();
  void toggle();
  void set_speed(double speed);  // clamped, rounded to the step
  void faster();  // the next speed of the ladder above this one
  void slower();  // the next below
  void set_loop(double from_s, double to_s);
  void clear_loop() { loop_.reset(); }
  const std::optional<std::pair<double, double>>& loop() const { return loop_; }
  // One tick as the timer would give it, dt_s of wall time later (tests, benchmarks).
  void advance(double dt_s);

 signals:
  void stateChanged();

 private:
  Document& document_;
  QTimer timer_;
  QElapsedTimer clock_;
  double speed_ = 1.0;
  std::optional<std::pair<double, double>> loop_;
};

}  // namespace pipescan::view
