#include "pipescan/core/sonar/bin_mapping.h"

#include <algorithm>

namespace pipescan::core {

std::string_view to_string(BinMapping mapping) {
  switch (mapping) {
    case BinMapping::Published:
      return "published";
    case BinMapping::EdgeCentre:
      return "edge_centre";
  }
  return "unknown";
}

std::optional<BinMapping> parse_bin_mapping(std::string_view name) {
  if (name == "published") return BinMapping::Published;
  if (name == "edge_centre") return BinMapping::EdgeCentre;
  return std::nullopt;
}

MappedRange map_edge_peak(BinMapping mapping, const PeakPlateau& peak, int first_bin, int window,
                          const SonarProfile& profile) {
  const double n = static_cast<double>(profile.intensity.size());
  const double last = n - 1.0;
  MappedRange out;
  if (mapping == BinMapping::Published) {
    // b* = n0 + k* + (L - 1), clipped to [0, N - 1]; r = b* / (N - 1) * r_max, r_max = N * step.
    const double b = std::clamp(
        static_cast<double>(first_bin) + static_cast<double>(peak.peak) + static_cast<double>(window - 1),
        0.0, last);
    out.bin = b;
    out.range_m = b / last * profile.max_range_m();
    return out;
  }
  // The ramp window starting at k is centred on k + (L - 1) / 2; over a flat top [left, right] the
  // edge sits at the middle of the top's window centres. Sample i lies at i * step.
  const double top = 0.5 * (static_cast<double>(peak.left) + static_cast<double>(peak.right));
  out.bin =
      std::clamp(static_cast<double>(first_bin) + top + 0.5 * static_cast<double>(window - 1), 0.0, last);
  out.range_m = profile.sample_range_m(out.bin);
  return out;
}

}  // namespace pipescan::core
