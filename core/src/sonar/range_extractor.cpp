#include "pipescan/core/sonar/range_extractor.h"

#include "pipescan/core/options_check.h"

namespace pipescan::core {

std::string_view to_string(Detector detector) {
  switch (detector) {
    case Detector::Paper:
      return "paper";
    case Detector::Cwt:
      return "cwt";
    case Detector::Threshold:
      return "threshold";
    case Detector::Strongest:
      return "strongest";
    case Detector::FirstReturn:
      return "first_return";
  }
  return "unknown";
}

std::optional<Detector> parse_detector(std::string_view name) {
  for (Detector d : kAllDetectors) {
    if (name == to_string(d)) return d;
  }
  return std::nullopt;
}

RangeExtractorOptions published_pipeline_options() {
  RangeExtractorOptions o;
  o.detector = Detector::Paper;
  o.mapping = BinMapping::Published;
  o.filter_enabled = true;
  o.filter = RangeFilterOptions{};
  return o;
}

std::vector<std::string> validate(const RangeExtractorOptions& o) {
  detail::OptionsCheck check("RangeExtractorOptions");
  // Every sub-struct is checked, not only the selected detector's: a config is valid as a whole.
  check.add(validate(o.paper));
  check.add(validate(o.cwt));
  check.add(validate(o.threshold));
  check.add(validate(o.strongest));
  check.add(validate(o.first_return));
  check.add(validate(o.filter));
  return check.messages();
}

namespace {

std::variant<PaperDetector, CwtDetector, ThresholdDetector, StrongestDetector, FirstReturnDetector>
make_detector(const RangeExtractorOptions& o, std::size_t capacity) {
  switch (o.detector) {
    case Detector::Cwt:
      return CwtDetector(o.cwt, o.paper, capacity);
    case Detector::Threshold:
      return ThresholdDetector(o.threshold);
    case Detector::Strongest:
      return StrongestDetector(o.strongest);
    case Detector::FirstReturn:
      return FirstReturnDetector(o.first_return, capacity);
    case Detector::Paper:
      break;
  }
  return PaperDetector(o.paper, capacity);
}

const RangeExtractorOptions& checked(const RangeExtractorOptions& o) {
  detail::throw_if_invalid(validate(o));
  return o;
}

}  // namespace

RangeExtractor::RangeExtractor(const RangeExtractorOptions& options, std::size_t capacity_samples)
    : options_(checked(options)),
      detector_(make_detector(options_, capacity_samples)),
      filter_(options_.filter) {}

RangeEstimate RangeExtractor::process(const SonarProfile& profile) {
  RangeEstimate out;
  const BinMapping mapping = options_.mapping;
  out.detection = std::visit(
      [&](auto& d) -> RangeDetection {
        if constexpr (requires { d.detect(profile, mapping); }) {
          return d.detect(profile, mapping);
        } else {
          return d.detect(profile);
        }
      },
      detector_);
  ++diagnostics_.profiles;
  switch (out.detection.status) {
    case RangeStatus::Ok:
      ++diagnostics_.ok;
      break;
    case RangeStatus::NoReturn:
      ++diagnostics_.no_return;
      break;
    case RangeStatus::BadProfile:
      ++diagnostics_.bad_profile;
      break;
  }
  out.filtered_range_m =
      options_.filter_enabled ? filter_.update(out.detection.range_m) : out.detection.range_m;
  return out;
}

DetectorStages RangeExtractor::stages(const SonarProfile& profile) {
  DetectorStages s;
  if (auto* d = std::get_if<FirstReturnDetector>(&detector_)) {
    FirstReturnStages f = d->stages(profile);
    s.start = f.start;
    s.smoothed = std::move(f.smoothed);
    s.floor = std::move(f.floor_mean);
    s.threshold = std::move(f.candidate_level);
    s.strong = std::move(f.acquire_level);
    s.candidate_bins = std::move(f.candidate_bins);
  } else if (options_.detector == Detector::Paper || options_.detector == Detector::Cwt) {
    PaperDetector edges(options_.paper);
    if (profile.intensity.size() < edges.min_samples()) return s;
    const PaperStages p = edges.stages(profile.intensity);
    s.start = static_cast<std::size_t>(options_.paper.first_bin);
    s.smoothed.assign(p.smoothed.begin(), p.smoothed.end());
    s.response_start = s.start;
    s.response = p.edge_response;
    s.response_threshold = options_.paper.edge_threshold;
  } else if (options_.detector == Detector::Threshold) {
    s.threshold.assign(profile.intensity.size(), static_cast<double>(options_.threshold.threshold));
  }
  return s;
}

RangeExtractorState RangeExtractor::state() const {
  RangeExtractorState s;
  s.filter = filter_.state();
  if (const auto* d = std::get_if<FirstReturnDetector>(&detector_)) s.first_return = d->state();
  return s;
}

void RangeExtractor::restore(const RangeExtractorState& state) {
  filter_.restore(state.filter);
  if (auto* d = std::get_if<FirstReturnDetector>(&detector_)) d->restore(state.first_return);
}

void RangeExtractor::reset() {
  filter_.reset();
  if (auto* d = std::get_if<FirstReturnDetector>(&detector_)) d->reset();
}

RangeExtractorDiagnostics RangeExtractor::diagnostics() const {
  RangeExtractorDiagnostics out = diagnostics_;
  std::visit(
      [&](const auto& d) {
        if constexpr (requires { d.diagnostics().buffer_growths; }) {
          out.capacity_samples = d.diagnostics().capacity_samples;
          out.buffer_growths = d.diagnostics().buffer_growths;
        }
      },
      detector_);
  return out;
}

}  // namespace pipescan::core
