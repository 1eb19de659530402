#pragma once
// The released code's smoothing and edge-enhancement stages, computed lazily block by block so a
// detector can stop at the first peak. Bit-exact with scipy/numpy float64 (see numpy_emulation.h):
// the smoothing runs in float with a certified margin and falls back to scipy's exact float64 sum
// near an integer; the edge response is exact integer arithmetic, D[k] = (L - 1) * d[k] (computed
// in float, vectorised: every partial sum is an integer below 2^24, so exact in any order), with
// numpy's float64 value recomputed only where a tie or the threshold makes rounding matter.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include "pipescan/core/sonar/paper_detector.h"
#include "pipescan/core/sonar/peak_finder.h"

namespace pipescan::core::detail {

class EdgeStage {
 public:
  EdgeStage(const PaperDetectorOptions& options, std::size_t capacity_samples);

  // Starts a profile (the full intensity span; n0 is dropped here). Grows buffers if needed and
  // returns true when it had to.
  bool begin(std::span<const std::uint8_t> intensity);

  std::size_t smoothed_size() const { return t_; }  // N - n0
  std::size_t edge_size() const { return m_; }      // N - n0 - L + 1 (0 if shorter)

  // Makes D[0, k_end) available (clipped to edge_size()); returns how many are available.
  std::size_t ensure_edge(std::size_t k_end);
  // Makes g[0, i_end) available.
  void ensure_smoothed(std::size_t i_end);

  std::int32_t edge_scaled(std::size_t k) const { return d_[k]; }  // D[k] = (L-1) d[k], unrectified
  std::int32_t smoothed(std::size_t i) const { return g_[i]; }
  // numpy's float64 value of the rectified d[k] (needs g[k, k+L) available).
  double numpy_edge(std::size_t k) const;

  // The paper's k*: first find_peaks peak of the rectified d with d >= tau, computing only as far
  // as needed.
  std::optional<PeakPlateau> first_peak();

  // numpy-exact d[k] >= tau (needs D[k] available).
  bool passes_threshold(std::size_t k) const;

  // Largest possible rectified d (a full-scale step, 255 times the positive weights).
  double max_edge() const { return max_edge_; }

  std::size_t exact_smoothing_samples() const { return exact_samples_; }
  std::size_t tie_resolutions() const { return ties_; }
  std::size_t capacity() const { return capacity_; }

 private:
  void reserve(std::size_t samples);
  void smooth_block(std::size_t a, std::size_t b);
  double exact_smoothed(std::size_t i) const;
  std::optional<PeakPlateau> resolve_run(std::size_t s, std::size_t t);

  int n0_;
  int window_;
  int radius_;
  double tau_;
  double tau_scaled_;     // tau * (L - 1)
  std::int32_t thr_low_;  // smallest D that can pass tau
  double max_edge_ = 0.0;

  std::vector<double> weights_;   // scipy's Gaussian weights w[0..r] (centre first), float64
  std::vector<float> weights_f_;  // the same in float for the fast path
  std::vector<double> ramp_rev_;  // numpy's linspace(1, -1, L), reversed (what convolve uses)

  std::size_t capacity_ = 0;
  std::vector<float> xf_;         // input as float, 'nearest'-padded by r each side
  std::vector<std::int32_t> g_;   // smoothed, uint8 values
  std::vector<float> gf_;         // the same as float, for the edge response
  std::vector<float> edge_taps_;  // 2 j - (L - 1) for j = 0 .. L/2 - 1: D's weights on g[k + j]
  std::vector<std::int32_t> d_;   // D = (L - 1) * d, unrectified
  std::vector<double> scratch_;   // numpy values for a tie run

  std::span<const std::uint8_t> x_;  // the profile after n0
  std::size_t t_ = 0;
  std::size_t m_ = 0;
  std::size_t converted_ = 0;  // xf_ filled up to here
  std::size_t smoothed_ = 0;   // g_ filled up to here
  std::size_t edged_ = 0;      // d_ filled up to here
  std::size_t exact_samples_ = 0;
  std::size_t ties_ = 0;
};

}  // namespace pipescan::core::detail
