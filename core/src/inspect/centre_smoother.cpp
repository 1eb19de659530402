#include "pipescan/core/inspect/centre_smoother.h"

#include <cmath>
#include <numbers>

#include "pipescan/core/options_check.h"

namespace pipescan::core {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Rotations are sums of float steps: a ping exactly half a turn away must count as inside.
constexpr double kRotationTolerance_rad = 1e-9;

}  // namespace

std::vector<std::string> validate(const CentreSmootherOptions& o) {
  detail::OptionsCheck check("CentreSmootherOptions");
  check.rule("window_rad", o.window_rad, o.window_rad >= 0.0 && o.window_rad <= kTwoPi + 1e-12,
             "in [0, 2 pi]");
  return check.messages();
}

CentreSmoother::CentreSmoother(const CentreSmootherOptions& options) : options_(options) {
  detail::throw_if_invalid(validate(options_));
}

std::size_t CentreSmoother::index(std::size_t k) const {
  constexpr std::size_t kCap = CentreSmootherState::kCapacity;
  return (state_.head + kCap - state_.count + k) % kCap;
}

// The mean centre of the pings within half the window of ping k (in head rotation), half-open so that
// a whole turn of evenly stepped pings counts each angle once. A ping without a centre keeps none.
SectionPing CentreSmoother::smoothed(std::size_t k) const {
  SectionPing p = state_.ring[index(k)];
  if (!p.centre_body_m || options_.window_rad <= 0.0) return p;
  const double half = 0.5 * options_.window_rad;
  const double at = state_.rotation[index(k)];
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < state_.count; ++i) {
    const std::size_t j = index(i);
    const double d = state_.rotation[j] - at;
    if (d < -half - kRotationTolerance_rad || d >= half - kRotationTolerance_rad ||
        !state_.ring[j].centre_body_m)
      continue;
    sum += *state_.ring[j].centre_body_m;
    ++n;
  }
  p.centre_body_m = sum / static_cast<double>(n);  // n >= 1: ping k itself
  return p;
}

std::size_t CentreSmoother::add(const SectionPing& ping) {
  constexpr std::size_t kCap = CentreSmootherState::kCapacity;
  std::size_t ready = 0;
  if (state_.count == kCap) {  // full: the oldest goes now, whatever it has seen (a stalled head)
    if (state_.emitted == 0) {
      out_[ready++] = smoothed(0);
      ++state_.emitted;
    }
    --state_.count;
    --state_.emitted;
  }
  if (state_.last_clock_rad)
    state_.cumulative_rad +=
        std::abs(std::remainder(ping.beam_clock_body_rad - *state_.last_clock_rad, kTwoPi));
  state_.last_clock_rad = ping.beam_clock_body_rad;
  state_.ring[state_.head] = ping;
  state_.rotation[state_.head] = state_.cumulative_rad;
  state_.head = (state_.head + 1) % kCap;
  ++state_.count;
  const double half = 0.5 * options_.window_rad;
  while (state_.emitted < state_.count &&
         state_.rotation[index(state_.emitted)] + half - kRotationTolerance_rad <= state_.cumulative_rad) {
    out_[ready++] = smoothed(state_.emitted);
    ++state_.emitted;
  }
  drop_old();
  return ready;
}

std::size_t CentreSmoother::finish() {
  std::size_t ready = 0;
  while (state_.emitted < state_.count) {
    out_[ready++] = smoothed(state_.emitted);
    ++state_.emitted;
  }
  state_.count = state_.emitted = 0;
  return ready;
}

// Emitted pings older than half a window before the oldest one still to come are no longer needed.
void CentreSmoother::drop_old() {
  const double half = 0.5 * options_.window_rad;
  const double keep_from = state_.emitted < state_.count ? state_.rotation[index(state_.emitted)] - half
                                                         : state_.cumulative_rad - half;
  while (state_.emitted > 0 && state_.rotation[index(0)] < keep_from - kRotationTolerance_rad) {
    --state_.count;
    --state_.emitted;
  }
}

}  // namespace pipescan::core
