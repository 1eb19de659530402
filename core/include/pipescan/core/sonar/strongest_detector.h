#pragma once
// Baseline: the strongest return, the argmax of the intensity beyond a minimum range (the first
// of equal maxima). Ok: range of that sample (bin * range_step); NoReturn when the maximum is
// below min_intensity. Pure, no heap, thread-safe (const). Confidence: (max - mean) / (255 - mean)
// over the searched samples: how far the peak stands out of the profile's level.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pipescan/core/sonar/range_detection.h"
#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core {

struct StrongestDetectorOptions {
  // Samples nearer than this are ignored (m): ring-down, which is always the strongest return.
  // 0.03 m = the paper's n0 = 20 bins at 1.5 mm/bin. >= 0.
  double min_range_m = 0.03;
  // A maximum below this intensity is no wall (0..255). 1 accepts any non-zero return.
  int min_intensity = 1;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, StrongestDetectorOptions& o) {
  v("min_range_m", o.min_range_m);
  v("min_intensity", o.min_intensity);
}

std::vector<std::string> validate(const StrongestDetectorOptions& options);  // empty = valid

class StrongestDetector {
 public:
  explicit StrongestDetector(const StrongestDetectorOptions& options = {});  // throws if invalid
  RangeDetection detect(const SonarProfile& profile) const;
  const StrongestDetectorOptions& options() const { return options_; }

 private:
  StrongestDetectorOptions options_;
};

}  // namespace pipescan::core
