#pragma once
// Ours: the first wall return of a Ping360 profile, found on the raw intensity against a trailing,
// ring-down-compensated noise floor and the log's learnt near field, refined to a sub-bin rising edge,
// with the previous pings as a track whose gate the last turn's scan fit centres.
// Ok: range = edge bin * dr, confidence = peak z / (2 acquire_threshold) clipped to [0, 1]; NoReturn
// when nothing passes; BadProfile per ProfileFault. Steps and measurements: docs/range-extraction.md.
// Not thread-safe (owns scratch and the track); allocation-free per profile up to capacity_samples.
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/sonar/near_field_model.h"
#include "pipescan/core/sonar/range_detection.h"
#include "pipescan/core/sonar/scan_range_predictor.h"
#include "pipescan/core/sonar/sonar_profile.h"

namespace pipescan::core {

struct FirstReturnDetectorOptions {
  // Never look nearer than this (m). 0.03 m = the paper's n0 at 1.5 mm/bin. >= 0.
  double min_range_m = 0.03;
  // The saturated ring-down ends where the intensity first falls below this (counts, 1..255).
  int ring_down_level = 200;
  // Samples skipped after the ring-down's end (its last, still steep, tail). >= 0.
  int guard_bins = 5;
  // Box filter length (samples): about one transmit pulse plus the receiver response. 1..63.
  int smoothing_bins = 3;
  // Trailing window for the local noise floor (samples). Longer: steadier floor, slower to follow
  // the ring-down tail. 4..255.
  int background_bins = 24;
  // Samples between that window and the tested sample, so a rising edge does not raise its own
  // floor. 0..63.
  int gap_bins = 3;
  // Added to the window's standard deviation (counts): keeps z finite over all-zero floors. > 0.
  double noise_floor_counts = 2.0;
  // Consecutive samples of z above the threshold for an onset. 1 (the smoothing already spans a
  // pulse); 2 rejects more speckle and misses short faint echoes. 1..63.
  int min_width_bins = 1;
  // z a return needs when there is no track. Lower finds fainter walls and more speckle. > 0.
  double acquire_threshold = 4.0;
  // z of a candidate return: acquired without a track when the previous ping had a candidate within
  // gate_m of it; inside the gate, a return this strong keeps the track alive. (0, acquire_threshold].
  double candidate_threshold = 2.5;
  // z a return needs inside the track gate (a few cm: few noise samples compete). <= acquire_threshold.
  double gated_threshold = 1.0;
  // z a return needs inside a gate that the scan fit centres (predict_along_scan qualifies) while
  // gate_prior_sd_m > 0: the last turn puts the wall within about a centimetre and the pick is
  // weighed by its distance from there, so fainter evidence there is still the wall far more often
  // than noise (a faded echo; measured in docs/range-extraction.md). Meant to be below
  // gated_threshold. <= acquire_threshold.
  double predicted_gated_threshold = 0.5;
  // Peak z for a jump beyond the gate while a track exists (seen in two pings). >= acquire_threshold.
  double strong_threshold = 8.0;
  // Where on the rise the edge is put: 0.5 = half peak (the echo onset for a symmetric pulse). (0, 1).
  double edge_fraction = 0.5;
  // Samples after the onset searched for the echo's peak. 1..255.
  int peak_window_bins = 8;
  // Use the previous pings (the gate). false: every ping on its own with acquire_threshold.
  bool track = true;
  // Gate half-width (m) right after a ping with a range, and its growth per ping without one (m). > 0, >= 0.
  double gate_m = 0.02;
  double gate_growth_m = 0.01;
  // With the scan fit (predict_along_scan) the pick inside the gate is the return of largest
  // z - d^2 / 2, d its distance from the expected range in units of hypot(gate_prior_sd_m, the
  // fit's rms); without a fit, or 0 here, the largest z (no prior). >= 0 (m).
  double gate_prior_sd_m = 0.01;
  // Pings without a candidate-strength return in the gate after which the track is dropped (a
  // track living on weak returns alone would wander off on noise). >= 0.
  int max_track_age = 12;
  // Seconds between pings after which the track is dropped (a seek, a paused log). > 0.
  double max_gap_s = 1.0;
  // Double-bounce check: a return at range r whose profile also holds a return of z >=
  // candidate_threshold at r / 2 (or r / 3) within multipath_tolerance_m is the wall-vehicle-wall
  // copy (it arrives at exactly twice, three times the first return's range); the nearer return is
  // the wall. 0 disables. >= 0.
  double multipath_tolerance_m = 0.01;
  // Profile-wide noise floor: a candidate (not a return inside the track gate, where few noise
  // samples compete) must also reach median + far_noise_sigmas * (s + noise_floor_counts) of the
  // raw samples in the profile's far half (past a pipe wall: noise and late multipath, which the
  // median ignores), s = max(1.4826 MAD, q84 - median) (over half the samples on a floor clipped
  // to 0 make the MAD 0, not the 84th percentile), wherever that median is not above the local
  // floor (mu + sd; a far half full of returns says nothing about the noise). Rejects the
  // local-window false alarms of a noisy floor that the trailing window alone lets through.
  // 0 disables. >= 0.
  double far_noise_sigmas = 3.0;
  // The trailing window's floor is a least-squares line extrapolated to the tested sample when it
  // falls (the ring-down tail), and its spread includes the extrapolation's; false: the window's
  // mean and standard deviation (which lag a decaying floor by slope * (background_bins / 2 +
  // gap_bins) counts: 10-20 counts at a 0.2-0.25 m wall at 1 m range, as much as a weak echo).
  bool ring_down_trend = true;
  // Gate centre: the last confirmed range carried on along the scan with the slope dr/d(head
  // angle) between the last two confirmed ranges (both of acquire_threshold strength; averaged
  // with the slope before), when they are at most max_slope_span_rad apart;
  // the slope is clipped to +/- max_slope_m_per_rad (a vehicle e off the axis of a round pipe gives
  // |dr/dphi| <= e). 0 = no slope (the gate stays on the last range). >= 0 each.
  double max_slope_m_per_rad = 0.0;
  double max_slope_span_rad = 0.5;
  // Gate centre from the scan (scan_range_predictor.h): the range expected at this head angle from
  // a fit of the last turn's confirmed ranges (smooth and nearly sinusoidal inside a pipe), when it
  // has prediction_min_points covering three quadrants within prediction_max_rms_m; else the last
  // confirmed range (with the slope above). The gate's width is unchanged. 6..64, > 0.
  bool predict_along_scan = true;
  int prediction_min_points = 12;
  double prediction_max_rms_m = 0.015;
  // The near field learnt from the log (near_field_model.h): a candidate must reach its level, and a
  // pick inside the gate of a track no scan fit has held its gate level, where it covers the profile.
  NearFieldModelOptions near_field;
  // Report a return that no earlier ping had (an acquisition on one ping alone). false: such a ping
  // is no return (it still counts for the next ping's acquisition): a wall is continuous across
  // beams, while interference, fish and near-field speckle seldom repeat at one range.
  bool report_lone_returns = false;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, FirstReturnDetectorOptions& o) {
  v("min_range_m", o.min_range_m);
  v("ring_down_level", o.ring_down_level);
  v("guard_bins", o.guard_bins);
  v("smoothing_bins", o.smoothing_bins);
  v("background_bins", o.background_bins);
  v("gap_bins", o.gap_bins);
  v("noise_floor_counts", o.noise_floor_counts);
  v("min_width_bins", o.min_width_bins);
  v("acquire_threshold", o.acquire_threshold);
  v("candidate_threshold", o.candidate_threshold);
  v("gated_threshold", o.gated_threshold);
  v("predicted_gated_threshold", o.predicted_gated_threshold);
  v("strong_threshold", o.strong_threshold);
  v("edge_fraction", o.edge_fraction);
  v("peak_window_bins", o.peak_window_bins);
  v("track", o.track);
  v("gate_m", o.gate_m);
  v("gate_growth_m", o.gate_growth_m);
  v("gate_prior_sd_m", o.gate_prior_sd_m);
  v("max_track_age", o.max_track_age);
  v("max_gap_s", o.max_gap_s);
  v("multipath_tolerance_m", o.multipath_tolerance_m);
  v("far_noise_sigmas", o.far_noise_sigmas);
  v("ring_down_trend", o.ring_down_trend);
  v("max_slope_m_per_rad", o.max_slope_m_per_rad);
  v("max_slope_span_rad", o.max_slope_span_rad);
  v("predict_along_scan", o.predict_along_scan);
  v("prediction_min_points", o.prediction_min_points);
  v("prediction_max_rms_m", o.prediction_max_rms_m);
  v("report_lone_returns", o.report_lone_returns);
  v.table("near_field", o.near_field);
}

std::vector<std::string> validate(const FirstReturnDetectorOptions& options);  // empty = valid

struct FirstReturnDetectorDiagnostics {
  std::size_t capacity_samples = 0;  // longest profile the buffers hold without growing
  std::size_t buffer_growths = 0;    // reallocations because a longer profile came
  std::size_t gated = 0;             // ranges found inside the track gate
  std::size_t acquired = 0;          // ranges found with no track
  std::size_t jumps = 0;             // strong returns taken outside the gate
  std::size_t multipath = 0;         // double/triple-bounce copies replaced by their first return
  std::size_t predicted_gates = 0;   // gates centred on the scan prediction
};

// Everything the detector remembers between pings (its track, the last two pings' candidates and the
// scan predictor); state() and restore() for playback seeks. The per-sample buffers are scratch.
struct FirstReturnDetectorState {
  static constexpr std::size_t kMaxCandidates = 8;
  static constexpr std::size_t kRememberedPings = 2;
  std::optional<double> track_m;
  double track_angle_rad = 0.0;
  double slope_m_per_rad = 0.0;
  bool track_strong = false;
  int track_age = 0;
  std::array<std::array<double, kMaxCandidates>, kRememberedPings> previous_m{};
  std::array<std::size_t, kRememberedPings> previous_count{};
  std::optional<double> last_t_s;
  ScanRangePredictor predictor;
  NearFieldModel near_field;
  bool track_fitted = false;
};

// Every intermediate signal of one profile, for the viewer's A-scan (allocates). Counts, per sample
// from start (the first searched); the candidates are rising-edge bins of the whole profile.
struct FirstReturnStages {
  std::size_t start = 0;
  std::vector<double> smoothed, floor_mean, candidate_level, acquire_level;
  double far_level = 0.0;  // the profile-wide level a candidate's peak must reach
  std::vector<double> candidate_bins;
};

class FirstReturnDetector {
 public:
  static constexpr std::size_t kDefaultCapacitySamples = 2048;
  static constexpr int kMaxSmoothingBins = 63;  // the largest smoothing_bins

  // Throws std::invalid_argument when validate(options) is not empty.
  explicit FirstReturnDetector(const FirstReturnDetectorOptions& options = {},
                               std::size_t capacity_samples = kDefaultCapacitySamples);

  // One profile in, one detection out; updates the track. Allocates only for a profile longer than
  // any before (diagnostics().buffer_growths).
  RangeDetection detect(const SonarProfile& profile);
  // The stages of detect() on this profile (the track and its gate excepted); the track is not touched.
  FirstReturnStages stages(const SonarProfile& profile);
  // Forgets the track (a new log, a seek).
  void reset();
  FirstReturnDetectorState state() const;
  void restore(const FirstReturnDetectorState& state);

  // Fewest samples a profile needs.
  std::size_t min_samples() const;
  const FirstReturnDetectorOptions& options() const { return options_; }
  const FirstReturnDetectorDiagnostics& diagnostics() const { return diagnostics_; }

 private:
  struct Onset {
    double edge_bin = 0.0;
    double peak_z = 0.0;
  };
  void prepare(const SonarProfile& profile);
  // The local floor (floor_mean_, floor_sd_) of every searched sample (start_..n_), from the
  // trailing window (trend-compensated with ring_down_trend).
  void compute_floor();
  // The shortest floor window of the samples right after the ring-down (samples).
  static constexpr std::size_t kMinHeadWindow = 4;
  // The floor of samples start_..to, whose window starts at the ring-down's end (compute_floor).
  void floor_head(std::size_t to);
  // Every per-sample buffer sized for profiles of up to `samples` (capacity_samples in diagnostics).
  void size_buffers(std::size_t samples);
  static constexpr std::size_t kMaxCandidates = FirstReturnDetectorState::kMaxCandidates;
  // Returns of z >= candidate_threshold, first first, each past the previous one's peak window.
  std::size_t collect_candidates(std::array<Onset, kMaxCandidates>& out) const;
  // How many of the last `pings` pings (1..kRememberedPings) had a candidate within gate_m of range_m.
  std::size_t pings_that_saw(double range_m, std::size_t pings) const;
  static constexpr std::size_t kRememberedPings = FirstReturnDetectorState::kRememberedPings;
  // First sample from..to whose z stays above candidate_threshold for min_width_bins samples.
  std::optional<Onset> first_onset(std::size_t from, std::size_t to) const;
  // Where the gate expects the wall: two centres (bins; the same twice for one) and the prior's
  // spread about the nearer one (bins; 0 = no prior).
  struct GatePrior {
    double centre_bin = 0.0, other_centre_bin = 0.0;
    double sd_bins = 0.0;
  };
  // Of the samples in from..to with z above threshold, the one of largest z - d^2 / 2, d its
  // distance from the nearer centre in prior spreads (the log-posterior of a unit-amplitude echo
  // there, up to constants): a faint echo near the expected range beats a noise peak at the gate's
  // edge.
  std::optional<Onset> strongest_in(std::size_t from, std::size_t to, double threshold,
                                    const GatePrior& prior) const;
  // The return at 1/2 or 1/3 of edge_bin (double/triple bounce check), if there is one.
  std::optional<Onset> first_return_of_copy(double edge_bin) const;
  // Where y crosses floor + edge_fraction (y[peak] - floor) going back from peak (not below lowest).
  double rising_edge(std::size_t peak, std::size_t lowest, double floor) const;

  // detect()'s pick and how it bears on the track.
  struct Pick {
    std::optional<Onset> onset;
    bool confirming = false;  // moves the track and feeds the scan predictor
    bool scan_fits = false;   // the gate came from a qualifying fit of the last turn
    bool tentative = false;   // acquired on this ping alone: reported, but no track yet
  };
  // This ping's track gate (bins of the current profile) and the scan fit behind it, if any.
  struct Gate {
    double half_width = 0.0;
    double centre = 0.0, centre_far = 0.0;  // the nearer and the farther of the two centres
    double lo = 0.0;                        // first bin searched
    double prior_sd_m = 0.0;                // the pick's prior spread with the fit (0: none)
    std::optional<ScanRangeFit> scan;
  };
  // detect()'s steps, in order.
  void begin_ping(const SonarProfile& profile);
  Gate track_gate(const SonarProfile& profile, double step);
  // With a track: a nearer confirmed return, else the gate's best, else a strong jump.
  Pick follow_track(const SonarProfile& profile, const std::array<Onset, kMaxCandidates>& candidates,
                    std::size_t count, double step);
  Pick acquire(const std::array<Onset, kMaxCandidates>& candidates, std::size_t count, double step);
  // Replaces a double/triple-bounce pick by its first return.
  void prefer_first_return(Pick& pick, double step);
  void remember_candidates(const std::array<Onset, kMaxCandidates>& candidates, std::size_t count,
                           double step);
  RangeDetection report(const SonarProfile& profile, const Pick& pick);  // updates the track
  void move_track(const SonarProfile& profile, double range_m, double peak_z, bool confirming);
  // Adds this ping to the near-field model, except around a wall the scan fit confirms.
  void learn_near_field(const Pick& pick, double step);
  // A return peaking at `peak` that does not stand above the learnt near field (a new return's level,
  // or a gated pick's).
  bool in_near_field(std::size_t peak, bool gated = false) const {
    return peak < near_field_.bins() &&
           smoothed_[peak] < (gated ? near_field_.gate_level(peak) : near_field_.level(peak));
  }

  FirstReturnDetectorOptions options_;
  FirstReturnDetectorDiagnostics diagnostics_;
  std::vector<std::uint8_t> padded_;           // the profile with its edge samples repeated (prepare)
  std::vector<double> smoothed_;               // y
  std::vector<double> window_sum_;             // W: the smoothing's window sums (exact integers)
  std::vector<double> sum_;                    // prefix sums of W = w y (exact integers)
  std::vector<double> sum_sq_;                 // prefix sums of W^2
  std::vector<double> sum_ky_;                 // prefix sums of i * W
  std::vector<double> floor_mean_;             // the floor expected at each sample (counts)
  std::vector<double> floor_sd_;               // its spread, + noise_floor_counts
  std::vector<std::uint8_t> above_candidate_;  // 1 where z > candidate_threshold (compute_floor)
  std::vector<double> sample_index_;           // k at index k, for compute_floor's vectorised trend
  std::size_t n_ = 0;                          // samples of the current profile
  std::size_t start_ = 0;                      // first sample searched
  std::size_t ring_down_end_ = 0;              // first sample below ring_down_level
  double tolerance_bins_ = 0.0;                // multipath_tolerance_m in samples of the current profile
  double far_level_ = 0.0;   // profile-wide noise level a candidate's peak must reach (counts)
  double far_median_ = 0.0;  // median of the far half (counts)

  std::optional<double> track_m_;  // last confirmed range (m)
  double track_angle_rad_ = 0.0;   // its head angle
  double slope_m_per_rad_ = 0.0;   // dr / d(head angle) between the last two confirmed ranges
  bool track_strong_ = false;      // the last confirmed return reached acquire_threshold
  int track_age_ = 0;
  // The candidates (m) of the previous ping [0] and of the one before [1].
  std::array<std::array<double, kMaxCandidates>, kRememberedPings> previous_m_{};
  std::array<std::size_t, kRememberedPings> previous_count_{};
  std::optional<double> last_t_s_;
  ScanRangePredictor predictor_;  // the last turn's confirmed ranges
  NearFieldModel near_field_;     // what this log's near field holds, per setting
  bool near_field_in_gate_ = false;  // strongest_in judges against near_field_
  bool track_fitted_ = false;        // a scan fit has held the current track
};

}  // namespace pipescan::core
