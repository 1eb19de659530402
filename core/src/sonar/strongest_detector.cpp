#include "pipescan/core/sonar/strongest_detector.h"

#include <algorithm>
#include <cmath>

#include "pipescan/core/options_check.h"
#include "sonar/profile_checks.h"

namespace pipescan::core {

std::vector<std::string> validate(const StrongestDetectorOptions& o) {
  detail::OptionsCheck check("StrongestDetectorOptions");
  check.rule("min_range_m", o.min_range_m, std::isfinite(o.min_range_m) && o.min_range_m >= 0.0, ">= 0");
  check.rule("min_intensity", o.min_intensity, o.min_intensity >= 0 && o.min_intensity <= 255, "in [0, 255]");
  return check.messages();
}

StrongestDetector::StrongestDetector(const StrongestDetectorOptions& options) : options_(options) {
  detail::throw_if_invalid(validate(options));
}

RangeDetection StrongestDetector::detect(const SonarProfile& profile) const {
  const ProfileFault fault = detail::check_profile(profile, 1);
  if (fault != ProfileFault::None) return detail::bad_profile(fault);
  const std::size_t first = detail::first_sample_at(profile, options_.min_range_m);
  if (first >= profile.intensity.size()) return detail::bad_profile(ProfileFault::TooShort);
  const auto x = profile.intensity;
  std::size_t best = first;
  std::uint64_t total = 0;
  for (std::size_t i = first; i < x.size(); ++i) {
    total += x[i];
    if (x[i] > x[best]) best = i;
  }
  if (x[best] < options_.min_intensity) return RangeDetection{};
  const double mean = static_cast<double>(total) / static_cast<double>(x.size() - first);
  const double span = 255.0 - mean;
  return detail::detection_at_sample(profile, best, span > 0.0 ? (x[best] - mean) / span : 0.0);
}

}  // namespace pipescan::core
