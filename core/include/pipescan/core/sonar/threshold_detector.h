#pragma once
// Baseline: the Blue Robotics ROS driver's detector, the first sample at or above a fixed
// intensity beyond a minimum range (the static-threshold approach the paper argues against).
// Ok: range of that sample (bin * range_step). NoReturn when no sample passes. Pure, no heap,
// thread-safe (const). Confidence: (sample - threshold) / (255 - threshold), 1 if threshold = 255.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "pipescan/core/sonar/range_detection.h"
#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core {

struct ThresholdDetectorOptions {
  // Intensity a sample must reach to count as the wall (0..255). The ROS driver uses 200. Lower
  // catches faint walls and more near-field clutter.
  int threshold = 200;
  // Samples nearer than this are ignored (m): ring-down. 0.03 m = the paper's n0 = 20 bins at
  // 1.5 mm/bin. >= 0.
  double min_range_m = 0.03;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, ThresholdDetectorOptions& o) {
  v("threshold", o.threshold);
  v("min_range_m", o.min_range_m);
}

std::vector<std::string> validate(const ThresholdDetectorOptions& options);  // empty = valid

class ThresholdDetector {
 public:
  explicit ThresholdDetector(const ThresholdDetectorOptions& options = {});  // throws if invalid
  RangeDetection detect(const SonarProfile& profile) const;
  const ThresholdDetectorOptions& options() const { return options_; }

 private:
  ThresholdDetectorOptions options_;
};

}  // namespace pipescan::core
