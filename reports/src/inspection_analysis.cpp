#include "pipescan/reports/inspection_analysis.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>

#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/pipeline/inspection_run.h"
#include "pipescan/pipeline/options_json.h"

namespace pipescan::reports {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Keeps a few whole sweeps' raw profiles, spread along the traversal: the first complete turn, then
// one every `every` turns, at most `max` in all (later ones replace every other one kept).
class SweepKeeper {
 public:
  SweepKeeper(std::size_t max) : max_(max) {}
  void add(const core::SonarProfile& p, double beam_width_rad, const std::optional<double>& range_m,
           double station_m, const Eigen::Vector2d& centre) {
    const double a = p.angle_rad;
    if (last_angle_) {
      double step = std::remainder(a - *last_angle_, kTwoPi);
      turned_ += std::abs(step);
    }
    last_angle_ = a;
    if (current_.profiles.empty()) {
      current_.t_start_s = p.t_s;
      current_.station_m = station_m;
    }
    // Only the sweeps that will be kept (every every_-th turn) copy their profiles.
    if (turns_ % every_ == 0) {
      SweepSnapshot::Profile q;
      q.angle_rad = static_cast<float>(a);
      q.width_rad = static_cast<float>(beam_width_rad);
      q.range_step_m = static_cast<float>(p.range_step_m());
      q.range_m = range_m ? static_cast<float>(*range_m) : NAN;
      q.intensity.assign(p.intensity.begin(), p.intensity.end());
      current_.profiles.push_back(std::move(q));
    }
    current_.t_end_s = p.t_s;
    current_.centre_body_m = centre;
    if (turned_ + 1e-9 >= kTwoPi) {
      ++turns_;
      if ((turns_ - 1) % every_ == 0) {
        kept_.push_back(std::move(current_));
        if (kept_.size() > max_) {  // thin: keep every other one, double the spacing
          std::vector<SweepSnapshot> thinned;
          for (std::size_t k = 0; k < kept_.size(); k += 2) thinned.push_back(std::move(kept_[k]));
          kept_ = std::move(thinned);
          every_ *= 2;
        }
      }
      current_ = {};
      turned_ = 0.0;
    }
  }
  std::vector<SweepSnapshot> take() { return std::move(kept_); }

 private:
  std::size_t max_;
  std::size_t every_ = 1, turns_ = 0;
  double turned_ = 0.0;
  std::optional<double> last_angle_;
  SweepSnapshot current_;
  std::vector<SweepSnapshot> kept_;
};

constexpr std::size_t kMaxListedWarnings = 200;  // see add_warning in analyse_inspection
constexpr double kMinWaterfallRange_m = 0.1;

// Max-pooled intensity grid over time and range for the waterfall figure.
void add_to_waterfall(Waterfall& w, const core::SonarProfile& p) {
  const double span = w.t1_s - w.t0_s;
  if (span <= 0 || p.intensity.empty()) return;
  const int col = std::clamp(static_cast<int>((p.t_s - w.t0_s) / span * Waterfall::kTimeBins), 0,
                             Waterfall::kTimeBins - 1);
  const double step = p.range_step_m();
  const double rows_per_sample = step / w.max_range_m * Waterfall::kRangeBins;
  for (std::size_t i = 0; i < p.intensity.size(); ++i) {
    const int row = static_cast<int>(rows_per_sample * static_cast<double>(i));
    if (row >= Waterfall::kRangeBins) break;
    float& cell =
        w.cells[static_cast<std::size_t>(row) * Waterfall::kTimeBins + static_cast<std::size_t>(col)];
    const float v = p.intensity[i];
    if (!(cell >= v)) cell = v;
  }
}

// The waterfall's grid (and the progress fraction) need the time span and the range before the
// pass: a quick first look at the first Ping360 log.
void size_waterfall(Waterfall& w, const io::timeline::SonarLogInput& log, double speed_of_sound_m_s) {
  std::optional<double> first, last;
  double max_range_m = 0.0;
  if (auto reader = io::pingviewer::LogReader::open(log.file)) {
    while (auto item = (*reader)->next()) {
      if (!*item) continue;
      if (const auto ping = io::ping::ping360_ping((*item)->message, (*item)->t_s, speed_of_sound_m_s)) {
        if (!first) first = (*item)->t_s;
        last = (*item)->t_s;
        max_range_m =
            std::max(max_range_m, io::ping::ping360_range_m(ping->number_of_samples,
                                                            ping->sample_period_ticks, speed_of_sound_m_s));
      }
    }
  }
  w.t0_s = first.value_or(0.0) + log.offset_s;
  w.t1_s = std::max(last.value_or(1.0) + log.offset_s, w.t0_s + 1e-3);
  // Every profile's whole range: clamping it to the pipe's size hid everything a long-range log holds
  // beyond it, under an axis that still went that far.
  w.max_range_m = std::max(max_range_m, kMinWaterfallRange_m);
}

// Collects the pipeline's outputs into an InspectionResult.
class ResultCollector final : public pipeline::PipelineObserver {
 public:
  ResultCollector(InspectionResult& result, const pipeline::InspectionOptions& options,
                  const FigureDataOptions& figures, const AnalysisProgress& progress)
      : result_(result),
        options_(options),
        figures_(figures),
        progress_(progress),
        sweeps_(figures.max_sweeps_kept) {}

  void on_start(const pipeline::TimelineSetup& setup, const pipeline::InspectionPipeline& p) override {
    for (const auto& n : setup.notes) result_.warnings.push_back(n);
    result_.options = pipeline::options_json(options_, p.options());  // what the stages were built with
    result_.section_bins = p.options().fit.bins;
    const auto& smoothing = p.options().centre_smoothing;
    result_.wander_period_s = smoothing.wander_period_s;
    result_.wander_period_from =
        setup.wander_period_s && smoothing.wander_period_from_depth ? "depth" : "option";
    result_.imu_used = smoothing.use_accel;
    result_.section_profiles = SectionProfiles(p.options().fit.bins);
    if (figures_.enabled || progress_)
      size_waterfall(result_.waterfall, setup.sonar.front(), options_.timeline.speed_of_sound_m_s);
    duration_s_ = std::max(result_.waterfall.t1_s - result_.waterfall.t0_s, 1e-3);
  }

  void on_problem(const io::IoError& problem) override {
    result_.parse_problems++;
    add_warning(io::to_string(problem));
  }

  void on_ping(pipeline::PingOutput& ping, const pipeline::InspectionPipeline& p) override {
    if (progress_ && (++events_ % kProgressEvery) == 0)
      go_on_ = progress_(std::clamp((ping.t_s - result_.waterfall.t0_s) / duration_s_, 0.0, 1.0));
    if (result_.station_source.empty()) {
      result_.station_source = p.station_description();
      result_.stations_assumed = p.stations_assumed();
      if (result_.stations_assumed)
        add_warning("stations assumed: " + result_.station_source +
                    "; no distance was measured, so every station and length is an estimate (give a station "
                    "table, an odometer, or the pipe's length)");
    }
    for (const auto& w : ping.track.warnings) add_warning(w);
    result_.pings.push_back(record_of(ping));
    const core::CentreEstimate& est = ping.track.output.estimate;
    const core::SonarProfile& profile = *ping.profile;
    const double step =
        last_angle_ ? std::abs(std::remainder(profile.angle_rad - *last_angle_, kTwoPi)) : 0.0;
    last_angle_ = profile.angle_rad;
    if (step > 0.0)
      ++step_counts_[std::min(kStepBins - 1, static_cast<std::size_t>(std::lround(step / kGrad_rad)))];
    if (figures_.enabled) {
      add_to_waterfall(result_.waterfall, profile);
      sweeps_.add(profile, step > 0 ? step : kTwoPi / io::ping::kPing360GradPerTurn,
                  ping.range.filtered_range_m, ping.station.station_m,
                  est.initialised ? est.centre_body_m : Eigen::Vector2d::Zero());
    }
    take_sections(ping.sections, ping.closed_defects);
  }

  bool keep_going() const override { return go_on_; }

  void on_finish(pipeline::PipelineTotals& totals, const io::timeline::TimelineStats&) override {
    take_sections(totals.sections, totals.closed_defects);
    for (auto& w : totals.warnings) result_.warnings.push_back(std::move(w));
    if (unlisted_warnings_ > 0)
      result_.warnings.push_back(std::to_string(unlisted_warnings_) +
                                 " further warnings not listed (the first " +
                                 std::to_string(kMaxListedWarnings) + " are)");
    result_.base = totals.base;
    result_.pings_with_depth = totals.nav_sources.depth;
    result_.pings_with_attitude = totals.nav_sources.attitude;
    result_.pings_with_imu = totals.nav_sources.imu;
    result_.imu_used = result_.imu_used && totals.nav_sources.imu > 0;
    measure_resolution();
    result_.sweeps = sweeps_.take();
    match_sweeps_to_sections();
  }

 private:
  static constexpr std::size_t kProgressEvery = 256;  // pings between progress calls

  // Parse problems and tracker episodes, in time order; a long log with a flickering sensor could
  // give thousands: the first kMaxListedWarnings are kept, the rest counted in a last line.
  void add_warning(std::string w) {
    if (result_.warnings.size() < kMaxListedWarnings)
      result_.warnings.push_back(std::move(w));
    else
      ++unlisted_warnings_;
  }

  void take_sections(std::vector<pipeline::SectionOutput>& sections,
                     const std::vector<core::Defect>& defects) {
    for (const auto& d : defects) result_.defects.push_back(d);
    for (auto& section : sections) {
      SectionRecord s{std::move(section.fit), section.verdict};
      result_.section_profiles.take(s.fit);  // to the spool: only the summary stays in memory
      result_.sections.push_back(std::move(s));
    }
  }

  PingRecord record_of(const pipeline::PingOutput& ping) const {
    const core::SonarProfile& profile = *ping.profile;
    PingRecord rec;
    rec.t_s = ping.t_s;
    rec.angle_rad = static_cast<float>(profile.angle_rad);
    rec.beam_clock_rad = static_cast<float>(ping.beam_clock_rad);
    if (ping.range.filtered_range_m) rec.range_m = static_cast<float>(*ping.range.filtered_range_m);
    if (ping.range.detection.range_m) rec.raw_range_m = static_cast<float>(*ping.range.detection.range_m);
    rec.confidence = static_cast<float>(ping.range.detection.confidence);
    rec.strength = static_cast<float>(ping.range.detection.strength);
    if (ping.range.detection.bin) {
      const auto bin = static_cast<std::size_t>(
          std::clamp(*ping.range.detection.bin, 0.0, static_cast<double>(profile.intensity.size() - 1)));
      rec.intensity = profile.intensity.empty() ? 0.0f : profile.intensity[bin];
    }
    rec.station_m = static_cast<float>(ping.station.station_m);
    rec.roll_rad = static_cast<float>(ping.nav.roll_rad.value_or(0.0));
    rec.track_flags = ping.track.flags;
    rec.w_x = static_cast<float>(ping.track.weights.x());
    rec.w_z = static_cast<float>(ping.track.weights.y());
    const core::CentreEstimate& est = ping.track.output.estimate;
    if (est.initialised) {
      rec.e_x_m = static_cast<float>(est.centre_body_m.x());
      rec.e_z_m = static_cast<float>(est.centre_body_m.y());
      rec.var_x_m2 = static_cast<float>(est.covariance_m2(0, 0));
      rec.var_z_m2 = static_cast<float>(est.covariance_m2(1, 1));
    }
    if (ping.wall_pipe_m) {
      rec.pipe_x_m = static_cast<float>(ping.wall_pipe_m->x());
      rec.pipe_z_m = static_cast<float>(ping.wall_pipe_m->y());
    }
    return rec;
  }

  // The section whose window ends nearest a sweep's end shows its fitted shape on the fan.
  void match_sweeps_to_sections() {
    for (auto& sweep : result_.sweeps) {
      double best = INFINITY;
      for (std::size_t k = 0; k < result_.sections.size(); ++k) {
        const double d = std::abs(result_.sections[k].fit.t_end_s - sweep.t_end_s);
        if (d < best && result_.sections[k].fit.fitted) {
          best = d;
          sweep.section = k;
        }
      }
    }
  }

  // The median head step (from the steps' histogram, in gradians) and the median section span.
  void measure_resolution() {
    std::size_t total = 0, seen = 0;
    for (std::size_t c : step_counts_) total += c;
    for (std::size_t k = 0; k < kStepBins && total > 0; ++k) {
      seen += step_counts_[k];
      if (2 * seen >= total) {
        result_.resolution.angular_step_rad = static_cast<double>(k) * kGrad_rad;
        break;
      }
    }
    std::vector<double> spans;
    spans.reserve(result_.sections.size());
    for (const auto& s : result_.sections)
      spans.push_back(std::abs(s.fit.station_end_m - s.fit.station_start_m));
    if (spans.empty()) return;
    std::nth_element(spans.begin(), spans.begin() + static_cast<std::ptrdiff_t>(spans.size() / 2),
                     spans.end());
    result_.resolution.helix_pitch_m = spans[spans.size() / 2];
  }

  static constexpr double kGrad_rad = kTwoPi / io::ping::kPing360GradPerTurn;
  static constexpr std::size_t kStepBins = static_cast<std::size_t>(io::ping::kPing360GradPerTurn) + 1;

  InspectionResult& result_;
  const pipeline::InspectionOptions& options_;
  std::array<std::size_t, kStepBins> step_counts_{};  // head steps seen, by whole gradians
  FigureDataOptions figures_;
  const AnalysisProgress& progress_;
  bool go_on_ = true;
  SweepKeeper sweeps_;
  std::optional<double> last_angle_;
  double duration_s_ = 1e-3;
  std::size_t events_ = 0, unlisted_warnings_ = 0;
};

}  // namespace

io::Result<InspectionResult> analyse_inspection(const io::Session& session,
                                                const pipeline::InspectionOptions& options,
                                                const FigureDataOptions& figures,
                                                const AnalysisProgress& progress) {
  InspectionResult result;
  result.session = session;
  result.warnings = session.warnings;  // what reading the session noticed (an unreadable file)
  result.radius_m = options.radius_m;
  result.speed_of_sound_m_s = options.timeline.speed_of_sound_m_s;
  result.estimator = std::string(core::to_string(options.estimator));
  result.detector = std::string(core::to_string(options.ranges.detector));
  ResultCollector collector(result, options, figures, progress);
  if (auto ok = pipeline::run_inspection(options, collector); !ok) return tl::unexpected(ok.error());
  if (progress) progress(1.0);
  return result;
}

}  // namespace pipescan::reports
