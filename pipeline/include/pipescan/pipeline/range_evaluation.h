#pragma once
// Every range detector scored on one Ping360 log against ground truth (io/labels/ground_truth.h):
// the log's usable profiles read once, each detector variant run over all of them in order (their
// tracks need every ping), the labelled pings scored on the raw and the filtered range. Labels and
// log are matched by ping index; disagreeing times and angles are counted, never silently used.
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/eval/range_metrics.h"
#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/io_error.h"
#include "pipescan/io/labels/ground_truth.h"

namespace pipescan::pipeline {

struct DetectorVariant {
  std::string name;  // "paper (published mapping)", ..., "default (first_return)"
  core::RangeExtractorOptions options;
};

// The paper's detector with both bin mappings, cwt, threshold, strongest, first_return, and base
// itself: base's stage parameters in each.
std::vector<DetectorVariant> detector_variants(const core::RangeExtractorOptions& base);

struct VariantScore {
  DetectorVariant variant;
  core::RangeMetrics raw, filtered;
};

struct LabelMismatch {
  std::size_t ping_index = 0;
  double log_time_s = 0.0, log_angle_grad = 0.0;
  double truth_time_s = 0.0, truth_angle_grad = 0.0;
};

struct RangeEvaluation {
  std::size_t log_pings = 0, bad_profiles = 0, problems = 0;
  std::size_t time_mismatches = 0, angle_mismatches = 0, beyond_log = 0;
  std::optional<LabelMismatch> first_mismatch;
  std::vector<VariantScore> scores;  // in detector_variants() order
};

// A ping's time in the log is truncated to the millisecond (Ping Viewer's record clock); labels and
// the simulator's truth carry more digits.
inline constexpr double kLabelTimeTolerance_s = 0.0015;

// Fails when the log cannot be opened or holds no usable Ping360 profile.
io::Result<RangeEvaluation> evaluate_ranges(const std::filesystem::path& log, const io::GroundTruth& truth,
                                            const core::RangeExtractorOptions& base,
                                            double speed_of_sound_m_s);

}  // namespace pipescan::pipeline
