#include "pipescan/reports/inspection_result.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <numbers>
#include <sstream>

namespace pipescan::reports {

std::string resolution_note(const ScanResolution& r) {
  constexpr double kDegPerRad = 180.0 / std::numbers::pi;
  // A dent reads its full depth (within 15 %) when the nearest pass is within an eighth of its length.
  constexpr double kFullDepthTurns = 4.0;
  constexpr double kMeasuredBeams = 2.0;
  std::ostringstream out;
  out << std::fixed << std::setprecision(2) << "Scan resolution: one head turn covers " << r.helix_pitch_m
      << " m of pipe, so a dent or ring shorter than that can fall between the passes at its clock, and a "
         "dent reads its full depth only when it is about "
      << kFullDepthTurns * r.helix_pitch_m << " m long or more; around the pipe one ping every "
      << std::setprecision(1) << r.angular_step_rad * kDegPerRad << " deg, so a dent narrower than "
      << kMeasuredBeams * r.angular_step_rad * kDegPerRad
      << " deg (two beams) is not measured. Inspect slower, or with a finer step, to resolve smaller ones.";
  return out.str();
}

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

std::string InspectionResult::measured_nothing() const {
  if (!reliable_sections().empty()) return {};
  if (sections.empty()) return "no section measured (" + std::to_string(pings.size()) + " pings)";
  std::map<std::string, std::size_t> count;  // each reason, over the sections
  for (const auto& s : sections) {
    std::istringstream reasons(s.fit.reasons());
    for (std::string r; std::getline(reasons, r, ';');) ++count[r];
  }
  std::ostringstream out;
  out << "no reliable section:";
  for (const auto& [reason, n] : count) out << " " << n << " of " << sections.size() << " " << reason << ",";
  std::string text = out.str();
  text.pop_back();
  return text;
}

const SectionRecord* InspectionResult::worst_reliable_section(double core::SectionFit::*field) const {
  const SectionRecord* worst = nullptr;
  for (const auto& s : sections)
    if (s.fit.reliable() && s.fit.*field > 0.0 && (!worst || s.fit.*field > worst->fit.*field)) worst = &s;
  return worst;
}

InspectionResult::DepositTotals InspectionResult::deposit_totals() const {
  DepositTotals t;
  double var = 0.0;
  for (const auto& d : defects) {
    if (d.kind != core::DefectKind::Deposit || d.possible) continue;
    ++t.count;
    t.volume_m3 += d.volume_m3;
    var += d.volume_sd_m3 * d.volume_sd_m3;
    t.largest_height_pct = std::max(t.largest_height_pct, d.height_pct);
  }
  t.volume_sd_m3 = std::sqrt(var);
  return t;
}

double InspectionResult::worst_reliable(double core::SectionFit::*field) const {
  const SectionRecord* worst = worst_reliable_section(field);
  return worst ? worst->fit.*field : 0.0;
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
