#pragma once
// Plays the document's cursor forward at 0.1x to 16x real time (steps of 0.1x), optionally looping
// a time range; the cursor moves by the wall-clock time between ticks times the speed.
#include <QElapsedTimer>
#include <QObject>
#include <QTimer>
#include <optional>

#include "document.h"

namespace pipescan::view {

class Playback : public QObject {
  Q_OBJECT
 public:
  static constexpr double kMinSpeed = 0.1, kMaxSpeed = 16.0, kSpeedStep = 0.1;
  explicit Playback(Document& document, QObject* parent = nullptr);
  bool playing() const { return timer_.isActive(); }
  double speed() const { return speed_; }
  void play();
  void pause();
  void toggle();
  void set_speed(double speed);  // clamped, rounded to the step
  void faster() { set_speed(speed_ + kSpeedStep); }
  void slower() { set_speed(speed_ - kSpeedStep); }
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
