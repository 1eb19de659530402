#include "pipescan/core/sonar/cwt_detector.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "pipescan/core/options_check.h"
#include "sonar/edge_stage.h"
#include "sonar/no_fma.h"
#include "sonar/profile_checks.h"

namespace pipescan::core {

namespace detail {

namespace {

// Outputs per register block of the convolution: 32 floats stay in registers (4 AVX or 8 SSE).
constexpr std::size_t kConvBlock = 32;
constexpr std::int32_t kNoRidge = -1;

// scipy.signal.ricker(points, a): A (1 - t^2/a^2) exp(-t^2 / (2 a^2)), t = i - (points - 1) / 2.
void ricker(std::size_t points, double a, float* out) {
  const double amp = 2.0 / (std::sqrt(3.0 * a) * std::pow(std::numbers::pi, 0.25));
  const double wsq = a * a;
  for (std::size_t i = 0; i < points; ++i) {
    const double t = static_cast<double>(i) - (static_cast<double>(points) - 1.0) / 2.0;
    const double xsq = t * t;
    out[i] = static_cast<float>(amp * (1.0 - xsq / wsq) * std::exp(-xsq / (2.0 * wsq)));
  }
}

// out[c] = sum_j k[j] x[c + h - j] for c in [0, n): scipy convolve(x, k, 'same'), x zero-padded.
// xp points at x[0] inside a buffer with >= points zeros before and after.
__attribute__((target_clones("avx2", "default"))) void convolve_same(const float* xp, std::size_t n,
                                                                     const float* k, std::size_t points,
                                                                     float* out) {
  const std::ptrdiff_t h = static_cast<std::ptrdiff_t>((points - 1) / 2);
  for (std::size_t c0 = 0; c0 < n; c0 += kConvBlock) {
    float acc[kConvBlock] = {};
    const float* base = xp + static_cast<std::ptrdiff_t>(c0) + h;
    for (std::size_t j = 0; j < points; ++j) {
      const float w = k[j];
      const float* x = base - static_cast<std::ptrdiff_t>(j);
      for (std::size_t u = 0; u < kConvBlock; ++u) acc[u] += w * x[u];
    }
    const std::size_t m = std::min(kConvBlock, n - c0);
    for (std::size_t u = 0; u < m; ++u) out[c0 + u] = acc[u];
  }
}

}  // namespace

struct Ridge {
  std::int32_t row = 0;     // row of the last point added
  std::int32_t col = 0;     // column of the last point added (scipy <= 1.17 reports this one)
  std::int32_t gap = 0;     // rows since the last point
  std::int32_t length = 0;  // points, duplicates in one row included
};

struct CwtWorkspace {
  std::size_t capacity = 0;
  std::size_t rows = 0;
  std::size_t pad = 0;                      // zeros either side of the signal
  std::vector<std::size_t> points;          // kernel length per row at capacity (10 a)
  std::vector<std::vector<float>> kernels;  // Ricker per row, 10 a taps
  std::vector<float> short_kernel;          // for signals shorter than 10 a
  std::vector<float> signal;                // zero-padded rectified d, float
  std::vector<float> cwt;                   // rows x capacity
  std::vector<std::int32_t> maxima;         // rows x (capacity / 2 + 1) columns
  std::vector<std::size_t> maxima_count;    // per row
  std::vector<Ridge> active;                // in scipy's list order
  std::vector<Ridge> done;
  std::vector<std::int32_t> col_owner;  // per column: first active ridge ending there
  std::vector<std::int32_t> candidates;
  std::vector<double> window;  // noise percentile scratch
  std::size_t n = 0;           // edge-response samples of the current profile

  void reserve(std::size_t samples, const std::vector<double>& widths) {
    capacity = samples;
    rows = widths.size();
    points.resize(rows);
    kernels.resize(rows);
    std::size_t longest = 0;
    for (std::size_t i = 0; i < rows; ++i) {
      points[i] = static_cast<std::size_t>(std::lround(10.0 * widths[i]));
      kernels[i].assign(points[i], 0.0f);
      ricker(points[i], widths[i], kernels[i].data());
      longest = std::max(longest, points[i]);
    }
    pad = longest + kConvBlock;
    short_kernel.assign(std::max(longest, samples) + 1, 0.0f);
    signal.assign(samples + 2 * pad, 0.0f);
    cwt.assign(rows * (samples + kConvBlock), 0.0f);
    const std::size_t per_row = samples / 2 + 1;
    maxima.assign(rows * per_row, 0);
    maxima_count.assign(rows, 0);
    active.reserve(rows * per_row);
    done.reserve(rows * per_row);
    col_owner.assign(samples + 1, kNoRidge);
    candidates.reserve(rows * per_row);
    window.assign(samples + 1, 0.0);
  }

  float* row(std::size_t i) { return cwt.data() + i * (capacity + kConvBlock); }
  const float* row(std::size_t i) const { return cwt.data() + i * (capacity + kConvBlock); }
  std::int32_t* row_maxima(std::size_t i) { return maxima.data() + i * (capacity / 2 + 1); }
};

}  // namespace detail

std::vector<std::string> validate(const CwtDetectorOptions& o) {
  detail::OptionsCheck check("CwtDetectorOptions");
  check.rule("widths_bins", o.widths_bins.size(), !o.widths_bins.empty() && o.widths_bins.size() <= 32,
             "1 to 32 widths");
  for (std::size_t i = 0; i < o.widths_bins.size(); ++i) {
    const double w = o.widths_bins[i];
    check.rule("widths_bins", w, std::isfinite(w) && w >= 1.0 && w <= 100.0 && w == std::floor(w),
               "whole numbers in [1, 100]");
    if (i > 0) {
      check.rule("widths_bins", w, w > o.widths_bins[i - 1], "strictly increasing");
    }
  }
  check.rule("max_distance_factor", o.max_distance_factor,
             std::isfinite(o.max_distance_factor) && o.max_distance_factor >= 0.0, ">= 0");
  check.rule("gap_threshold", o.gap_threshold, std::isfinite(o.gap_threshold) && o.gap_threshold >= 0.0,
             ">= 0");
  check.rule("min_length", o.min_length, o.min_length >= 1, ">= 1");
  check.rule("min_snr", o.min_snr, std::isfinite(o.min_snr) && o.min_snr >= 0.0, ">= 0");
  check.rule("noise_percentile", o.noise_percentile, o.noise_percentile >= 0.0 && o.noise_percentile <= 100.0,
             "in [0, 100]");
  check.rule("window_size_bins", o.window_size_bins, o.window_size_bins >= 0, ">= 0 (0 = ceil(n / 20))");
  return check.messages();
}

CwtDetector::CwtDetector(const CwtDetectorOptions& options, const PaperDetectorOptions& edge,
                         std::size_t capacity_samples)
    : options_(options), edge_options_(edge) {
  std::vector<std::string> errors = validate(options);
  const std::vector<std::string> edge_errors = validate(edge);
  errors.insert(errors.end(), edge_errors.begin(), edge_errors.end());
  detail::throw_if_invalid(errors);
  stage_ = std::make_unique<detail::EdgeStage>(edge, capacity_samples);
  work_ = std::make_unique<detail::CwtWorkspace>();
  work_->reserve(stage_->capacity(), options_.widths_bins);
  diagnostics_.capacity_samples = stage_->capacity();
}

CwtDetector::~CwtDetector() = default;
CwtDetector::CwtDetector(CwtDetector&&) noexcept = default;
CwtDetector& CwtDetector::operator=(CwtDetector&&) noexcept = default;

std::size_t CwtDetector::min_samples() const {
  return static_cast<std::size_t>(edge_options_.first_bin + edge_options_.edge_window_bins + 2);
}

namespace {

// scipy.stats.scoreatpercentile(values, p), interpolation 'fraction'.
double score_at_percentile(std::vector<double>& v, std::size_t n, double p) {
  const double idx = p / 100.0 * static_cast<double>(n - 1);
  const std::size_t i = static_cast<std::size_t>(idx);
  auto first = v.begin();
  std::nth_element(first, first + static_cast<std::ptrdiff_t>(i), first + static_cast<std::ptrdiff_t>(n));
  const double lo = v[i];
  if (static_cast<double>(i) == idx) return lo;
  const double hi =
      *std::min_element(first + static_cast<std::ptrdiff_t>(i) + 1, first + static_cast<std::ptrdiff_t>(n));
  const double wl = static_cast<double>(i + 1) - idx;
  const double wh = idx - static_cast<double>(i);
  return (detail::rounded_product(lo, wl) + detail::rounded_product(hi, wh)) / (wl + wh);
}

// A candidate's ridge: +k is active[k - 1], -k is done[k - 1].
const detail::Ridge& ridge_of(const detail::CwtWorkspace& w, std::int32_t cand) {
  return cand > 0 ? w.active[static_cast<std::size_t>(cand - 1)]
                  : w.done[static_cast<std::size_t>(-cand - 1)];
}

}  // namespace

RangeDetection CwtDetector::detect(const SonarProfile& profile, BinMapping mapping) {
  ++diagnostics_.profiles;
  detail::CwtWorkspace& w = *work_;
  w.n = 0;
  w.active.clear();
  w.done.clear();
  const ProfileFault fault = detail::check_profile(profile, min_samples());
  if (fault != ProfileFault::None) return detail::bad_profile(fault);
  if (stage_->begin(profile.intensity)) {
    ++diagnostics_.buffer_growths;
    w.reserve(stage_->capacity(), options_.widths_bins);
  }
  diagnostics_.capacity_samples = stage_->capacity();
  const std::size_t n = stage_->edge_size();
  stage_->ensure_edge(n);
  w.n = n;

  const float* x = rectify_edge(n);
  const std::optional<std::size_t> top_row = transform(x, n);
  if (!top_row) return RangeDetection{};
  trace_ridges(*top_row, n);
  diagnostics_.last_ridges = w.active.size() + w.done.size();
  collect_candidates();
  return select_peak(profile, mapping, n);
}

// The rectified edge response, zero-padded (scipy convolve 'same' pads with zeros).
const float* CwtDetector::rectify_edge(std::size_t n) {
  detail::CwtWorkspace& w = *work_;
  const float inv = 1.0f / static_cast<float>(edge_options_.edge_window_bins - 1);
  float* x = w.signal.data() + w.pad;
  for (std::size_t c = 0; c < n; ++c) {
    x[c] = static_cast<float>(std::max(stage_->edge_scaled(c), std::int32_t{0})) * inv;
  }
  std::fill(x + n, x + n + w.pad, 0.0f);
  return x;
}

// CWT rows and their strict relative maxima (argrelmax, mode 'clip': ends never qualify).
std::optional<std::size_t> CwtDetector::transform(const float* x, std::size_t n) {
  detail::CwtWorkspace& w = *work_;
  std::optional<std::size_t> top_row_with_max;
  for (std::size_t i = 0; i < w.rows; ++i) {
    const float* kernel = w.kernels[i].data();
    std::size_t points = w.points[i];
    if (points > n) {  // scipy: N = min(10 a, len(data))
      points = n;
      detail::ricker(points, options_.widths_bins[i], w.short_kernel.data());
      kernel = w.short_kernel.data();
    }
    float* row = w.row(i);
    detail::convolve_same(x, n, kernel, points, row);
    std::int32_t* maxima = w.row_maxima(i);
    std::size_t count = 0;
    for (std::size_t c = 1; c + 1 < n; ++c) {
      if (row[c] > row[c - 1] && row[c] > row[c + 1]) maxima[count++] = static_cast<std::int32_t>(c);
    }
    w.maxima_count[i] = count;
    if (count > 0) top_row_with_max = i;
  }
  return top_row_with_max;
}

// Ridge lines (scipy _identify_ridge_lines): start at the largest-scale row with maxima, walk
// down; each maximum joins the active ridge whose last column is nearest (first in list order on
// ties) if within max_distances[row], else starts a ridge; ridges idle > gap_thresh rows retire.
void CwtDetector::trace_ridges(std::size_t top_row, std::size_t n) {
  detail::CwtWorkspace& w = *work_;
  const std::int32_t* m = w.row_maxima(top_row);
  for (std::size_t q = 0; q < w.maxima_count[top_row]; ++q) {
    w.active.push_back({static_cast<std::int32_t>(top_row), m[q], 0, 1});
  }
  for (std::size_t ri = top_row; ri-- > 0;) extend_ridges(ri, n);
}

void CwtDetector::extend_ridges(std::size_t ri, std::size_t n) {
  detail::CwtWorkspace& w = *work_;
  const std::int32_t row = static_cast<std::int32_t>(ri);
  const std::size_t snapshot = w.active.size();
  for (std::size_t a = 0; a < snapshot; ++a) {
    ++w.active[a].gap;
    std::int32_t& owner = w.col_owner[static_cast<std::size_t>(w.active[a].col)];
    if (owner == detail::kNoRidge) owner = static_cast<std::int32_t>(a);
  }
  const double max_distance = options_.max_distance_factor * options_.widths_bins[ri];
  const std::int32_t reach = static_cast<std::int32_t>(std::floor(max_distance));
  const std::int32_t* m = w.row_maxima(ri);
  const std::int32_t last_col = static_cast<std::int32_t>(n) - 1;
  for (std::size_t q = 0; q < w.maxima_count[ri]; ++q) {
    const std::int32_t col = m[q];
    std::int32_t chosen = detail::kNoRidge;
    for (std::int32_t dist = 0; dist <= reach && chosen == detail::kNoRidge; ++dist) {
      const std::int32_t lo = col - dist;
      const std::int32_t hi = col + dist;
      const std::int32_t a = lo >= 0 ? w.col_owner[static_cast<std::size_t>(lo)] : detail::kNoRidge;
      const std::int32_t b =
          hi <= last_col && dist > 0 ? w.col_owner[static_cast<std::size_t>(hi)] : detail::kNoRidge;
      if (a != detail::kNoRidge && b != detail::kNoRidge) {
        chosen = std::min(a, b);
      } else {
        chosen = a != detail::kNoRidge ? a : b;
      }
    }
    if (chosen != detail::kNoRidge) {
      detail::Ridge& r = w.active[static_cast<std::size_t>(chosen)];
      r.row = row;
      r.col = col;
      r.gap = 0;
      ++r.length;
    } else {
      w.active.push_back({row, col, 0, 1});
    }
  }
  // The owners describe this row's snapshot only (ridges moved meanwhile): clear them all.
  std::fill(w.col_owner.begin(), w.col_owner.begin() + static_cast<std::ptrdiff_t>(n), detail::kNoRidge);
  std::size_t keep = 0;
  for (std::size_t a = 0; a < w.active.size(); ++a) {
    if (static_cast<double>(w.active[a].gap) > options_.gap_threshold) {
      w.done.push_back(w.active[a]);
    } else {
      w.active[keep++] = w.active[a];
    }
  }
  w.active.resize(keep);
}

// Filter (scipy _filter_ridge_lines): long enough ridges whose peak has d >= tau, by column.
void CwtDetector::collect_candidates() {
  detail::CwtWorkspace& w = *work_;
  w.candidates.clear();
  const auto consider = [&](const std::vector<detail::Ridge>& ridges, std::int32_t tag) {
    for (std::size_t a = 0; a < ridges.size(); ++a) {
      const detail::Ridge& r = ridges[a];
      if (r.length < options_.min_length) continue;
      if (!stage_->passes_threshold(static_cast<std::size_t>(r.col))) continue;
      w.candidates.push_back(tag * static_cast<std::int32_t>(a + 1));
    }
  };
  consider(w.active, 1);
  consider(w.done, -1);
  std::sort(w.candidates.begin(), w.candidates.end(),
            [&](std::int32_t a, std::int32_t b) { return ridge_of(w, a).col < ridge_of(w, b).col; });
}

// Select: the nearest candidate whose SNR passes.
RangeDetection CwtDetector::select_peak(const SonarProfile& profile, BinMapping mapping, std::size_t n) {
  detail::CwtWorkspace& w = *work_;
  const std::size_t ws = options_.window_size_bins > 0
                             ? static_cast<std::size_t>(options_.window_size_bins)
                             : static_cast<std::size_t>(std::ceil(static_cast<double>(n) / 20.0));
  const std::size_t half = ws / 2;
  const std::size_t odd = ws % 2;
  const float* row0 = w.row(0);
  for (const std::int32_t cand : w.candidates) {
    const detail::Ridge& r = ridge_of(w, cand);
    const std::size_t c = static_cast<std::size_t>(r.col);
    const std::size_t start = c >= half ? c - half : 0;
    const std::size_t end = std::min(c + half + odd, n);
    std::size_t count = 0;
    for (std::size_t q = start; q < end; ++q) w.window[count++] = row0[q];
    const double noise = score_at_percentile(w.window, count, options_.noise_percentile);
    const double snr = std::abs(static_cast<double>(w.row(static_cast<std::size_t>(r.row))[c]) / noise);
    if (snr < options_.min_snr) continue;  // NaN (0/0) passes, as in scipy
    const PeakPlateau peak{c, c, c};
    const MappedRange mapped =
        map_edge_peak(mapping, peak, edge_options_.first_bin, edge_options_.edge_window_bins, profile);
    RangeDetection out;
    out.status = RangeStatus::Ok;
    out.range_m = mapped.range_m;
    out.bin = mapped.bin;
    out.strength = static_cast<double>(stage_->edge_scaled(c)) / (edge_options_.edge_window_bins - 1);
    const double edge_conf =
        (out.strength - edge_options_.edge_threshold) / (stage_->max_edge() - edge_options_.edge_threshold);
    const double persistence = std::min(1.0, static_cast<double>(r.length) / static_cast<double>(w.rows));
    out.confidence = std::clamp(edge_conf * persistence, 0.0, 1.0);
    return out;
  }
  return RangeDetection{};
}

std::vector<std::size_t> CwtDetector::last_ridge_peaks() const {
  const detail::CwtWorkspace& w = *work_;
  std::vector<std::size_t> peaks;
  if (w.n == 0) return peaks;
  const std::size_t n = w.n;
  const std::size_t ws = options_.window_size_bins > 0
                             ? static_cast<std::size_t>(options_.window_size_bins)
                             : static_cast<std::size_t>(std::ceil(static_cast<double>(n) / 20.0));
  std::vector<double> window(n + 1);
  const float* row0 = w.row(0);
  const auto keep = [&](const detail::Ridge& r) {
    if (r.length < options_.min_length) return;
    const std::size_t c = static_cast<std::size_t>(r.col);
    const std::size_t start = c >= ws / 2 ? c - ws / 2 : 0;
    const std::size_t end = std::min(c + ws / 2 + ws % 2, n);
    std::size_t count = 0;
    for (std::size_t q = start; q < end; ++q) window[count++] = row0[q];
    const double noise = score_at_percentile(window, count, options_.noise_percentile);
    const double snr = std::abs(static_cast<double>(w.row(static_cast<std::size_t>(r.row))[c]) / noise);
    if (!(snr < options_.min_snr)) peaks.push_back(c);
  };
  for (const detail::Ridge& r : w.active) keep(r);
  for (const detail::Ridge& r : w.done) keep(r);
  std::sort(peaks.begin(), peaks.end());
  return peaks;
}

}  // namespace pipescan::core
