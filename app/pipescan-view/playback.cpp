#include "playback.h"

#include <algorithm>
#include <cmath>

namespace pipescan::view {
namespace {

constexpr int kTickMs = 16;  // about 60 frames a second
constexpr double kMsPerS = 1e3;

}  // namespace

Playback::Playback(Document& document, QObject* parent) : QObject(parent), document_(document) {
  timer_.setInterval(kTickMs);
  connect(&timer_, &QTimer::timeout, this, [this] {
    const double dt = static_cast<double>(clock_.restart()) / kMsPerS;
    advance(dt);
  });
}

void Playback::play() {
  if (document_.cursor_s() >= document_.end_s() && !loop_) document_.set_cursor(document_.start_s());
  clock_.start();
  timer_.start();
  emit stateChanged();
}

void Playback::pause() {
  timer_.stop();
  emit stateChanged();
}

void Playback::toggle() { playing() ? pause() : play(); }

void Playback::faster() {
  for (const double v : kSpeedLadder) {
    if (v > speed_ + 1e-9) return set_speed(v);
  }
}

void Playback::slower() {
  for (auto it = kSpeedLadder.rbegin(); it != kSpeedLadder.rend(); ++it) {
    if (*it < speed_ - 1e-9) return set_speed(*it);
  }
}

void Playback::set_speed(double speed) {
  speed_ = std::clamp(std::round(speed / kSpeedResolution) * kSpeedResolution, kMinSpeed, kMaxSpeed);
  emit stateChanged();
}

void Playback::set_loop(double from_s, double to_s) {
  loop_ = std::pair{std::min(from_s, to_s), std::max(from_s, to_s)};
}

void Playback::advance(double dt_s) {
  double t = document_.cursor_s() + dt_s * speed_;
  if (loop_ && t > loop_->second) t = loop_->first;
  if (!loop_ && t >= document_.end_s()) {
    document_.set_cursor(document_.end_s());
    pause();
    return;
  }
  document_.set_cursor(t);
}

}  // namespace pipescan::view
