#pragma once
// The paper's range detector (paper: "Sonar Range Estimation", steps 1-4), bit-exact with the
// authors' released Python (bluerobotics_sonar utils.py): drop n0 bins, scipy gaussian_filter1d
// (mode 'nearest', truncate 4) into uint8 (truncated), numpy convolve 'valid' with the ramp
// +1 -> -1 (rising edges positive), negatives set to 0, first find_peaks peak >= tau, then the
// bin mapping. NoReturn when no peak passes; BadProfile per ProfileFault. Not thread-safe (owns
// scratch buffers); allocation-free per profile up to capacity_samples. Differences: none in the
// default mapping; BinMapping::EdgeCentre moves the range onto the edge (docs/range-extraction.md).
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "pipescan/core/sonar/bin_mapping.h"
#include "pipescan/core/sonar/range_detection.h"
#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core {

namespace detail {
class EdgeStage;
}

struct PaperDetectorOptions {
  // n0: samples dropped at the start of each profile (transducer ring-down, near-field saturation).
  // The released node uses 20 (3 cm at 1.5 mm/bin). Raise it if the first peak keeps landing on the
  // sonar's own ring-down; every wall nearer than n0 + L bins is lost. >= 0.
  int first_bin = 20;
  // sigma: standard deviation of the Gaussian smoothing (bins); released value 3. Higher rejects
  // more speckle and blurs the edge (the peak moves little, it gets lower). > 0.
  double gaussian_sigma_bins = 3.0;
  // scipy's `truncate`: the kernel radius is int(truncate * sigma + 0.5) bins (12 by default).
  // Keep 4 for parity with the released code. > 0, radius <= 64.
  double gaussian_truncate = 4.0;
  // L: length of the ramp kernel W that tapers linearly from +1 to -1 (bins); released value 15.
  // Longer kernels respond to slower rises and put the published range further past the edge.
  // 2..255.
  int edge_window_bins = 15;
  // tau: the first local maximum of the rectified edge response d at or above this is the wall.
  // Units: intensity counts x kernel weight; a clean step of height h gives about 4 h for L = 15,
  // so 150 is a rise of about 38 counts. Released value 150 (history 100, 50, 150). Lower finds
  // faint walls and more speckle. > 0.
  double edge_threshold = 150.0;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, PaperDetectorOptions& o) {
  v("first_bin", o.first_bin);
  v("gaussian_sigma_bins", o.gaussian_sigma_bins);
  v("gaussian_truncate", o.gaussian_truncate);
  v("edge_window_bins", o.edge_window_bins);
  v("edge_threshold", o.edge_threshold);
}

// Empty when valid; otherwise one "PaperDetectorOptions::field = value: rule" per broken rule.
std::vector<std::string> validate(const PaperDetectorOptions& options);

// Every intermediate signal of one profile, for tests and tools (allocates).
struct PaperStages {
  std::vector<std::uint8_t> smoothed;  // g: N - n0 samples, uint8 as scipy writes them
  std::vector<double> edge_response;   // d rectified, N - n0 - L + 1 samples, numpy's float64 values
  std::optional<PeakPlateau> peak;     // k* and its flat top, in edge-response indices
};

struct PaperDetectorDiagnostics {
  std::size_t capacity_samples = 0;         // longest profile the buffers hold without growing
  std::size_t buffer_growths = 0;           // times a longer profile forced a reallocation
  std::size_t profiles = 0;                 // detect() calls
  std::size_t exact_smoothing_samples = 0;  // smoothed samples redone in float64 near an integer
  std::size_t tie_resolutions = 0;          // flat runs of d resolved with numpy's float64 arithmetic
};

class PaperDetector {
 public:
  static constexpr std::size_t kDefaultCapacitySamples = 2048;

  // Throws std::invalid_argument when validate(options) is not empty. Preallocates for profiles of
  // up to capacity_samples samples.
  explicit PaperDetector(const PaperDetectorOptions& options = {},
                         std::size_t capacity_samples = kDefaultCapacitySamples);
  ~PaperDetector();
  PaperDetector(PaperDetector&&) noexcept;
  PaperDetector& operator=(PaperDetector&&) noexcept;

  // One profile in, one detection out. Stops at the first peak above tau (work grows with the
  // range of the wall, not the profile length). Allocates only if the profile is longer than any
  // before (counted in diagnostics().buffer_growths).
  RangeDetection detect(const SonarProfile& profile, BinMapping mapping = BinMapping::Published);

  // All stages over the whole profile (no early exit). Allocates; not for the hot path.
  PaperStages stages(std::span<const std::uint8_t> intensity);

  // Fewest samples a profile needs: n0 + L + 2 (three edge-response samples; ends are never peaks).
  std::size_t min_samples() const;
  const PaperDetectorOptions& options() const { return options_; }
  const PaperDetectorDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  PaperDetectorOptions options_;
  PaperDetectorDiagnostics diagnostics_;
  std::unique_ptr<detail::EdgeStage> stage_;
};

}  // namespace pipescan::core
