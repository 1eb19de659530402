#include "pipescan/pipeline/range_evaluation.h"

#include <cmath>

#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::pipeline {
namespace {

struct StoredPing {
  core::SonarProfile profile;  // intensity re-pointed into the samples once the log is read
  std::size_t offset = 0;      // first sample in the samples
  int angle_grad = 0;
};

struct StoredLog {
  std::vector<StoredPing> pings;
  std::vector<std::uint8_t> samples;
  std::size_t bad = 0, problems = 0;
};

io::Result<StoredLog> read_pings(const std::filesystem::path& log, double speed_of_sound_m_s) {
  auto reader = io::pingviewer::LogReader::open(log);
  if (!reader) return tl::unexpected(reader.error());
  StoredLog s;
  while (auto item = (*reader)->next()) {
    if (!*item) {
      ++s.problems;
      continue;
    }
    std::string problem;
    const auto ping = io::ping::ping360_ping((*item)->message, (*item)->t_s, speed_of_sound_m_s, &problem);
    if (!ping) {
      s.bad += !problem.empty();
      continue;
    }
    s.pings.push_back({ping->profile, s.samples.size(), ping->angle_grad});
    s.samples.insert(s.samples.end(), ping->profile.intensity.begin(), ping->profile.intensity.end());
  }
  for (auto& p : s.pings)
    p.profile.intensity = std::span(s.samples).subspan(p.offset, p.profile.intensity.size());
  if (s.pings.empty())
    return tl::unexpected(io::file_error(log, "ping360", "no usable Ping360 profile in the log"));
  return s;
}

void check_labels(const StoredLog& log, const io::GroundTruth& truth, RangeEvaluation& e) {
  for (const auto& [index, t] : truth.pings) {
    if (index >= log.pings.size()) {
      ++e.beyond_log;
      continue;
    }
    const StoredPing& p = log.pings[index];
    const bool time_ok = std::abs(p.profile.t_s - t.time_s) <= kLabelTimeTolerance_s;
    const bool angle_ok =
        std::fmod(std::abs(p.angle_grad - t.angle_grad), io::ping::kPing360GradPerTurn) < 1e-6;
    e.time_mismatches += !time_ok;
    e.angle_mismatches += !angle_ok;
    if ((!time_ok || !angle_ok) && !e.first_mismatch)
      e.first_mismatch =
          LabelMismatch{index, p.profile.t_s, static_cast<double>(p.angle_grad), t.time_s, t.angle_grad};
  }
}

}  // namespace

std::vector<DetectorVariant> detector_variants(const core::RangeExtractorOptions& base) {
  std::vector<DetectorVariant> v;
  auto add = [&](std::string name, core::Detector d, core::BinMapping mapping, bool filter) {
    core::RangeExtractorOptions o = base;
    o.detector = d;
    o.mapping = mapping;
    o.filter_enabled = filter;
    v.push_back({std::move(name), o});
  };
  add("paper (published mapping)", core::Detector::Paper, core::BinMapping::Published, true);
  add("paper (edge_centre mapping)", core::Detector::Paper, core::BinMapping::EdgeCentre,
      base.filter_enabled);
  add("cwt (edge_centre mapping)", core::Detector::Cwt, core::BinMapping::EdgeCentre, base.filter_enabled);
  add("threshold", core::Detector::Threshold, base.mapping, base.filter_enabled);
  add("strongest", core::Detector::Strongest, base.mapping, base.filter_enabled);
  add("first_return", core::Detector::FirstReturn, base.mapping, base.filter_enabled);
  v.push_back({"default (" + std::string(core::to_string(base.detector)) + ")", base});
  return v;
}

io::Result<RangeEvaluation> evaluate_ranges(const std::filesystem::path& log_file,
                                            const io::GroundTruth& truth,
                                            const core::RangeExtractorOptions& base,
                                            double speed_of_sound_m_s) {
  auto log = read_pings(log_file, speed_of_sound_m_s);
  if (!log) return tl::unexpected(log.error());
  RangeEvaluation e;
  e.log_pings = log->pings.size();
  e.bad_profiles = log->bad;
  e.problems = log->problems;
  check_labels(*log, truth, e);
  for (auto& variant : detector_variants(base)) {
    core::RangeExtractor extractor(variant.options);
    core::RangeMetricsAccumulator raw, filtered;
    for (std::size_t i = 0; i < log->pings.size(); ++i) {
      const core::RangeEstimate r = extractor.process(log->pings[i].profile);
      const auto t = truth.pings.find(i);
      if (t == truth.pings.end()) continue;
      raw.add(t->second.range_m, r.detection.range_m);
      filtered.add(t->second.range_m, r.filtered_range_m);
    }
    e.scores.push_back({std::move(variant), raw.result(), filtered.result()});
  }
  return e;
}

}  // namespace pipescan::pipeline
