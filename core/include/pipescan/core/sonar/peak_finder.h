#pragma once
// Local maxima with scipy.signal.find_peaks(x, height=h) semantics (SciPy _local_maxima_1d):
// a peak is one sample, or a flat run of equal samples, whose left neighbour is strictly lower and
// whose next differing sample to the right is strictly lower; a run reports its middle index
// (left + right) / 2 rounded down; the first and last samples are never peaks; x[peak] >= h.
// Used by the paper detector (paper: "Peak Detection and Selection"). Pure, no heap, thread-safe.
#include <cstddef>
#include <optional>
#include <span>

namespace pipescan::core {

struct PeakPlateau {
  std::size_t left = 0;   // first sample of the flat top
  std::size_t right = 0;  // last sample of the flat top
  std::size_t peak = 0;   // (left + right) / 2, what find_peaks reports

  friend bool operator==(const PeakPlateau&, const PeakPlateau&) = default;
};

// Calls on_peak(PeakPlateau) for each peak with x[peak] >= min_height, nearest first, until it
// returns false. Returns the number of peaks visited.
template <class T, class OnPeak>
std::size_t for_each_peak(std::span<const T> x, T min_height, OnPeak&& on_peak) {
  std::size_t visited = 0;
  const std::size_t n = x.size();
  if (n < 3) return 0;
  const std::size_t i_max = n - 1;
  std::size_t i = 1;
  while (i < i_max) {
    if (x[i - 1] < x[i]) {
      std::size_t ahead = i + 1;
      while (ahead < i_max && x[ahead] == x[i]) ++ahead;
      if (x[ahead] < x[i]) {
        const PeakPlateau p{i, ahead - 1, (i + ahead - 1) / 2};
        if (x[p.peak] >= min_height) {
          ++visited;
          if (!on_peak(p)) return visited;
        }
        i = ahead;
      }
    }
    ++i;
  }
  return visited;
}

// The nearest peak with x[peak] >= min_height (the paper's k*), or nullopt.
template <class T>
std::optional<PeakPlateau> first_peak_at_least(std::span<const T> x, T min_height) {
  std::optional<PeakPlateau> found;
  for_each_peak(x, min_height, [&](const PeakPlateau& p) {
    found = p;
    return false;
  });
  return found;
}

}  // namespace pipescan::core
