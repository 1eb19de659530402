#pragma once
// Defects along the pipe from fitted sections (section_fit.h, base applied), one section in at a
// time in station order: constriction (area loss, or deflection of a round section, beyond a threshold
// over a minimum length), elliptical deformation (PACP DFE: ovality with two symmetric opposite lobes)
// and a local inward bulge / dent (PACP DFBI). Neighbours of one type are merged; a defect is emitted
// when it closes, graded or "possible" by its margin over the threshold in standard uncertainties.
// Unreliable sections neither extend nor break one. Rules: docs/inspection.md. Allocation-free.
#include <array>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "pipescan/core/inspect/section_fit.h"

namespace pipescan::core {

// InsideNotMeasured: sections too thin in coverage to fit whose points lie inside the base circle; the
// stretch is flagged (where, how far) rather than dropped.
// Deposit: a settled deposit on the invert (the section fit's), not a deformation of the wall.
enum class DefectKind { Constriction, Elliptical, InwardBulge, InsideNotMeasured, Deposit };
constexpr std::size_t kDefectKinds = 5;

// "constriction", "deformation_elliptical", "deformation_inward_bulge", "wall_inside_not_measured",
// "deposit_settled"
std::string_view to_string(DefectKind kind);
// PACP code: DFE (deformed flexible, elliptical), DFBI (bulging, inverse curvature), MSC (shape/size
// change: PACP has no deformation code for a round, uniform reduction; see docs/inspection.md), DSZ
// (settled deposit, other: a sonar does not tell the material); none ("") for a stretch not measured.
std::string_view pacp_code(DefectKind kind);
// The metric max_value holds: "area_loss_pct", "ovality_pct", "local_deflection_pct",
// "median_radius_loss_pct" (100 (r_base - median point radius) / r_base), "deposit_area_pct" (100
// deposit area / nominal area: PACP records a deposit as the cross-section it takes).
std::string_view value_name(DefectKind kind);

struct DefectDetectorOptions {
  // Constriction: area loss (%) at or above which a section is constricted. 5 % of area is a 2.5 %
  // diameter loss, ~6 sigma of a 40-point section's D_mean noise at 3 mm range noise. > 0.
  double constriction_area_loss_pct = 5.0;
  // ... or deflection (%) of a round section (ovality below elliptical_ovality_pct): the 5 %
  // mandrel rule of flexible-pipe acceptance. > 0.
  double constriction_deflection_pct = 5.0;
  // Shortest constriction reported (m, between the first and last flagged section): shorter runs are
  // one noisy window. Sections come every quarter turn (0.07 m at 0.1 m/s, 9 deg, 15 Hz). >= 0.
  double constriction_min_length_m = 0.2;
  // Elliptical deformation: ASTM F1216 ovality (%) at or above which a section is oval. Noise alone
  // gives ~0.5 % at 3 mm range noise over 40 points. > 0.
  double elliptical_ovality_pct = 3.0;
  // Shortest elliptical deformation reported: the larger of this (m) and this many head turns of pipe
  // (one section's station span), between the first and last flagged section. The vehicle's wander
  // within a slow turn looks oval for about one turn; a deformed pipe stays oval. >= 0.
  double elliptical_min_length_m = 0.3;
  double elliptical_min_turns = 1.0;
  // The two minor-axis lobes must agree: |inward depth at one end - at the other| <= this fraction of
  // their mean (or 3 residual sigmas if larger). A one-sided push (a dent) is not an ellipse. (0, 2].
  double elliptical_lobe_asymmetry = 0.6;
  // Inward bulge: two neighbouring wall points at least this far inside the section's own fitted shape,
  // as % of D_base (2 % of 0.46 m = 9 mm). > 0.
  double inward_min_depth_pct = 2.0;
  // ... and at least this many residual sigmas of the section (noise-adaptive: a noisier sonar needs a
  // deeper dent to be sure). >= 0.
  double inward_noise_sigmas = 4.0;
  // Flagged sections of one type whose station spans (start..end of the window) are closer than this
  // (m) belong to one defect; overlapping windows always do, so a long helix pitch splits nothing. >= 0.
  double merge_gap_m = 0.3;
  // Severity grade 1..5 from max_value (%): grade g+2 from grade_limits_pct[g]. Ours, PACP-like
  // (PACP publishes no deformation-% grade table): < 5 -> 1, 5-10 -> 2, 10-20 -> 3, 20-30 -> 4, >= 30 -> 5.
  // Increasing.
  std::array<double, 4> grade_limits_pct = {5.0, 10.0, 20.0, 30.0};
  // A defect is graded only where some section exceeds its threshold by this many of its standard
  // uncertainties; a shallower one is listed as possible, ungraded (severity 0). >= 0.
  double flag_margin_sigmas = 1.0;
  // Deposit: a section's deposit at least this high (% of D_nominal), over at least this length (m).
  // A settled deposit lies over metres; a shorter flat run is one window's noise. > 0; >= 0.
  double deposit_min_height_pct = 2.0;
  double deposit_min_length_m = 0.3;
  // Deposit sections closer than this (m) are one deposit, its volume interpolated across: a deposit
  // lies over metres, and a window or two that missed its top does not end it. >= 0.
  double deposit_merge_gap_m = 1.0;
  // A wall flag at the invert (a dent at 4-8 o'clock, an oval with a vertical minor axis, a
  // constriction deepest there) within this distance (m) of a deposit is the deposit's end, where
  // its top slopes and the beam's footprint meets its ramp: it is dropped. So is a stretch not
  // measured inside a deposit. >= 0.
  double deposit_edge_m = 1.0;
};

// The fields as config keys (docs/formats.md): v(key, field) for each, v.table(name, nested) for a
// nested table, v.derived(key, field) for one set from the inputs, not from a config.
template <class V>
void visit_fields(V& v, DefectDetectorOptions& o) {
  v("constriction_area_loss_pct", o.constriction_area_loss_pct);
  v("constriction_deflection_pct", o.constriction_deflection_pct);
  v("constriction_min_length_m", o.constriction_min_length_m);
  v("elliptical_ovality_pct", o.elliptical_ovality_pct);
  v("elliptical_min_length_m", o.elliptical_min_length_m);
  v("elliptical_min_turns", o.elliptical_min_turns);
  v("elliptical_lobe_asymmetry", o.elliptical_lobe_asymmetry);
  v("inward_min_depth_pct", o.inward_min_depth_pct);
  v("inward_noise_sigmas", o.inward_noise_sigmas);
  v("merge_gap_m", o.merge_gap_m);
  v("grade_limits_pct", o.grade_limits_pct);
  v("flag_margin_sigmas", o.flag_margin_sigmas);
  v("deposit_min_height_pct", o.deposit_min_height_pct);
  v("deposit_min_length_m", o.deposit_min_length_m);
  v("deposit_merge_gap_m", o.deposit_merge_gap_m);
  v("deposit_edge_m", o.deposit_edge_m);
}

std::vector<std::string> validate(const DefectDetectorOptions& options);  // empty = valid

struct Defect {
  DefectKind kind = DefectKind::Constriction;
  double start_m = 0.0;        // station of the first flagged section (dent: first flagged point pair)
  double end_m = 0.0;          // station of the last
  double max_station_m = 0.0;  // where max_value was seen
  double max_value = 0.0;      // in value_name(kind)
  int clock = 12;          // 1..12: largest inward deviation (constriction), minor axis (DFE), dent centre
  int clock_opposite = 0;  // DFE: the other minor-axis end; 0 otherwise
  int severity = 1;        // 1..5 from grade_limits_pct; 0 when possible
  double max_deflection_pct = 0.0;  // over the defect's sections, for every kind
  double max_area_loss_pct = 0.0;
  std::size_t sections = 0;  // flagged sections merged into it
  // Standard uncertainties: of max_value, of the ends (a helix pitch's sampling), of the clock (h;
  // 0 for a constriction, which has none).
  double max_value_sd = 0.0;
  double start_sd_m = 0.0, end_sd_m = 0.0;
  double clock_sd_h = 0.0;
  // The largest (value - threshold) / sd over its sections; below flag_margin_sigmas: possible.
  double margin_sigmas = 0.0;
  bool possible = false;
  // Deposit: its top's mean height over its sections (m, % of D_nominal) and its volume along the pipe
  // (m^3, the sections' deposit areas integrated over station), with standard uncertainties. 0 for
  // other kinds.
  double height_m = 0.0, height_pct = 0.0, height_sd_pct = 0.0;
  double volume_m3 = 0.0, volume_sd_m3 = 0.0;
};
// "flagged" or "possible".
std::string_view status(const Defect& defect);

// The rule each kind followed, for output headers.
std::string describe_rules(const DefectDetectorOptions& options);

// What one section looked like to the detector (for sections.csv or debugging).
struct SectionVerdict {
  bool constricted = false;
  bool elliptical = false;
  bool inward_bulge = false;
  bool inside_not_measured = false;
  bool deposit = false;
};

// A defect being extended, section by section, until the rule stops holding.
struct DefectRun {
  bool open = false;
  Defect defect;
  double last_start_m = 0.0, last_end_m = 0.0;  // the last flagged section's station span
  double span_sum_m = 0.0;                      // of the flagged sections' station spans
  double first_span_m = 0.0;                    // the first flagged section's station span
  // The last flagged section's station, deposit area and its sd (the volume's trapezoid), and the
  // sum of the squared area-sd steps.
  double last_station_m = 0.0, last_area_m2 = 0.0, last_area_sd_m2 = 0.0;
  double first_area_m2 = 0.0;
  double volume_var_m6 = 0.0;
  double height_sum_m = 0.0, height_sum_pct = 0.0, height_sd_sum_pct = 0.0;  // over its sections
};
// A closed wall flag at the invert, held until the sections are deposit_edge_m past it.
struct HeldDefect {
  Defect defect;
  bool held = false;
};
constexpr std::size_t kMaxHeldDefects = 8;
// Everything the detector remembers between sections; state() and restore() for playback seeks.
struct DefectDetectorState {
  std::array<DefectRun, kDefectKinds> runs{};
  std::array<HeldDefect, kMaxHeldDefects> held{};
  bool deposit_seen = false;   // a deposit was reported
  double deposit_end_m = 0.0;  // the last reported deposit's end
};

class DefectDetector {
 public:
  explicit DefectDetector(const DefectDetectorOptions& options = {});  // throws std::invalid_argument
  void reset();
  // One section in (station order). Returns the defects that closed with it (at most kDefectKinds +
  // kMaxHeldDefects), valid until the next call. verdict, if given, receives this section's per-rule flags.
  std::span<const Defect> update(const SectionFit& fit, SectionVerdict* verdict = nullptr);
  // Close every open defect (end of traversal).
  std::span<const Defect> finish();
  // The rules applied to one section, without state.
  SectionVerdict judge(const SectionFit& fit) const;
  int grade(double value_pct) const;
  const DefectDetectorState& state() const { return state_; }
  void restore(const DefectDetectorState& state) { state_ = state; }
  const DefectDetectorOptions& options() const { return options_; }

 private:
  using Run = DefectRun;
  // This section's value of a kind's metric, its uncertainty, clock and margin over the threshold.
  struct Measure {
    double value = 0.0, sd = 0.0, margin_sigmas = 0.0, clock_sd_h = 0.0;
    int clock = 12, opposite = 0;
  };
  Measure measure(DefectKind kind, const SectionFit& fit) const;
  double inward_threshold_m(const SectionFit& fit) const;
  void extend(DefectKind kind, const SectionFit& fit);
  void add_deposit(Run& run, const SectionFit& fit);
  void close_deposit(const Run& run, Defect& defect) const;
  // A closed defect out, or held while a deposit may still explain it.
  void publish(const Defect& defect);
  bool at_invert(const Defect& defect) const;
  double merge_gap_m(DefectKind kind) const;
  // A reported deposit drops the held defects within deposit_edge_m of it.
  void drop_explained(const Defect& deposit);
  // Held defects go out once the sections are deposit_edge_m past them and no deposit that began
  // that near is still open (all: at the end).
  void release_held(double station_m, bool all);
  bool inside_not_measured(const SectionFit& fit) const;
  void close(DefectKind kind);
  DefectDetectorOptions options_;
  DefectDetectorState state_;
  std::array<Defect, kDefectKinds + kMaxHeldDefects> closed_{};
  std::size_t closed_count_ = 0;
};

}  // namespace pipescan::core
