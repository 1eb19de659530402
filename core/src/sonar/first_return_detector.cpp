#include "pipescan/core/sonar/first_return_detector.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <numbers>
#include <span>

#include "pipescan/core/options_check.h"
#include "pipescan/core/sonar/ring_down.h"
#include "sonar/profile_checks.h"
#include "sonar/window_sums.h"

namespace pipescan::core {

std::vector<std::string> validate(const FirstReturnDetectorOptions& o) {
  detail::OptionsCheck check("FirstReturnDetectorOptions");
  check.rule("min_range_m", o.min_range_m, std::isfinite(o.min_range_m) && o.min_range_m >= 0.0, ">= 0");
  check.rule("ring_down_level", o.ring_down_level, o.ring_down_level >= 1 && o.ring_down_level <= 255,
             "in [1, 255]");
  check.rule("guard_bins", o.guard_bins, o.guard_bins >= 0, ">= 0");
  check.rule("smoothing_bins", o.smoothing_bins,
             o.smoothing_bins >= 1 && o.smoothing_bins <= FirstReturnDetector::kMaxSmoothingBins,
             "in [1, 63]");
  check.rule("background_bins", o.background_bins, o.background_bins >= 4 && o.background_bins <= 255,
             "in [4, 255]");
  check.rule("gap_bins", o.gap_bins, o.gap_bins >= 0 && o.gap_bins <= 63, "in [0, 63]");
  check.rule("noise_floor_counts", o.noise_floor_counts,
             std::isfinite(o.noise_floor_counts) && o.noise_floor_counts > 0.0, "> 0");
  check.rule("min_width_bins", o.min_width_bins, o.min_width_bins >= 1 && o.min_width_bins <= 63,
             "in [1, 63]");
  check.rule("acquire_threshold", o.acquire_threshold,
             std::isfinite(o.acquire_threshold) && o.acquire_threshold > 0.0, "> 0");
  check.rule("gated_threshold", o.gated_threshold,
             std::isfinite(o.gated_threshold) && o.gated_threshold <= o.acquire_threshold,
             "<= acquire_threshold");
  check.rule("predicted_gated_threshold", o.predicted_gated_threshold,
             std::isfinite(o.predicted_gated_threshold) && o.predicted_gated_threshold <= o.acquire_threshold,
             "<= acquire_threshold");
  check.rule("candidate_threshold", o.candidate_threshold,
             std::isfinite(o.candidate_threshold) && o.candidate_threshold > 0.0 &&
                 o.candidate_threshold <= o.acquire_threshold,
             "in (0, acquire_threshold]");
  check.rule("strong_threshold", o.strong_threshold,
             std::isfinite(o.strong_threshold) && o.strong_threshold >= o.acquire_threshold,
             ">= acquire_threshold");
  check.rule("edge_fraction", o.edge_fraction, o.edge_fraction > 0.0 && o.edge_fraction < 1.0, "in (0, 1)");
  check.rule("peak_window_bins", o.peak_window_bins, o.peak_window_bins >= 1 && o.peak_window_bins <= 255,
             "in [1, 255]");
  check.rule("gate_m", o.gate_m, std::isfinite(o.gate_m) && o.gate_m > 0.0, "> 0");
  check.rule("gate_prior_sd_m", o.gate_prior_sd_m,
             std::isfinite(o.gate_prior_sd_m) && o.gate_prior_sd_m >= 0.0, ">= 0");
  check.rule("gate_growth_m", o.gate_growth_m, std::isfinite(o.gate_growth_m) && o.gate_growth_m >= 0.0,
             ">= 0");
  check.rule("max_track_age", o.max_track_age, o.max_track_age >= 0, ">= 0");
  check.rule("max_gap_s", o.max_gap_s, std::isfinite(o.max_gap_s) && o.max_gap_s > 0.0, "> 0");
  check.rule("far_noise_sigmas", o.far_noise_sigmas,
             std::isfinite(o.far_noise_sigmas) && o.far_noise_sigmas >= 0.0, ">= 0");
  check.rule("max_slope_m_per_rad", o.max_slope_m_per_rad,
             std::isfinite(o.max_slope_m_per_rad) && o.max_slope_m_per_rad >= 0.0, ">= 0");
  check.rule("max_slope_span_rad", o.max_slope_span_rad,
             std::isfinite(o.max_slope_span_rad) && o.max_slope_span_rad >= 0.0, ">= 0");
  check.rule("prediction_min_points", o.prediction_min_points,
             o.prediction_min_points >= 6 &&
                 o.prediction_min_points <= static_cast<int>(ScanRangePredictor::kCapacity),
             "in [6, 64]");
  check.rule("prediction_max_rms_m", o.prediction_max_rms_m,
             std::isfinite(o.prediction_max_rms_m) && o.prediction_max_rms_m > 0.0, "> 0");
  check.rule("multipath_tolerance_m", o.multipath_tolerance_m,
             std::isfinite(o.multipath_tolerance_m) && o.multipath_tolerance_m >= 0.0, ">= 0");
  check.add(validate(o.near_field));
  return check.messages();
}

namespace {

// The far half's upper quantile for its noise spread: one sigma above the median of Gaussian noise.
constexpr double kUpperQuantile = 0.8413;

// Pings since the last confirmed range during which the scan prediction is anchored on it.
constexpr int kAnchorMaxAge = 1;

ScanRangePredictorOptions predictor_options(const FirstReturnDetectorOptions& o) {
  ScanRangePredictorOptions p;
  p.min_points = static_cast<std::size_t>(std::max(6, o.prediction_min_points));
  p.max_rms_m = o.prediction_max_rms_m;
  return p;
}

}  // namespace

FirstReturnDetector::FirstReturnDetector(const FirstReturnDetectorOptions& options,
                                         std::size_t capacity_samples)
    : options_(options), predictor_(predictor_options(options)), near_field_(options.near_field) {
  detail::throw_if_invalid(validate(options));
  size_buffers(capacity_samples);
}

std::size_t FirstReturnDetector::min_samples() const {
  return static_cast<std::size_t>(options_.background_bins + options_.gap_bins + options_.min_width_bins + 1);
}

void FirstReturnDetector::size_buffers(std::size_t samples) {
  smoothed_.resize(samples);
  window_sum_.resize(samples);
  padded_.resize(samples + kMaxSmoothingBins);
  sum_.resize(samples + 1);
  sum_sq_.resize(samples + 1);
  sum_ky_.resize(samples + 1);
  floor_mean_.resize(samples);
  floor_sd_.resize(samples);
  above_candidate_.resize(samples);
  const std::size_t indexed = sample_index_.size();
  sample_index_.resize(samples);
  for (std::size_t k = indexed; k < samples; ++k) sample_index_[k] = static_cast<double>(k);
  diagnostics_.capacity_samples = samples;
}

void FirstReturnDetector::reset() {
  predictor_.reset();
  track_m_.reset();
  slope_m_per_rad_ = 0.0;
  previous_count_ = {};
  track_age_ = 0;
  last_t_s_.reset();
  near_field_.reset();
  track_fitted_ = false;
}

FirstReturnDetectorState FirstReturnDetector::state() const {
  return {track_m_,    track_angle_rad_, slope_m_per_rad_, track_strong_, track_age_,
          previous_m_, previous_count_,  last_t_s_,        predictor_,    near_field_, track_fitted_};
}

void FirstReturnDetector::restore(const FirstReturnDetectorState& s) {
  track_m_ = s.track_m;
  track_angle_rad_ = s.track_angle_rad;
  slope_m_per_rad_ = s.slope_m_per_rad;
  track_strong_ = s.track_strong;
  track_age_ = s.track_age;
  previous_m_ = s.previous_m;
  previous_count_ = s.previous_count;
  last_t_s_ = s.last_t_s;
  predictor_ = s.predictor;
  near_field_ = s.near_field;
  track_fitted_ = s.track_fitted;
}

void FirstReturnDetector::prepare(const SonarProfile& profile) {
  const auto x = profile.intensity;
  n_ = x.size();
  if (n_ > smoothed_.size()) {
    size_buffers(n_);
    ++diagnostics_.buffer_growths;
  }
  // Centred box filter, edges replicated (as numpy 'edge' padding would), over a padded copy of the
  // profile. The window sum W_i of w 8-bit samples and the prefix sums of W, W^2 and i W are
  // integers below 2^53 for any profile a Ping360 sends (W <= 63 * 255, n <= 1200 would give 3e11),
  // so double adds keep them exact in any order (sonar/window_sums.h sums them four lanes at a time);
  // y = W / w is scaled back in compute_floor.
  const auto w = static_cast<std::size_t>(options_.smoothing_bins);
  const std::size_t before = w / 2;
  std::uint8_t* pad = padded_.data();
  std::fill_n(pad, before, x[0]);
  std::copy(x.begin(), x.end(), pad + before);
  std::fill_n(pad + before + n_, w - before, x[n_ - 1]);
  int window = 0;
  for (std::size_t k = 0; k < w; ++k) window += pad[k];
  double* window_sum = window_sum_.data();
  for (std::size_t i = 0; i < n_; ++i) {
    window_sum[i] = static_cast<double>(window);
    window += pad[i + w] - pad[i];
  }
  detail::smooth_and_prefix_sums(window_sum, sample_index_.data(), 1.0 / static_cast<double>(w), n_,
                                 smoothed_.data(), sum_.data(), sum_sq_.data(), sum_ky_.data());
  // Profile-wide floor from the far half: median, MAD and q84 from one 256-bin histogram (no
  // allocation).
  far_level_ = 0.0;
  far_median_ = 0.0;
  if (options_.far_noise_sigmas > 0.0 && n_ >= 8) {
    std::array<std::uint32_t, 256> hist{};
    for (std::size_t k = n_ / 2; k < n_; ++k) ++hist[x[k]];
    // The smallest value with at least `rank` samples at or below it.
    auto value_of_rank = [&hist](std::size_t rank) {
      for (std::size_t v = 0, seen = 0; v < hist.size(); ++v) {
        seen += hist[v];
        if (seen >= rank) return static_cast<int>(v);
      }
      return 255;
    };
    const std::size_t count = n_ - n_ / 2;
    const std::size_t half = (count + 1) / 2;
    const int median = value_of_rank(half);
    // MAD: the smallest d with half the samples within d of the median, widening d from 0.
    int mad = 0;
    for (std::size_t seen = hist[static_cast<std::size_t>(median)]; seen < half && mad < 255;) {
      ++mad;
      if (median - mad >= 0) seen += hist[static_cast<std::size_t>(median - mad)];
      if (median + mad <= 255) seen += hist[static_cast<std::size_t>(median + mad)];
    }
    // The upper spread: q84 - median, one sigma for Gaussian noise like 1.4826 MAD, but it does not
    // collapse when over half the samples sit on one value (an 8-bit floor clipped at 0 with sparse
    // noise above it, where the MAD is 0 and the level would be a few counts).
    const int upper =
        value_of_rank(static_cast<std::size_t>(std::ceil(kUpperQuantile * static_cast<double>(count))));
    const double sigma = std::max(1.4826 * mad, static_cast<double>(upper - median));
    far_median_ = median;
    far_level_ = median + options_.far_noise_sigmas * (sigma + options_.noise_floor_counts);
  }
  // Adaptive start: past the saturated ring-down.
  const std::size_t i = ring_down_end_sample(x, options_.ring_down_level);
  // The first samples get a shorter floor window, from the ring-down's end (compute_floor).
  ring_down_end_ = i;
  start_ = std::max({detail::first_sample_at(profile, options_.min_range_m), i + options_.guard_bins,
                     i + static_cast<std::size_t>(options_.guard_bins + options_.gap_bins) + kMinHeadWindow});
  near_field_.begin(profile, i);
  compute_floor();
}

namespace {

// Constants of the floor window (compute_floor): its width m and gap g before the sample, the
// scale factors of the prefix sums (1/(m w), 1/(m w^2)), and the added noise floor.
struct FloorWindow {
  std::size_t m = 0, g = 0;
  double inv_mw = 0.0, inv_mww = 0.0, noise = 0.0;
};

// The loops take their buffers as distinct (__restrict parameters): otherwise they would need more
// run-time overlap checks than GCC makes, and stay scalar. The AVX2 clones compute the same bits as
// the default ones (each lane the same operations; AVX2 alone gives GCC no FMA to contract into).
__attribute__((target_clones("avx2", "default"))) void floor_plain(
    const double* __restrict sum, const double* __restrict sum_sq, double* __restrict mean_out,
    double* __restrict sd_out, std::size_t from, std::size_t to, const FloorWindow& w) {
  for (std::size_t i = from; i < to; ++i) {
    const std::size_t b = i - w.g, a = b - w.m;
    const double mean = (sum[b] - sum[a]) * w.inv_mw;
    const double var = std::max(0.0, (sum_sq[b] - sum_sq[a]) * w.inv_mww - mean * mean);
    mean_out[i] = mean;
    sd_out[i] = std::sqrt(var) + w.noise;
  }
}

// Least-squares line through the window, taken at the window's last sample, when it falls (the
// ring-down tail): a plain mean of a decaying floor lags it by slope * m / 2 counts and hides weak
// echoes. Not extrapolated on across the gap: the tail is convex (exponential), so a line carried
// further would undershoot it and take the ring-down for echoes. The spread stays the window's own
// (trend included): the tail's wiggles are not noise-free. The window's abscissae have the same
// statistics at every sample: variance (m^2 - 1) / 12, the last one (m - 1) / 2 past the middle.
// index[k] = k as a double: converting a size_t in the loop would stop it from being vectorised.
__attribute__((target_clones("avx2", "default"))) void floor_trend(
    const double* __restrict sum, const double* __restrict sum_sq, const double* __restrict sum_ky,
    const double* __restrict index, double* __restrict mean_out, double* __restrict sd_out, std::size_t from,
    std::size_t to, const FloorWindow& w) {
  const double md = static_cast<double>(w.m);
  const double inv_k_var = 12.0 / (md * md - 1.0);
  const double lever = 0.5 * (md - 1.0);
  const double inv_m = 1.0 / md;
  const double spread = 1.0 + inv_m + lever * lever * inv_m * inv_k_var;
  const double half_window = 0.5 * (md + 1.0);  // sample b - k_mean
  for (std::size_t i = from; i < to; ++i) {
    const std::size_t b = i - w.g, a = b - w.m;
    const double mean = (sum[b] - sum[a]) * w.inv_mw;
    const double var = std::max(0.0, (sum_sq[b] - sum_sq[a]) * w.inv_mww - mean * mean);
    const double k_mean = index[b] - half_window;
    const double cov = (sum_ky[b] - sum_ky[a]) * w.inv_mw - k_mean * mean;
    mean_out[i] = mean + std::min(0.0, cov * inv_k_var) * lever;
    sd_out[i] = std::sqrt(var * spread) + w.noise;
  }
}

// above[i] = 1 where y[i] exceeds mean[i] + threshold sd[i]: the searches jump between these
// (memchr) instead of testing every sample.
__attribute__((target_clones("avx2", "default"))) void mark_above(
    const double* __restrict y, const double* __restrict mean, const double* __restrict sd, double threshold,
    std::uint8_t* __restrict above, std::size_t from, std::size_t to) {
  for (std::size_t i = from; i < to; ++i) above[i] = y[i] > mean[i] + threshold * sd[i] ? 1 : 0;
}

}  // namespace

void FirstReturnDetector::compute_floor() {
  // One pass over the searched samples, each independent of the others (no loop-carried chain); the
  // searches then read floor_mean_ and floor_sd_ instead of recomputing them per visit.
  FloorWindow w;
  w.m = static_cast<std::size_t>(options_.background_bins);
  w.g = static_cast<std::size_t>(options_.gap_bins);
  w.noise = options_.noise_floor_counts;
  // The prefix sums hold window sums W = w y (prepare): 1/m and 1/w folded into one factor each.
  const double inv_m = 1.0 / static_cast<double>(w.m);
  const double inv_w = 1.0 / static_cast<double>(options_.smoothing_bins);
  w.inv_mw = inv_m * inv_w;
  w.inv_mww = w.inv_mw * inv_w;
  const std::size_t full = std::min(n_, std::max(start_, w.m + w.g));
  floor_head(full);
  if (options_.ring_down_trend)
    floor_trend(sum_.data(), sum_sq_.data(), sum_ky_.data(), sample_index_.data(), floor_mean_.data(),
                floor_sd_.data(), full, n_, w);
  else
    floor_plain(sum_.data(), sum_sq_.data(), floor_mean_.data(), floor_sd_.data(), full, n_, w);
  mark_above(smoothed_.data(), floor_mean_.data(), floor_sd_.data(), options_.candidate_threshold,
             above_candidate_.data(), start_, n_);
}

// Samples start_..to have fewer than background_bins samples between the ring-down's end and their
// gap (a long range setting, where the ring-down is a few bins): the window is what there is, its
// plain mean and spread (too few samples for a trend).
void FirstReturnDetector::floor_head(std::size_t to) {
  const double inv_w = 1.0 / static_cast<double>(options_.smoothing_bins);
  const auto g = static_cast<std::size_t>(options_.gap_bins);
  const auto guard = static_cast<std::size_t>(options_.guard_bins);
  for (std::size_t i = start_; i < to; ++i) {
    const std::size_t b = i - g, a = std::min(b - kMinHeadWindow, ring_down_end_ + guard);
    const double inv_mw = inv_w / static_cast<double>(b - a);
    const double mean = (sum_[b] - sum_[a]) * inv_mw;
    const double var = std::max(0.0, (sum_sq_[b] - sum_sq_[a]) * inv_mw * inv_w - mean * mean);
    floor_mean_[i] = mean;
    floor_sd_[i] = std::sqrt(var) + options_.noise_floor_counts;
  }
}

double FirstReturnDetector::rising_edge(std::size_t peak, std::size_t lowest, double floor) const {
  const double half = floor + options_.edge_fraction * (smoothed_[peak] - floor);
  std::size_t j = peak;
  while (j > lowest && j > 0 && smoothed_[j - 1] >= half) --j;
  if (j == 0 || smoothed_[j] == smoothed_[j - 1]) return static_cast<double>(j);
  return static_cast<double>(j - 1) + (half - smoothed_[j - 1]) / (smoothed_[j] - smoothed_[j - 1]);
}

std::optional<FirstReturnDetector::Onset> FirstReturnDetector::first_onset(std::size_t from,
                                                                           std::size_t to) const {
  const auto q = static_cast<std::size_t>(options_.min_width_bins);
  const auto g = static_cast<std::size_t>(options_.gap_bins);
  if (n_ < q) return std::nullopt;
  to = std::min(to, n_ - q);
  from = std::max(from, start_);
  const std::uint8_t* above = above_candidate_.data();
  for (std::size_t i = from; i < to; ++i) {
    // The next sample above its own level (compute_floor marked them), then the rest of the run
    // against that sample's level.
    const void* hit = std::memchr(above + i, 1, to - i);
    if (hit == nullptr) break;
    i = static_cast<std::size_t>(static_cast<const std::uint8_t*>(hit) - above);
    const double mu = floor_mean_[i], sd = floor_sd_[i];
    const double level = mu + options_.candidate_threshold * sd;
    std::size_t k = 1;
    while (k < q && smoothed_[i + k] > level) ++k;
    if (k < q) continue;
    // The echo's peak, then the rising edge at mu + fraction * (peak - mu).
    const std::size_t end = std::min(n_, i + static_cast<std::size_t>(options_.peak_window_bins));
    std::size_t peak = i;
    for (std::size_t j = i + 1; j < end; ++j) {
      if (smoothed_[j] > smoothed_[peak]) peak = j;
    }
    // Within the profile's own noise (only where the far half is noise at or under the local floor:
    // a far half full of returns, e.g. a short range setting, says nothing about the noise).
    if (far_median_ <= mu + sd && smoothed_[peak] < far_level_) continue;
    if (in_near_field(peak)) continue;
    return Onset{rising_edge(peak, i > g ? i - g : 0, mu), (smoothed_[peak] - mu) / sd};
  }
  return std::nullopt;
}

std::optional<FirstReturnDetector::Onset> FirstReturnDetector::strongest_in(std::size_t from, std::size_t to,
                                                                            double threshold,
                                                                            const GatePrior& prior) const {
  const auto g = static_cast<std::size_t>(options_.gap_bins);
  to = std::min(to, n_);
  from = std::max(from, start_);
  std::optional<std::size_t> best;
  double best_score = -INFINITY, best_z = 0.0, best_mu = 0.0;
  const double inv_sd = prior.sd_bins > 0.0 ? 1.0 / prior.sd_bins : 0.0;
  for (std::size_t i = from; i < to; ++i) {
    const double z = (smoothed_[i] - floor_mean_[i]) / floor_sd_[i];
    if (!(z > threshold && z > best_score)) continue;  // the score is at most z
    const double at = static_cast<double>(i);
    const double d =
        std::min(std::abs(at - prior.centre_bin), std::abs(at - prior.other_centre_bin)) * inv_sd;
    const double score = z - 0.5 * d * d;
    // Inside the gate a smaller margin over the near field than a new return needs.
    if (score > best_score && !(near_field_in_gate_ && in_near_field(i, true))) {
      best = i;
      best_score = score;
      best_z = z;
      best_mu = floor_mean_[i];
    }
  }
  if (!best) return std::nullopt;
  return Onset{rising_edge(*best, *best > g ? *best - g : 0, best_mu), best_z};
}

std::optional<FirstReturnDetector::Onset> FirstReturnDetector::first_return_of_copy(double edge_bin) const {
  if (tolerance_bins_ <= 0.0) return std::nullopt;
  for (const double order : {2.0, 3.0}) {
    const double centre = edge_bin / order;
    if (centre + tolerance_bins_ < static_cast<double>(start_)) continue;
    const auto from = static_cast<std::size_t>(std::max(0.0, std::floor(centre - tolerance_bins_)));
    const auto to = static_cast<std::size_t>(std::max(0.0, std::ceil(centre + tolerance_bins_))) + 1;
    if (auto c = first_onset(from, to)) {
      if (std::abs(c->edge_bin - centre) <= tolerance_bins_) return c;
    }
  }
  return std::nullopt;
}

std::size_t FirstReturnDetector::collect_candidates(std::array<Onset, kMaxCandidates>& out) const {
  std::size_t count = 0;
  std::size_t from = start_;
  while (count < kMaxCandidates) {
    const auto c = first_onset(from, n_);
    if (!c) break;
    out[count++] = *c;
    // Past this return: its rise plus the peak window.
    from = static_cast<std::size_t>(std::max(0.0, c->edge_bin)) +
           static_cast<std::size_t>(options_.peak_window_bins);
  }
  return count;
}

std::size_t FirstReturnDetector::pings_that_saw(double range_m, std::size_t pings) const {
  std::size_t saw = 0;
  for (std::size_t p = 0; p < std::min(pings, kRememberedPings); ++p) {
    bool seen = false;
    for (std::size_t j = 0; j < previous_count_[p] && !seen; ++j)
      seen = std::abs(previous_m_[p][j] - range_m) <= options_.gate_m;
    saw += seen ? 1 : 0;
  }
  return saw;
}

RangeDetection FirstReturnDetector::detect(const SonarProfile& profile) {
  const ProfileFault fault = detail::check_profile(profile, min_samples());
  if (fault != ProfileFault::None) return detail::bad_profile(fault);
  begin_ping(profile);
  prepare(profile);
  const double step = profile.range_step_m();
  tolerance_bins_ = options_.multipath_tolerance_m / step;
  std::array<Onset, kMaxCandidates> candidates{};
  const std::size_t count = collect_candidates(candidates);
  Pick pick = options_.track && track_m_ ? follow_track(profile, candidates, count, step)
                                         : acquire(candidates, count, step);
  if (pick.onset) prefer_first_return(pick, step);
  remember_candidates(candidates, count, step);
  learn_near_field(pick, step);
  if (!pick.onset || (pick.tentative && options_.track && !options_.report_lone_returns)) {
    ++track_age_;
    return RangeDetection{};
  }
  return report(profile, pick);
}

FirstReturnStages FirstReturnDetector::stages(const SonarProfile& profile) {
  FirstReturnStages s;
  if (detail::check_profile(profile, min_samples()) != ProfileFault::None) return s;
  prepare(profile);
  tolerance_bins_ = options_.multipath_tolerance_m / profile.range_step_m();
  std::array<Onset, kMaxCandidates> candidates{};
  const std::size_t count = collect_candidates(candidates);
  s.start = start_;
  for (std::size_t i = start_; i < n_; ++i) {
    s.smoothed.push_back(smoothed_[i]);
    s.floor_mean.push_back(floor_mean_[i]);
    s.candidate_level.push_back(floor_mean_[i] + options_.candidate_threshold * floor_sd_[i]);
    s.acquire_level.push_back(floor_mean_[i] + options_.acquire_threshold * floor_sd_[i]);
  }
  s.far_level = far_level_;
  for (std::size_t k = 0; k < count; ++k) s.candidate_bins.push_back(candidates[k].edge_bin);
  return s;
}

// A seek or a paused log drops the track and the scan's history; so does a track gone stale.
void FirstReturnDetector::begin_ping(const SonarProfile& profile) {
  if (last_t_s_ && std::abs(profile.t_s - *last_t_s_) > options_.max_gap_s) {
    predictor_.reset();
    track_m_.reset();
    slope_m_per_rad_ = 0.0;
    previous_count_ = {};
  }
  last_t_s_ = profile.t_s;
  if (track_m_ && track_age_ > options_.max_track_age) track_m_.reset();
  if (!track_m_) track_fitted_ = false;
}

FirstReturnDetector::Gate FirstReturnDetector::track_gate(const SonarProfile& profile, double step) {
  Gate gate;
  gate.half_width = (options_.gate_m + options_.gate_growth_m * track_age_) / step;
  // Prediction along the scan: the wall range changes smoothly with the head angle (by at most
  // the vehicle's offset from the axis per radian), so the last confirmed range is carried on
  // with the slope between the last two confirmed ones.
  const double turned = std::remainder(profile.angle_rad - track_angle_rad_, 2.0 * std::numbers::pi);
  // With the scan's fit (recency-weighted over the last turn): while the last confirmed range is
  // fresh (at most kAnchorMaxAge pings old) it is carried on by the fit's change between its head
  // angle and this one; an older one is stale and the fit's own value is the centre.
  if (options_.predict_along_scan) gate.scan = predictor_.fit();
  if (gate.scan) ++diagnostics_.predicted_gates;
  double centre_m = *track_m_ + slope_m_per_rad_ * turned;
  // A second centre: the fit's own value, while the gate is anchored on the last range. When that
  // range was a wrong pick (an interference ping's), the gate still covers where the turn says the
  // wall is; the gate spans both centres.
  double other_m = centre_m;
  // The pick's prior spread about the nearer centre, with the fit: its rms on top of
  // gate_prior_sd_m. Without one (no pipe wall seen over the last turn) the expected range is only
  // the last one, and the gate's largest z is taken (no prior: 0).
  if (gate.scan) {
    other_m = gate.scan->at(profile.angle_rad);
    centre_m = track_age_ <= kAnchorMaxAge ? *track_m_ + other_m - gate.scan->at(track_angle_rad_) : other_m;
    gate.prior_sd_m = std::hypot(options_.gate_prior_sd_m, gate.scan->rms_m);
  }
  gate.centre = std::min(centre_m, other_m) / step;
  gate.centre_far = std::max(centre_m, other_m) / step;
  gate.lo = std::max(0.0, std::floor(gate.centre - gate.half_width));
  return gate;
}

FirstReturnDetector::Pick FirstReturnDetector::follow_track(
    const SonarProfile& profile, const std::array<Onset, kMaxCandidates>& candidates, std::size_t count,
    double step) {
  const Gate gate = track_gate(profile, step);
  Pick pick;
  pick.scan_fits = gate.scan.has_value();
  // Multipath copies only ever come after the first return: a nearer return that the previous
  // ping saw too means the track is on a copy, or the wall came closer. A return of one ping
  // alone, however strong, is not taken over the track (interference).
  // A fainter one (candidate strength) that both previous pings saw: a wall that persists three
  // pings (the track on a far wall's echo or a late copy, taken while the near wall was faint).
  for (std::size_t k = 0; k < count && !pick.onset && candidates[k].edge_bin < gate.lo; ++k) {
    const double r = candidates[k].edge_bin * step;
    if ((candidates[k].peak_z >= options_.acquire_threshold && pings_that_saw(r, 1) > 0) ||
        (candidates[k].peak_z >= options_.candidate_threshold &&
         pings_that_saw(r, kRememberedPings) == kRememberedPings)) {
      pick.onset = candidates[k];
      pick.confirming = true;
      ++diagnostics_.jumps;
    }
  }
  if (!pick.onset) {
    // The lower threshold only where the fit's prior weighs the pick (no prior: the gate's largest z).
    const bool predicted = pick.scan_fits && options_.gate_prior_sd_m > 0.0;
    const GatePrior prior{gate.centre, gate.centre_far,
                          options_.gate_prior_sd_m > 0.0 ? gate.prior_sd_m / step : 0.0};
    // Only a track that no scan fit has held: a pipe wall whose fit lapses for a few pings is not
    // judged against the near field again (its faint echoes would be lost).
    track_fitted_ = track_fitted_ || pick.scan_fits;
    near_field_in_gate_ = !track_fitted_ && near_field_.pings() >= options_.near_field.gate_warm_up_pings;
    pick.onset =
        strongest_in(static_cast<std::size_t>(gate.lo),
                     static_cast<std::size_t>(std::max(0.0, gate.centre_far + gate.half_width)) + 1,
                     predicted ? options_.predicted_gated_threshold : options_.gated_threshold, prior);
    near_field_in_gate_ = false;
    if (pick.onset) {
      ++diagnostics_.gated;
      pick.confirming = pick.onset->peak_z >= options_.candidate_threshold;
    }
  }
  // A strong return of two pings beyond the gate: the wall moved, or the track was lost on
  // interference. Not while the last turn's ranges make one smooth wall (the scan fit): then the
  // gate keeps looking until the track is dropped (max_track_age) and acquisition starts over.
  if (!pick.onset && !gate.scan) {
    for (std::size_t k = 0; k < count; ++k) {
      if (candidates[k].peak_z >= options_.strong_threshold &&
          pings_that_saw(candidates[k].edge_bin * step, 1) > 0) {
        pick.onset = candidates[k];
        pick.confirming = true;
        ++diagnostics_.jumps;
        break;
      }
    }
  }
  return pick;
}

// Acquisition: the first candidate that is strong on its own or that one of the two previous
// pings saw too (a faint wall seldom clears candidate_threshold in consecutive pings; interference
// at the same range two pings apart is as rare as in consecutive ones).
FirstReturnDetector::Pick FirstReturnDetector::acquire(const std::array<Onset, kMaxCandidates>& candidates,
                                                       std::size_t count, double step) {
  Pick pick;
  for (std::size_t k = 0; k < count && !pick.onset; ++k) {
    const double r = candidates[k].edge_bin * step;
    // A return of this ping alone is reported but starts no track: the gate's low threshold
    // would follow noise about a lone far echo or burst for up to max_track_age pings.
    const bool seen_before = pings_that_saw(r, kRememberedPings) > 0;
    if (candidates[k].peak_z >= options_.acquire_threshold || seen_before) {
      pick.onset = candidates[k];
      pick.confirming = true;
      pick.tentative = !seen_before;
      ++diagnostics_.acquired;
    }
  }
  return pick;
}

// A copy's first return: while the last turn's fit says where the wall is (the gate came from
// it), a return at half or a third of the pick that this ping alone has is an interference spike
// there, not the wall (taking it would also put a wrong point into the fit).
void FirstReturnDetector::prefer_first_return(Pick& pick, double step) {
  const auto wall = first_return_of_copy(pick.onset->edge_bin);
  if (wall && (!pick.scan_fits || pings_that_saw(wall->edge_bin * step, 1) > 0)) {
    pick.onset = wall;
    pick.confirming = true;
    ++diagnostics_.multipath;
  }
}

void FirstReturnDetector::learn_near_field(const Pick& pick, double step) {
  std::size_t from = 0, to = 0;
  if (pick.onset && pick.scan_fits && pick.confirming) {
    const double half = options_.gate_m / step;
    from = static_cast<std::size_t>(std::max(0.0, pick.onset->edge_bin - half));
    to = static_cast<std::size_t>(std::max(0.0, pick.onset->edge_bin + half)) +
         static_cast<std::size_t>(options_.peak_window_bins);
  }
  near_field_.learn(std::span<const double>(smoothed_.data(), n_), from, to);
}

void FirstReturnDetector::remember_candidates(const std::array<Onset, kMaxCandidates>& candidates,
                                              std::size_t count, double step) {
  previous_m_[1] = previous_m_[0];
  previous_count_[1] = previous_count_[0];
  previous_count_[0] = count;
  for (std::size_t k = 0; k < count; ++k) previous_m_[0][k] = candidates[k].edge_bin * step;
}

RangeDetection FirstReturnDetector::report(const SonarProfile& profile, const Pick& pick) {
  const Onset& found = *pick.onset;
  RangeDetection out;
  out.status = RangeStatus::Ok;
  out.bin = std::clamp(found.edge_bin, 0.0, static_cast<double>(n_ - 1));
  out.range_m = profile.sample_range_m(*out.bin);
  out.strength = found.peak_z;
  out.confidence = std::clamp(found.peak_z / (2.0 * options_.acquire_threshold), 0.0, 1.0);
  // Only a return of candidate strength moves the track: weak gated returns are reported but do
  // not drag the gate (a chain of noise picks would walk it off the wall); the gate still widens
  // by gate_growth_m per ping until a strong return confirms the wall again.
  if (!pick.tentative && (pick.confirming || !track_m_))
    move_track(profile, *out.range_m, found.peak_z, pick.confirming);
  track_age_ = pick.confirming ? 0 : track_age_ + 1;
  return out;
}

void FirstReturnDetector::move_track(const SonarProfile& profile, double range_m, double peak_z,
                                     bool confirming) {
  const double turned = std::remainder(profile.angle_rad - track_angle_rad_, 2.0 * std::numbers::pi);
  // A slope only from two confirmed ranges a few steps apart (a head step is 0.01-0.2 rad).
  // Averaged with the previous slope: two ranges a step apart give a noisy difference.
  // Only between two returns of acquisition strength: weak ones are too noisy to give a slope.
  const bool strong = peak_z >= options_.acquire_threshold;
  if (track_m_ && strong && track_strong_ && std::abs(turned) > 1e-6 &&
      std::abs(turned) <= options_.max_slope_span_rad)
    slope_m_per_rad_ = std::clamp(0.5 * (slope_m_per_rad_ + (range_m - *track_m_) / turned),
                                  -options_.max_slope_m_per_rad, options_.max_slope_m_per_rad);
  else
    slope_m_per_rad_ = 0.0;
  track_m_ = range_m;
  track_angle_rad_ = profile.angle_rad;
  if (confirming) predictor_.add(profile.angle_rad, range_m);
  track_strong_ = strong;
}

}  // namespace pipescan::core
