#pragma once
// Offline centre for the sections: each ping's centre-track value replaced by the mean of the track
// over one head turn centred on it (docs/inspection.md, "End-to-end evaluation").
// A turn's boxcar cancels everything that repeats with the sweep (the wall's shape the single-point
// updates pull into the track) and passes the vehicle's slower motion. Pings come out half a turn
// late, in order; finish() flushes the rest. Fixed capacity, allocation-free, not thread-safe.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/inspect/section_builder.h"

namespace pipescan::core {

struct CentreSmootherOptions {
  // Head rotation the mean spans, rad: one turn (2 pi) cancels every harmonic of the sweep. 0 = off:
  // each ping keeps its own (causal) centre, as the live module has it. Off by default: a turn sizes
  // ovals right but smears the vehicle's own motion into false flags (docs/inspection.md). [0, 2 pi].
  double window_rad = 0.0;
};
std::vector<std::string> validate(const CentreSmootherOptions& options);  // empty = valid

template <class V>
void visit_fields(V& v, CentreSmootherOptions& o) {
  v("window_rad", o.window_rad);
}

// Everything the smoother remembers: the pings not yet emitted and the half turn before them.
struct CentreSmootherState {
  static constexpr std::size_t kCapacity = SectionBuilderOptions::kMaxPings;  // > a turn at 1 grad steps
  std::array<SectionPing, kCapacity> ring{};
  std::array<double, kCapacity> rotation{};  // cumulative head rotation at each ping
  std::size_t head = 0, count = 0;           // ring[head - count .. head - 1], oldest first
  std::size_t emitted = 0;                   // of those, the oldest `emitted` are already out
  double cumulative_rad = 0.0;
  std::optional<double> last_clock_rad;
};

class CentreSmoother {
 public:
  explicit CentreSmoother(const CentreSmootherOptions& options = {});  // throws std::invalid_argument
  // Adds a ping; returns how many pings are ready (read them with ready(k), k < the count).
  std::size_t add(const SectionPing& ping);
  // After the last ping: every ping not yet out, its mean over what there is.
  std::size_t finish();
  const SectionPing& ready(std::size_t k) const { return out_[k]; }

  const CentreSmootherState& state() const { return state_; }
  void restore(const CentreSmootherState& state) { state_ = state; }

 private:
  std::size_t index(std::size_t k) const;  // ring position of the k-th oldest ping
  SectionPing smoothed(std::size_t k) const;
  void drop_old();
  CentreSmootherOptions options_;
  CentreSmootherState state_;
  std::array<SectionPing, CentreSmootherState::kCapacity> out_{};
};

}  // namespace pipescan::core
