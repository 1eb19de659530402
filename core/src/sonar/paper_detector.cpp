#include "pipescan/core/sonar/paper_detector.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/options_check.h"
#include "sonar/edge_stage.h"
#include "sonar/numpy_emulation.h"
#include "sonar/profile_checks.h"

namespace pipescan::core {

namespace {
// Longest Gaussian radius we preallocate for; sigma 16 at truncate 4.
constexpr int kMaxGaussianRadius = 64;
constexpr int kMaxEdgeWindow = 255;  // keeps D exact in int32 and the tie windows small
}  // namespace

std::vector<std::string> validate(const PaperDetectorOptions& o) {
  detail::OptionsCheck check("PaperDetectorOptions");
  check.rule("first_bin", o.first_bin, o.first_bin >= 0, ">= 0");
  check.rule("gaussian_sigma_bins", o.gaussian_sigma_bins,
             std::isfinite(o.gaussian_sigma_bins) && o.gaussian_sigma_bins > 0.0, "> 0");
  check.rule("gaussian_truncate", o.gaussian_truncate,
             std::isfinite(o.gaussian_truncate) && o.gaussian_truncate > 0.0, "> 0");
  if (std::isfinite(o.gaussian_sigma_bins) && o.gaussian_sigma_bins > 0.0 &&
      std::isfinite(o.gaussian_truncate) && o.gaussian_truncate > 0.0) {
    check.rule("gaussian_truncate", o.gaussian_truncate,
               o.gaussian_truncate * o.gaussian_sigma_bins + 0.5 <= kMaxGaussianRadius + 1.0,
               "int(truncate * sigma + 0.5) must be <= 64 bins");
  }
  check.rule("edge_window_bins", o.edge_window_bins,
             o.edge_window_bins >= 2 && o.edge_window_bins <= kMaxEdgeWindow, "in [2, 255]");
  check.rule("edge_threshold", o.edge_threshold, std::isfinite(o.edge_threshold) && o.edge_threshold > 0.0,
             "> 0");
  return check.messages();
}

PaperDetector::PaperDetector(const PaperDetectorOptions& options, std::size_t capacity_samples)
    : options_(options) {
  detail::throw_if_invalid(validate(options));
  stage_ = std::make_unique<detail::EdgeStage>(options, capacity_samples);
  diagnostics_.capacity_samples = stage_->capacity();
}

PaperDetector::~PaperDetector() = default;
PaperDetector::PaperDetector(PaperDetector&&) noexcept = default;
PaperDetector& PaperDetector::operator=(PaperDetector&&) noexcept = default;

std::size_t PaperDetector::min_samples() const {
  return static_cast<std::size_t>(options_.first_bin + options_.edge_window_bins + 2);
}

RangeDetection PaperDetector::detect(const SonarProfile& profile, BinMapping mapping) {
  ++diagnostics_.profiles;
  const ProfileFault fault = detail::check_profile(profile, min_samples());
  if (fault != ProfileFault::None) return detail::bad_profile(fault);
  if (stage_->begin(profile.intensity)) ++diagnostics_.buffer_growths;
  diagnostics_.capacity_samples = stage_->capacity();
  const std::optional<PeakPlateau> peak = stage_->first_peak();
  diagnostics_.exact_smoothing_samples = stage_->exact_smoothing_samples();
  diagnostics_.tie_resolutions = stage_->tie_resolutions();
  RangeDetection out;
  if (!peak) return out;  // NoReturn: "the profile is discarded"
  const MappedRange mapped =
      map_edge_peak(mapping, *peak, options_.first_bin, options_.edge_window_bins, profile);
  out.status = RangeStatus::Ok;
  out.range_m = mapped.range_m;
  out.bin = mapped.bin;
  out.strength = static_cast<double>(stage_->edge_scaled(peak->peak)) / (options_.edge_window_bins - 1);
  // 0 at the threshold, 1 for a full-scale (0 -> 255) step.
  out.confidence = std::clamp(
      (out.strength - options_.edge_threshold) / (stage_->max_edge() - options_.edge_threshold), 0.0, 1.0);
  return out;
}

PaperStages PaperDetector::stages(std::span<const std::uint8_t> intensity) {
  PaperStages out;
  if (stage_->begin(intensity)) ++diagnostics_.buffer_growths;
  diagnostics_.capacity_samples = stage_->capacity();
  const std::size_t t = stage_->smoothed_size();
  const std::size_t m = stage_->edge_size();
  stage_->ensure_smoothed(t);
  stage_->ensure_edge(m);
  out.smoothed.resize(t);
  for (std::size_t i = 0; i < t; ++i) out.smoothed[i] = static_cast<std::uint8_t>(stage_->smoothed(i));
  out.edge_response.resize(m);
  for (std::size_t k = 0; k < m; ++k) out.edge_response[k] = stage_->numpy_edge(k);
  stage_->begin(intensity);
  out.peak = stage_->first_peak();
  return out;
}

}  // namespace pipescan::core
