#pragma once
// Where in the profile an edge-response peak puts the wall (paper: "Range Conversion").
// Published: b* = n0 + k* + (L - 1) clipped to [0, N - 1], range = b* / (N - 1) * r_max, exactly as
// the paper and the released code; it lands about (L - 1) / 2 bins past the rising edge.
// EdgeCentre (ours): bin = n0 + (left + right) / 2 + (L - 1) / 2, the centre of the ramp window over
// the peak's flat top, i.e. the rising edge itself; range = bin * range_step (no N / (N - 1) scale).
// Pure, thread-safe. docs/range-extraction.md gives the bias measured on synthetic edges.
#include <optional>
#include <string_view>

#include "pipescan/core/sonar/peak_finder.h"
#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core {

enum class BinMapping { Published, EdgeCentre };

std::string_view to_string(BinMapping mapping);  // "published", "edge_centre"
std::optional<BinMapping> parse_bin_mapping(std::string_view name);

struct MappedRange {
  double bin = 0.0;      // position in the full profile (samples)
  double range_m = 0.0;  // one-way range (m)
};

// peak: the plateau in the edge response (index 0 = first sample after the n0 dropped bins);
// first_bin: n0; window: L. profile supplies N and the range step.
MappedRange map_edge_peak(BinMapping mapping, const PeakPlateau& peak, int first_bin, int window,
                          const SonarProfile& profile);

}  // namespace pipescan::core
