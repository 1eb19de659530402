#pragma once
// The paper's "peak detection following Du et al. 2006": the continuous-wavelet (Ricker) peak
// detector of scipy.signal.find_peaks_cwt (scipy 1.10 semantics: ridge lines from the largest
// scale down, max_distances, gap_thresh, min_length, SNR against the noise_perc percentile of the
// smallest-scale row), run on the rectified edge response d of the paper's stages (n0, sigma, L
// from PaperDetectorOptions); the wall is the nearest ridge peak with d >= tau. NoReturn when none
// passes. Not thread-safe (scratch buffers); no allocation per profile up to capacity_samples.
// Differs from scipy: CWT in float (scipy float64, FFT or direct), results equal but for ties.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/sonar/bin_mapping.h"
#include "pipescan/core/sonar/paper_detector.h"
#include "pipescan/core/sonar/range_detection.h"
#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core {

namespace detail {
class EdgeStage;
struct CwtWorkspace;
}  // namespace detail

struct CwtDetectorOptions {
  // Ricker widths a (bins), increasing, whole numbers (scipy's kernel is asymmetric when 10 a is
  // not whole). Kernel length 10 a. The edge response of a Ping360 wall echo (a few to ~20 bins,
  // widened by the L = 15 ramp) is 10-30 bins wide: widths 2..16 bracket it. More or wider widths
  // cost linearly (16 is 160 taps).
  std::vector<double> widths_bins = {2.0, 4.0, 8.0, 16.0};
  // max_distances = factor * width: how far (bins) a ridge may move between adjacent scales.
  // scipy's default widths / 4.
  double max_distance_factor = 0.25;
  // gap_thresh: rows a ridge may go without a maximum before it ends. scipy's default is
  // ceil(widths[0]) = 2 for the default widths. >= 0.
  double gap_threshold = 2.0;
  // min_length: points a ridge needs. scipy's default ceil(rows / 4) is 1 for four widths, which
  // lets single-scale speckle through; 2 asks for two scales. >= 1.
  int min_length = 2;
  // min_snr: |CWT at the ridge's smallest-scale point| / noise floor. scipy's default 1. A zero
  // noise floor passes (as in scipy: inf, or NaN which compares false). >= 0.
  double min_snr = 1.0;
  // noise_perc: percentile of the smallest-scale row, in a window around the peak, taken as the
  // noise floor. scipy's default 10. In [0, 100].
  double noise_percentile = 10.0;
  // window_size: that window (bins); 0 = scipy's default ceil(n / 20) for n edge-response samples.
  int window_size_bins = 0;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, CwtDetectorOptions& o) {
  v("widths_bins", o.widths_bins);
  v("max_distance_factor", o.max_distance_factor);
  v("gap_threshold", o.gap_threshold);
  v("min_length", o.min_length);
  v("min_snr", o.min_snr);
  v("noise_percentile", o.noise_percentile);
  v("window_size_bins", o.window_size_bins);
}

std::vector<std::string> validate(const CwtDetectorOptions& options);  // empty = valid

struct CwtDetectorDiagnostics {
  std::size_t capacity_samples = 0;  // longest profile the buffers hold without growing
  std::size_t buffer_growths = 0;    // times a longer profile forced a reallocation
  std::size_t profiles = 0;          // detect() calls
  std::size_t last_ridges = 0;       // ridge lines in the last profile
};

class CwtDetector {
 public:
  static constexpr std::size_t kDefaultCapacitySamples = 2048;

  // edge: n0, sigma, L of the edge response and tau for the final selection. Throws
  // std::invalid_argument when either options struct is invalid.
  explicit CwtDetector(const CwtDetectorOptions& options = {}, const PaperDetectorOptions& edge = {},
                       std::size_t capacity_samples = kDefaultCapacitySamples);
  ~CwtDetector();
  CwtDetector(CwtDetector&&) noexcept;
  CwtDetector& operator=(CwtDetector&&) noexcept;

  // Confidence: the paper detector's edge confidence at the peak times the ridge's persistence
  // (points / widths, at most 1).
  RangeDetection detect(const SonarProfile& profile, BinMapping mapping = BinMapping::Published);

  // Every ridge peak scipy.signal.find_peaks_cwt would report on the edge response of the last
  // detect(), in increasing order (for tests and tools; allocates).
  std::vector<std::size_t> last_ridge_peaks() const;

  std::size_t min_samples() const;
  const CwtDetectorOptions& options() const { return options_; }
  const CwtDetectorDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  // detect()'s steps, in order, on the workspace; n edge-response samples.
  const float* rectify_edge(std::size_t n);  // the padded signal x
  // CWT rows and their maxima; returns the largest-scale row with maxima (nullopt: none has).
  std::optional<std::size_t> transform(const float* x, std::size_t n);
  void trace_ridges(std::size_t top_row, std::size_t n);
  void extend_ridges(std::size_t row, std::size_t n);  // one row down from row + 1
  void collect_candidates();
  RangeDetection select_peak(const SonarProfile& profile, BinMapping mapping, std::size_t n);

  CwtDetectorOptions options_;
  PaperDetectorOptions edge_options_;
  CwtDetectorDiagnostics diagnostics_;
  std::unique_ptr<detail::EdgeStage> stage_;
  std::unique_ptr<detail::CwtWorkspace> work_;
};

}  // namespace pipescan::core
