#include "pipescan/reports/inspection_result.h"

#include <algorithm>
#include <cmath>

namespace pipescan::reports {

double InspectionResult::length_m() const {
  double lo = INFINITY, hi = -INFINITY;
  for (const auto& s : sections) {
    lo = std::min(lo, s.fit.station_start_m);
    hi = std::max(hi, s.fit.station_end_m);
  }
  if (!std::isfinite(lo)) {
    for (const auto& p : pings) {
      lo = std::min(lo, static_cast<double>(p.station_m));
      hi = std::max(hi, static_cast<double>(p.station_m));
    }
  }
  return std::isfinite(lo) ? hi - lo : 0.0;
}

}  // namespace pipescan::reports
