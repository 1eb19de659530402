#pragma once
// Checks shared by every detector before it looks for a wall (see ProfileFault).
#include <cstddef>

#include "pipescan/core/sonar/range_detection.h"
#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core::detail {

// ProfileFault::None when the profile is usable by a detector that needs min_samples samples.
ProfileFault check_profile(const SonarProfile& profile, std::size_t min_samples);

inline RangeDetection bad_profile(ProfileFault fault) {
  RangeDetection out;
  out.status = RangeStatus::BadProfile;
  out.fault = fault;
  return out;
}

// Ok at sample i of the profile (the baselines: no bin mapping, range = i * range_step).
inline RangeDetection detection_at_sample(const SonarProfile& profile, std::size_t i, double confidence) {
  RangeDetection out;
  out.status = RangeStatus::Ok;
  out.bin = static_cast<double>(i);
  out.range_m = profile.sample_range_m(static_cast<double>(i));
  out.strength = profile.intensity[i];
  out.confidence = confidence < 0.0 ? 0.0 : (confidence > 1.0 ? 1.0 : confidence);
  return out;
}

// First sample at or beyond min_range_m (ceil(min_range_m / range_step)), at most the sample count.
std::size_t first_sample_at(const SonarProfile& profile, double min_range_m);

}  // namespace pipescan::core::detail
