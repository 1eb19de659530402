#include "sonar/profile_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace pipescan::core {

std::string_view to_string(RangeStatus status) {
  switch (status) {
    case RangeStatus::Ok:
      return "ok";
    case RangeStatus::NoReturn:
      return "no_return";
    case RangeStatus::BadProfile:
      return "bad_profile";
  }
  return "unknown";
}

std::string_view to_string(ProfileFault fault) {
  switch (fault) {
    case ProfileFault::None:
      return "none";
    case ProfileFault::NoSamples:
      return "no samples";
    case ProfileFault::NoRangeScale:
      return "sample period or speed of sound not positive";
    case ProfileFault::AllZeros:
      return "all samples zero";
    case ProfileFault::AllSaturated:
      return "all samples saturated (255)";
    case ProfileFault::TooShort:
      return "too few samples for the detector";
  }
  return "unknown";
}

namespace detail {

ProfileFault check_profile(const SonarProfile& profile, std::size_t min_samples) {
  const std::span<const std::uint8_t> x = profile.intensity;
  if (x.empty()) return ProfileFault::NoSamples;
  if (!(profile.range_step_m() > 0.0) || !std::isfinite(profile.range_step_m())) {
    return ProfileFault::NoRangeScale;
  }
  // OR / AND reductions over chunks; a real ping settles both within its first chunks (ring-down
  // is 255, the background is not), so the scan rarely reads the whole profile.
  constexpr std::size_t kChunk = 32;
  std::uint8_t any = 0;
  std::uint8_t all = 0xff;
  for (std::size_t a = 0; a < x.size(); a += kChunk) {
    const std::size_t b = std::min(a + kChunk, x.size());
    for (std::size_t i = a; i < b; ++i) {
      any |= x[i];
      all &= x[i];
    }
    if (any != 0 && all != 0xff) break;
  }
  if (any == 0) return ProfileFault::AllZeros;
  if (all == 0xff) return ProfileFault::AllSaturated;
  if (x.size() < min_samples) return ProfileFault::TooShort;
  return ProfileFault::None;
}

std::size_t first_sample_at(const SonarProfile& profile, double min_range_m) {
  if (min_range_m <= 0.0) return 0;
  const double bins = std::ceil(min_range_m / profile.range_step_m() - 1e-9);
  // Past the profile (a huge min_range_m included, which would overflow the cast): its size.
  const auto samples = static_cast<double>(profile.intensity.size());
  return bins < samples ? static_cast<std::size_t>(bins) : profile.intensity.size();
}

}  // namespace detail
}  // namespace pipescan::core
