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
    pings.for_each([&](const PingRecord& p) {
      lo = std::min(lo, static_cast<double>(p.station_m));
      hi = std::max(hi, static_cast<double>(p.station_m));
    });
  }
  return std::isfinite(lo) ? hi - lo : 0.0;
}

SectionRecord InspectionResult::section(std::size_t k) const {
  SectionRecord s = sections.at(k);
  section_profiles.read(k, s.fit);
  return s;
}

std::vector<std::size_t> InspectionResult::reliable_sections() const {
  std::vector<std::size_t> out;
  for (std::size_t k = 0; k < sections.size(); ++k)
    if (sections[k].fit.reliable()) out.push_back(k);
  return out;
}

double InspectionResult::worst_reliable(double core::SectionFit::*field) const {
  double w = 0.0;
  for (const auto& s : sections)
    if (s.fit.reliable()) w = std::max(w, s.fit.*field);
  return w;
}

SectionProfiles::SectionProfiles(std::size_t bins)
    : bins_(bins),
      spool_(std::max<std::size_t>(1, kArrays * bins) * sizeof(double)),
      buffer_(kArrays * bins) {}

void SectionProfiles::take(core::SectionFit& fit) {
  std::fill(buffer_.begin(), buffer_.end(), 0.0);
  if (fit.bins == bins_) {
    std::size_t at = 0;
    for (const auto* v : {&fit.radius_m, &fit.bin_station_m, &fit.local_deviation_m, &fit.deviation_m}) {
      std::copy(v->begin(), v->end(), buffer_.begin() + static_cast<std::ptrdiff_t>(at));
      at += bins_;
    }
  }
  spool_.append(std::as_bytes(std::span<const double>(buffer_)));
  fit.bins = 0;
  for (auto* v : {&fit.radius_m, &fit.bin_station_m, &fit.local_deviation_m, &fit.deviation_m})
    std::vector<double>().swap(*v);
}

void SectionProfiles::read(std::size_t index, core::SectionFit& fit) const {
  std::vector<double> record(kArrays * bins_);  // a local buffer: const reads may run in parallel
  spool_.read(index, std::as_writable_bytes(std::span<double>(record)));
  fit.resize_bins(bins_);
  std::size_t at = 0;
  for (auto* v : {&fit.radius_m, &fit.bin_station_m, &fit.local_deviation_m, &fit.deviation_m}) {
    std::copy_n(record.begin() + static_cast<std::ptrdiff_t>(at), bins_, v->begin());
    at += bins_;
  }
}

}  // namespace pipescan::reports
