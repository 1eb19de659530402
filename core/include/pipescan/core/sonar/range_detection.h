#pragma once
// What every range detector returns for one profile (paper: "Sonar Range Estimation", steps 3-4).
// Ok: range_m and bin are set, confidence in [0, 1]. NoReturn: the profile was fine but nothing
// passed the detector's test ("the profile is discarded"). BadProfile: the input itself is unusable,
// `fault` says why. Never NaN or -1: an absent range is an empty optional.
// Plain value, no heap, thread-safe to copy.
#include <optional>
#include <string_view>

namespace pipescan::core {

enum class RangeStatus { Ok, NoReturn, BadProfile };

// Why a profile is unusable. Checked in this order, before any detector runs.
enum class ProfileFault {
  None,          // the profile is usable
  NoSamples,     // empty intensity span
  NoRangeScale,  // sample period or speed of sound not positive: no bin has a range
  AllZeros,      // every sample is 0 (receiver off, out of water, gain fault)
  AllSaturated,  // every sample is 255 (transducer ringing through the whole window)
  TooShort,      // fewer samples than the detector needs (see each detector's min_samples())
};

std::string_view to_string(RangeStatus status);
std::string_view to_string(ProfileFault fault);

struct RangeDetection {
  RangeStatus status = RangeStatus::NoReturn;
  ProfileFault fault = ProfileFault::None;
  // One-way range of the wall (m); set only when status == Ok.
  std::optional<double> range_m;
  // Sample position the range corresponds to, in bins of the full profile (fractional for
  // BinMapping::EdgeCentre); set only when status == Ok.
  std::optional<double> bin;
  // How much a centre estimator should trust the range: 0 = barely passed, 1 = textbook echo.
  // Each detector documents its formula; 0 unless status == Ok.
  double confidence = 0.0;
  // The detector's raw score at the pick (edge response, intensity), in the detector's units.
  double strength = 0.0;

  bool ok() const { return status == RangeStatus::Ok; }
};

}  // namespace pipescan::core
