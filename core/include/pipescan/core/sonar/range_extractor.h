#pragma once
// One profile in, one wall range out: the selected detector (paper, cwt, threshold, strongest),
// the bin mapping, then the scalar Kalman filter over successive pings (paper: "Sonar Range
// Estimation", steps 1-5). Invalid pings (NoReturn, BadProfile) skip the filter, as released.
// Not thread-safe; no allocation per profile up to capacity_samples (diagnostics count growths).
// Reads no clock. Differs from the paper only where options say so (mapping, detector).
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "pipescan/core/sonar/bin_mapping.h"
#include "pipescan/core/sonar/cwt_detector.h"
#include "pipescan/core/sonar/first_return_detector.h"
#include "pipescan/core/sonar/paper_detector.h"
#include "pipescan/core/sonar/range_detection.h"
#include "pipescan/core/sonar/range_filter.h"
#include "pipescan/core/sonar/sonar_profile.h"
#include "pipescan/core/sonar/strongest_detector.h"
#include "pipescan/core/sonar/threshold_detector.h"

namespace pipescan::core {

enum class Detector { Paper, Cwt, Threshold, Strongest, FirstReturn };

inline constexpr Detector kAllDetectors[] = {Detector::Paper, Detector::Cwt, Detector::Threshold,
                                             Detector::Strongest, Detector::FirstReturn};

// "paper", "cwt", "threshold", "strongest", "first_return"
std::string_view to_string(Detector detector);
std::optional<Detector> parse_detector(std::string_view name);

struct RangeExtractorOptions {
  // Which detector finds the wall. first_return (ours, the default: the most accurate on every
  // simulated case, docs/range-extraction.md) = first return above a noise-adaptive threshold with a
  // sub-bin rising edge and a track over pings; paper = the released code (find_peaks on the edge
  // response); cwt = the paper text's Du et al. 2006 wavelet detector; threshold and strongest are
  // baselines.
  Detector detector = Detector::FirstReturn;
  // Where an edge-response peak puts the wall (paper and cwt only). published = the paper's
  // b* = n0 + k* + (L - 1), about 7 bins past the edge; edge_centre (default) = the rising edge
  // itself. published_pipeline_options() restores the paper's.
  BinMapping mapping = BinMapping::EdgeCentre;
  PaperDetectorOptions paper;  // also the edge stages of cwt
  CwtDetectorOptions cwt;
  ThresholdDetectorOptions threshold;
  StrongestDetectorOptions strongest;
  FirstReturnDetectorOptions first_return;
  RangeFilterOptions filter;
  // Run the Kalman filter over successive pings. Default off: the released filter is one filter
  // for all beam angles with a per-ping gain of 0.36, so in an off-centre pipe it drags each range
  // toward the previous angles' (+12 to +16 mm RMSE on the clean simulated cases). The published
  // pipeline (published_pipeline_options()) turns it on. Off: `filtered_range_m` = the raw range.
  bool filter_enabled = false;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, RangeExtractorOptions& o) {
  v("detector", o.detector);
  v("mapping", o.mapping);
  v("filter_enabled", o.filter_enabled);
  v.table("paper", o.paper);
  v.table("cwt", o.cwt);
  v.table("threshold", o.threshold);
  v.table("strongest", o.strongest);
  v.table("first_return", o.first_return);
  v.table("filter", o.filter);
}

// The paper's pipeline exactly as released: detector paper, published mapping, Kalman filter on
// with the released R, Q, x0, P0 (what `pipescan ranges --method paper` runs).
RangeExtractorOptions published_pipeline_options();

std::vector<std::string> validate(const RangeExtractorOptions& options);  // empty = valid

struct RangeEstimate {
  RangeDetection detection;                // this ping's raw detection
  std::optional<double> filtered_range_m;  // after the filter; empty when the ping had no range
};

struct RangeExtractorDiagnostics {
  std::size_t profiles = 0;
  std::size_t ok = 0;
  std::size_t no_return = 0;
  std::size_t bad_profile = 0;
  std::size_t capacity_samples = 0;  // longest profile the buffers hold without growing
  std::size_t buffer_growths = 0;    // reallocations because a longer profile came
};

// Everything the extractor remembers between pings: the range filter and first_return's track (the
// other detectors keep nothing). state() and restore() for playback seeks.
struct RangeExtractorState {
  RangeFilterState filter;
  FirstReturnDetectorState first_return;
};

// What the viewer's A-scan overlays on one profile under the extractor's detector (allocates). Levels
// are counts per sample from `start`; the edge response (paper, cwt) has its own units and start.
struct DetectorStages {
  std::size_t start = 0;
  std::vector<double> smoothed, floor, threshold, strong;  // empty where the detector has none
  std::size_t response_start = 0;
  std::vector<double> response;
  double response_threshold = 0.0;
  std::vector<double> candidate_bins;  // first_return's candidates
};

class RangeExtractor {
 public:
  static constexpr std::size_t kDefaultCapacitySamples = 2048;

  // Throws std::invalid_argument listing every broken rule of validate(options).
  explicit RangeExtractor(const RangeExtractorOptions& options = {},
                          std::size_t capacity_samples = kDefaultCapacitySamples);

  RangeEstimate process(const SonarProfile& profile);

  // The stages of this profile's detection; the filter and the track are not touched.
  DetectorStages stages(const SonarProfile& profile);
  void reset();  // the filter (and first_return's track) back to the initial state; counters kept
  RangeFilterState filter_state() const { return filter_.state(); }
  void restore_filter(const RangeFilterState& state) { filter_.restore(state); }
  RangeExtractorState state() const;
  void restore(const RangeExtractorState& state);

  const RangeExtractorOptions& options() const { return options_; }
  RangeExtractorDiagnostics diagnostics() const;

 private:
  RangeExtractorOptions options_;
  std::variant<PaperDetector, CwtDetector, ThresholdDetector, StrongestDetector, FirstReturnDetector>
      detector_;
  RangeFilter filter_;
  RangeExtractorDiagnostics diagnostics_;
};

}  // namespace pipescan::core
