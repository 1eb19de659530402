#include "pipescan/core/sonar/threshold_detector.h"

#include <algorithm>
#include <cmath>

#include "pipescan/core/options_check.h"
#include "sonar/profile_checks.h"

namespace pipescan::core {

std::vector<std::string> validate(const ThresholdDetectorOptions& o) {
  detail::OptionsCheck check("ThresholdDetectorOptions");
  check.rule("threshold", o.threshold, o.threshold >= 0 && o.threshold <= 255, "in [0, 255]");
  check.rule("min_range_m", o.min_range_m, std::isfinite(o.min_range_m) && o.min_range_m >= 0.0, ">= 0");
  return check.messages();
}

ThresholdDetector::ThresholdDetector(const ThresholdDetectorOptions& options) : options_(options) {
  detail::throw_if_invalid(validate(options));
}

RangeDetection ThresholdDetector::detect(const SonarProfile& profile) const {
  const ProfileFault fault = detail::check_profile(profile, 1);
  if (fault != ProfileFault::None) return detail::bad_profile(fault);
  const std::size_t first = detail::first_sample_at(profile, options_.min_range_m);
  if (first >= profile.intensity.size()) return detail::bad_profile(ProfileFault::TooShort);
  const auto x = profile.intensity;
  for (std::size_t i = first; i < x.size(); ++i) {
    if (x[i] >= options_.threshold) {
      const double span = 255.0 - options_.threshold;
      return detail::detection_at_sample(profile, i, span > 0.0 ? (x[i] - options_.threshold) / span : 1.0);
    }
  }
  return RangeDetection{};
}

}  // namespace pipescan::core
