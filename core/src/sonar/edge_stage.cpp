#include "sonar/edge_stage.h"

#include <algorithm>
#include <cmath>

#include "sonar/no_fma.h"
#include "sonar/numpy_emulation.h"

namespace pipescan::core::detail {

namespace {

// Outputs per smoothing block. Fixed so the inner loops have a constant trip count and vectorise;
// small enough that the early exit wastes little past the first peak.
constexpr std::size_t kBlock = 64;

// The float sum differs from scipy's float64 sum by < 2.5e-4 for inputs <= 255 and <= 129 taps
// (accumulated float rounding plus the weights' float rounding); a fractional part this far from
// 0 and 1 truncates the same in both. Nearer, the sample is redone in float64.
constexpr float kTruncationMargin = 1e-3f;

// |D - tau (L-1)| below this: the integer comparison cannot settle d >= tau, ask numpy's value.
constexpr double kThresholdSlack = 1e-6;

// The float sum f, truncated to v, is too near an integer to be sure scipy's float64 sum truncates
// to v too (f == 0 only when every tap is 0, and then scipy's sum is exactly 0 as well).
inline bool too_near_integer(float f, std::int32_t v) {
  const float frac = f - static_cast<float>(v);
  return (frac < kTruncationMargin || frac > 1.0f - kTruncationMargin) && f != 0.0f;
}

// acc[i] = sum_j w[|j|] centre[i + j], j = -r..r, in float: the fast path of the smoothing. Any
// summation order or FMA is fine here (the margin covers it); only the fallback must match scipy.
// Then truncated to int (g, and g as float); returns whether any output is too_near_integer.
__attribute__((target_clones("avx512f", "avx2", "default"))) int gaussian_block_float(
    const float* centre, const float* w, std::size_t r, float* acc, std::int32_t* g, float* gf) {
  const float w0 = w[0];
  for (std::size_t i = 0; i < kBlock; ++i) acc[i] = centre[i] * w0;
  for (std::size_t j = 1; j <= r; ++j) {
    const float wj = w[j];
    const float* lo = centre - j;
    const float* hi = centre + j;
    for (std::size_t i = 0; i < kBlock; ++i) acc[i] += (lo[i] + hi[i]) * wj;
  }
  int near_integer = 0;
  for (std::size_t i = 0; i < kBlock; ++i) {
    const std::int32_t v = static_cast<std::int32_t>(acc[i]);
    g[i] = v;
    gf[i] = static_cast<float>(v);
    near_integer |= static_cast<int>(too_near_integer(acc[i], v));
  }
  return near_integer;
}

// dst[i] = src[i] as float for i < n.
__attribute__((target_clones("avx512f", "avx2", "default"))) void widen(const std::uint8_t* src, float* dst,
                                                                        std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) dst[i] = static_cast<float>(src[i]);
}

// acc[i] = sum_j taps[j] (g[i + j] - g[i + L - 1 - j]), j < L / 2: D = sum_m (2 m - (L - 1)) g[i + m]
// with the antisymmetric weights paired (the middle one of an odd L is 0). Exact in float: the g
// are integers 0..255 and every partial sum an integer below 2^24 (|D| <= 255 * L^2 / 2 for L <=
// 255), so any order or FMA gives the integer.
__attribute__((target_clones("avx512f", "avx2", "default"))) void edge_block_float(const float* g,
                                                                                   const float* taps,
                                                                                   std::size_t window,
                                                                                   std::int32_t* d) {
  float acc[kBlock] = {};
  for (std::size_t j = 0; j < window / 2; ++j) {
    const float c = taps[j];
    const float* lo = g + j;
    const float* hi = g + (window - 1 - j);
    for (std::size_t i = 0; i < kBlock; ++i) acc[i] += c * (lo[i] - hi[i]);
  }
  for (std::size_t i = 0; i < kBlock; ++i) d[i] = static_cast<std::int32_t>(acc[i]);
}

}  // namespace

EdgeStage::EdgeStage(const PaperDetectorOptions& options, std::size_t capacity_samples)
    : n0_(options.first_bin),
      window_(options.edge_window_bins),
      radius_(scipy_gaussian_radius(options.gaussian_sigma_bins, options.gaussian_truncate)),
      tau_(options.edge_threshold),
      tau_scaled_(options.edge_threshold * (options.edge_window_bins - 1)),
      thr_low_(static_cast<std::int32_t>(std::ceil(tau_scaled_ - kThresholdSlack))),
      weights_(scipy_gaussian_half_weights(options.gaussian_sigma_bins, options.gaussian_truncate)),
      ramp_rev_(numpy_linspace_one_to_minus_one(options.edge_window_bins)) {
  thr_low_ = std::max<std::int32_t>(thr_low_, 1);
  weights_f_.assign(weights_.begin(), weights_.end());
  for (int j = 0; j < window_ / 2; ++j) edge_taps_.push_back(static_cast<float>(2 * j - (window_ - 1)));
  std::reverse(ramp_rev_.begin(), ramp_rev_.end());
  // Full scale for confidences: the response to a smoothed 0 -> 255 step, as this configuration
  // sees it (Gaussian blur spreads the step beyond the ramp, so it is below 255 x the positive
  // weights: 0.84 of it for the defaults).
  const std::size_t half = static_cast<std::size_t>(n0_ + 2 * radius_ + 2 * window_);
  const std::vector<std::uint8_t> step_profile = [&] {
    std::vector<std::uint8_t> v(2 * half, 0);
    std::fill(v.begin() + static_cast<std::ptrdiff_t>(half), v.end(), std::uint8_t{255});
    return v;
  }();
  reserve(std::max(capacity_samples, step_profile.size()));
  begin(step_profile);
  ensure_edge(m_);
  std::int32_t best = 1;
  for (std::size_t k = 0; k < m_; ++k) best = std::max(best, d_[k]);
  max_edge_ = static_cast<double>(best) / (window_ - 1);
  exact_samples_ = 0;
}

void EdgeStage::reserve(std::size_t samples) {
  capacity_ = samples;
  const std::size_t r = static_cast<std::size_t>(radius_);
  xf_.assign(samples + 2 * r + kBlock, 0.0f);
  g_.assign(samples + kBlock, 0);
  gf_.assign(samples + 2 * kBlock, 0.0f);
  d_.assign(samples + kBlock, 0);
  scratch_.assign(samples + 2, 0.0);
}

bool EdgeStage::begin(std::span<const std::uint8_t> intensity) {
  bool grew = false;
  if (intensity.size() > capacity_) {
    reserve(intensity.size());
    grew = true;
  }
  const std::size_t n0 = static_cast<std::size_t>(n0_);
  x_ = intensity.size() > n0 ? intensity.subspan(n0) : std::span<const std::uint8_t>{};
  t_ = x_.size();
  const std::size_t L = static_cast<std::size_t>(window_);
  m_ = t_ >= L ? t_ - L + 1 : 0;
  converted_ = 0;
  smoothed_ = 0;
  edged_ = 0;
  return grew;
}

void EdgeStage::smooth_block(std::size_t a, std::size_t b) {
  const std::size_t r = static_cast<std::size_t>(radius_);
  // 'nearest' padding: xf_[p] = x[clamp(p - r, 0, t - 1)].
  const std::size_t need = a + kBlock + 2 * r;
  std::size_t p = converted_;
  for (; p < std::min(need, r); ++p) xf_[p] = static_cast<float>(x_[0]);
  const std::size_t body_end = std::min(need, r + t_);
  if (p < body_end) {
    widen(x_.data() + (p - r), xf_.data() + p, body_end - p);
    p = body_end;
  }
  const float tail = static_cast<float>(x_[t_ - 1]);
  for (; p < need; ++p) xf_[p] = tail;
  converted_ = std::max(converted_, need);

  // Whole blocks, so the loops vectorise; outputs past b are overwritten by the next block.
  float acc[kBlock];
  std::int32_t* out = g_.data() + a;
  float* outf = gf_.data() + a;
  if (gaussian_block_float(xf_.data() + a + r, weights_f_.data(), r, acc, out, outf) != 0) {
    for (std::size_t i = 0; i < b - a; ++i) {
      if (too_near_integer(acc[i], out[i])) {
        out[i] = static_cast<std::int32_t>(exact_smoothed(a + i));
        outf[i] = static_cast<float>(out[i]);
        ++exact_samples_;
      }
    }
  }
}

double EdgeStage::exact_smoothed(std::size_t i) const {
  // scipy NI_Correlate1D, symmetric branch, on the 'nearest'-extended line, then a C cast.
  const auto at = [&](std::ptrdiff_t p) {
    const std::ptrdiff_t last = static_cast<std::ptrdiff_t>(t_) - 1;
    return static_cast<double>(x_[static_cast<std::size_t>(std::clamp<std::ptrdiff_t>(p, 0, last))]);
  };
  const std::ptrdiff_t c = static_cast<std::ptrdiff_t>(i);
  double t = rounded_product(at(c), weights_[0]);
  for (int j = radius_; j >= 1; --j) {
    t += rounded_product(at(c - j) + at(c + j), weights_[static_cast<std::size_t>(j)]);
  }
  return t;
}

void EdgeStage::ensure_smoothed(std::size_t i_end) {
  i_end = std::min(i_end, t_);
  while (smoothed_ < i_end) {
    const std::size_t a = smoothed_;
    const std::size_t b = std::min(a + kBlock, t_);
    smooth_block(a, b);
    smoothed_ = b;
  }
}

std::size_t EdgeStage::ensure_edge(std::size_t k_end) {
  k_end = std::min(k_end, m_);
  if (edged_ >= k_end) return edged_;
  const std::size_t L = static_cast<std::size_t>(window_);
  // Round up to whole blocks: one call per block, not per sample.
  ensure_smoothed(std::min(t_, std::max(k_end, edged_ + kBlock) + L - 1));
  k_end = std::min(m_, std::max(k_end, std::min(smoothed_ + 1 - L, m_)));
  // D[k] = sum_m (2 (m - k) - (L - 1)) g[m] over [k, k + L): numpy's convolve with the flipped
  // ramp puts +1 on the far sample, so rising edges are positive. Whole blocks (d_ and gf_ have a
  // block of slack; outputs past k_end are overwritten when they are computed for real).
  for (std::size_t k = edged_; k < k_end; k += kBlock)
    edge_block_float(gf_.data() + k, edge_taps_.data(), L, d_.data() + k);
  edged_ = k_end;
  return edged_;
}

double EdgeStage::numpy_edge(std::size_t k) const {
  double sum = 0.0;
  for (int j = 0; j < window_; ++j) {
    sum += rounded_product(static_cast<double>(g_[k + static_cast<std::size_t>(j)]),
                           ramp_rev_[static_cast<std::size_t>(j)]);
  }
  return sum < 0.0 ? 0.0 : sum;
}

bool EdgeStage::passes_threshold(std::size_t k) const {
  const double scaled = static_cast<double>(d_[k]);
  if (scaled >= tau_scaled_ + kThresholdSlack) return true;
  if (scaled <= tau_scaled_ - kThresholdSlack) return false;
  return numpy_edge(k) >= tau_;
}

std::optional<PeakPlateau> EdgeStage::resolve_run(std::size_t s, std::size_t t) {
  // A flat run of equal D: numpy's float64 values may differ in the last ulp, which decides
  // whether and where find_peaks sees a peak. The neighbours differ by >= 1/(L-1), far more than
  // the rounding, so the run plus one neighbour each side settles it.
  ++ties_;
  const std::size_t lo = s == 0 ? 0 : s - 1;
  const std::size_t hi = std::min(t + 1, m_ - 1);
  const std::size_t n = hi - lo + 1;
  for (std::size_t q = 0; q < n; ++q) scratch_[q] = numpy_edge(lo + q);
  std::optional<PeakPlateau> found;
  for_each_peak<double>(std::span<const double>(scratch_.data(), n), tau_, [&](const PeakPlateau& p) {
    found = PeakPlateau{lo + p.left, lo + p.right, lo + p.peak};
    return false;
  });
  // A window that starts or ends inside the array is not an array end; the global rules hold
  // because lo and hi are either true ends or strict neighbours of the run.
  return found;
}

std::optional<PeakPlateau> EdgeStage::first_peak() {
  if (m_ < 3) return std::nullopt;
  const std::size_t last = m_ - 1;  // never a peak
  std::size_t avail = ensure_edge(kBlock);
  const auto need = [&](std::size_t k) {
    while (k >= avail) avail = ensure_edge(avail + kBlock);
  };
  std::size_t i = 1;
  while (i < last) {
    // Skip what cannot reach tau: a peak's whole flat top is >= thr_low_.
    for (;;) {
      const std::size_t lim = std::min(avail, last);
      const std::int32_t* d = d_.data();
      while (i < lim && d[i] < thr_low_) ++i;
      if (i < lim || lim == last) break;
      avail = ensure_edge(avail + kBlock);
    }
    if (i >= last) return std::nullopt;
    const std::int32_t v = d_[i];
    std::size_t s = i;
    while (s > 0 && d_[s - 1] == v) --s;
    std::size_t t = i;
    for (;;) {
      if (t + 1 > last) break;
      need(t + 1);
      if (d_[t + 1] != v) break;
      ++t;
    }
    if (s == t) {
      if (s >= 1 && s < last && d_[s - 1] < v && d_[s + 1] < v && passes_threshold(s)) {
        return PeakPlateau{s, s, s};
      }
    } else if (auto p = resolve_run(s, t)) {
      return p;
    }
    i = t + 1;
  }
  return std::nullopt;
}

}  // namespace pipescan::core::detail
