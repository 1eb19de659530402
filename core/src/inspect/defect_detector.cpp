#include "pipescan/core/inspect/defect_detector.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "pipescan/core/options_check.h"

namespace pipescan::core {

namespace {

using detail::add_error;

std::size_t slot(DefectKind kind) { return static_cast<std::size_t>(kind); }

// Mean profile radius over the 3 bins around a clock angle.
double radius_around(const SectionFit& f, double clock_rad) {
  const double n = static_cast<double>(f.bins);
  const auto k = static_cast<std::ptrdiff_t>(std::lround(clock_rad / (2.0 * std::numbers::pi) * n));
  const auto bins = static_cast<std::ptrdiff_t>(f.bins);
  double sum = 0.0;
  for (std::ptrdiff_t d = -1; d <= 1; ++d)
    sum += f.radius_m[static_cast<std::size_t>(((k + d) % bins + bins) % bins)];
  return sum / 3.0;
}

int opposite_hour(int h) { return (h + 5) % 12 + 1; }
// Fewest points whose median radius says where an unfitted section's wall is.
constexpr std::size_t kMinPointsForMedian = 6;
// Distance between the run's last section span and this section's (0 when they overlap), m.
double span_gap_m(const DefectRun& run, const SectionFit& f) {
  const double lo = std::min(f.station_start_m, f.station_end_m);
  const double hi = std::max(f.station_start_m, f.station_end_m);
  return std::max({0.0, lo - run.last_end_m, run.last_start_m - hi});
}

// Hours in a radian of clock angle.
constexpr double kHoursPerRad = 6.0 / std::numbers::pi;
// The standard deviation of a uniform spread over a width: width / sqrt 12.
const double kUniformSdPerWidth = 1.0 / std::sqrt(12.0);
// A margin reported for a section with no uncertainty (JSON has no infinity).
constexpr double kUnboundedMargin = 1e6;

// The diameter a dent's depth is a share of: the base's, else the section's own.
double reference_diameter_m(const SectionFit& f) {
  return f.base.diameter_m > 0.0 ? f.base.diameter_m : f.d_mean_m;
}

double margin(double value, double threshold, double sd) {
  return sd > 0.0 ? std::min(kUnboundedMargin, (value - threshold) / sd) : kUnboundedMargin;
}

}  // namespace

std::string_view status(const Defect& defect) { return defect.possible ? "possible" : "flagged"; }

std::string_view to_string(DefectKind kind) {
  switch (kind) {
    case DefectKind::Constriction:
      return "constriction";
    case DefectKind::Elliptical:
      return "deformation_elliptical";
    case DefectKind::InwardBulge:
      return "deformation_inward_bulge";
    case DefectKind::InsideNotMeasured:
      return "wall_inside_not_measured";
    case DefectKind::Deposit:
      return "deposit_settled";
  }
  return "unknown";
}

std::string_view pacp_code(DefectKind kind) {
  switch (kind) {
    case DefectKind::Constriction:
      return "MSC";
    case DefectKind::Elliptical:
      return "DFE";
    case DefectKind::InwardBulge:
      return "DFBI";
    case DefectKind::InsideNotMeasured:
      return "";
    case DefectKind::Deposit:
      return "DSZ";
  }
  return "";
}

std::string_view value_name(DefectKind kind) {
  switch (kind) {
    case DefectKind::Constriction:
      return "area_loss_pct";
    case DefectKind::Elliptical:
      return "ovality_pct";
    case DefectKind::InwardBulge:
      return "local_deflection_pct";
    case DefectKind::InsideNotMeasured:
      return "median_radius_loss_pct";
    case DefectKind::Deposit:
      return "deposit_area_pct";
  }
  return "";
}

std::vector<std::string> validate(const DefectDetectorOptions& o) {
  std::vector<std::string> e;
  if (!(o.constriction_area_loss_pct > 0.0))
    add_error(e, "DefectDetectorOptions", "constriction_area_loss_pct", o.constriction_area_loss_pct,
              "must be > 0");
  if (!(o.constriction_deflection_pct > 0.0))
    add_error(e, "DefectDetectorOptions", "constriction_deflection_pct", o.constriction_deflection_pct,
              "must be > 0");
  if (!(o.constriction_min_length_m >= 0.0))
    add_error(e, "DefectDetectorOptions", "constriction_min_length_m", o.constriction_min_length_m,
              "must be >= 0");
  if (!(o.elliptical_ovality_pct > 0.0))
    add_error(e, "DefectDetectorOptions", "elliptical_ovality_pct", o.elliptical_ovality_pct, "must be > 0");
  if (!(o.elliptical_min_length_m >= 0.0))
    add_error(e, "DefectDetectorOptions", "elliptical_min_length_m", o.elliptical_min_length_m,
              "must be >= 0");
  if (!(o.elliptical_lobe_asymmetry > 0.0 && o.elliptical_lobe_asymmetry <= 2.0))
    add_error(e, "DefectDetectorOptions", "elliptical_lobe_asymmetry", o.elliptical_lobe_asymmetry,
              "must be in (0, 2]");
  if (!(o.inward_min_depth_pct > 0.0))
    add_error(e, "DefectDetectorOptions", "inward_min_depth_pct", o.inward_min_depth_pct, "must be > 0");
  if (!(o.inward_noise_sigmas >= 0.0))
    add_error(e, "DefectDetectorOptions", "inward_noise_sigmas", o.inward_noise_sigmas, "must be >= 0");
  if (!(o.elliptical_min_turns >= 0.0 && o.elliptical_min_turns <= 100.0))
    add_error(e, "DefectDetectorOptions", "elliptical_min_turns", o.elliptical_min_turns,
              "must be in [0, 100]");
  if (!(o.merge_gap_m >= 0.0))
    add_error(e, "DefectDetectorOptions", "merge_gap_m", o.merge_gap_m, "must be >= 0");
  if (!(o.flag_margin_sigmas >= 0.0))
    add_error(e, "DefectDetectorOptions", "flag_margin_sigmas", o.flag_margin_sigmas, "must be >= 0");
  if (!(o.deposit_min_height_pct > 0.0))
    add_error(e, "DefectDetectorOptions", "deposit_min_height_pct", o.deposit_min_height_pct, "must be > 0");
  if (!(o.deposit_merge_gap_m >= 0.0))
    add_error(e, "DefectDetectorOptions", "deposit_merge_gap_m", o.deposit_merge_gap_m, "must be >= 0");
  if (!(o.deposit_edge_m >= 0.0))
    add_error(e, "DefectDetectorOptions", "deposit_edge_m", o.deposit_edge_m, "must be >= 0");
  if (!(o.deposit_min_length_m >= 0.0))
    add_error(e, "DefectDetectorOptions", "deposit_min_length_m", o.deposit_min_length_m, "must be >= 0");
  for (std::size_t i = 1; i < o.grade_limits_pct.size(); ++i)
    if (!(o.grade_limits_pct[i] > o.grade_limits_pct[i - 1]))
      add_error(e, "DefectDetectorOptions", "grade_limits_pct", o.grade_limits_pct[i], "must be increasing");
  return e;
}

std::string describe_rules(const DefectDetectorOptions& o) {
  std::ostringstream out;
  out << "constriction (MSC): area_loss_pct >= " << o.constriction_area_loss_pct
      << " or (deflection_pct >= " << o.constriction_deflection_pct << " and ovality_pct < "
      << o.elliptical_ovality_pct << "), length >= " << o.constriction_min_length_m
      << " m; deformation_elliptical (DFE): ovality_pct >= " << o.elliptical_ovality_pct
      << " with symmetric minor-axis lobes, length >= max(" << o.elliptical_min_length_m << " m, "
      << o.elliptical_min_turns
      << " head turns of pipe); deformation_inward_bulge (DFBI): two neighbouring points inside the "
         "section's shape by >= max("
      << o.inward_min_depth_pct << " % of D_base, " << o.inward_noise_sigmas << " sigma); merged within "
      << o.merge_gap_m << " m of the last section's span; deposit_settled (DSZ): a level deposit top >= "
      << o.deposit_min_height_pct << " % of D_nominal high, length >= " << o.deposit_min_length_m
      << " m, merged within " << o.deposit_merge_gap_m
      << " m, graded by the cross-section it takes; wall flags at the invert within " << o.deposit_edge_m
      << " m of a deposit are its ends; wall_inside_not_measured: sections too thin in "
         "coverage to fit whose points' median radius is inside the base by the constriction's area loss; "
         "severity 1..5 at "
      << o.grade_limits_pct[0] << "/" << o.grade_limits_pct[1] << "/" << o.grade_limits_pct[2] << "/"
      << o.grade_limits_pct[3]
      << " %; graded where a section passes its threshold by >= " << o.flag_margin_sigmas
      << " sigma, else possible";
  return out.str();
}

DefectDetector::DefectDetector(const DefectDetectorOptions& options) : options_(options) {
  const auto errors = validate(options_);
  detail::throw_if_invalid(errors);
}

void DefectDetector::reset() {
  state_ = {};
  closed_count_ = 0;
}

int DefectDetector::grade(double value_pct) const {
  int g = 1;
  for (double limit : options_.grade_limits_pct)
    if (value_pct >= limit) ++g;
  return g;
}

// An unreliable section still says where its points are: inside the base circle by the radius loss
// of the constriction threshold, the stretch is flagged as not measured.
bool DefectDetector::inside_not_measured(const SectionFit& f) const {
  if (f.base.diameter_m <= 0.0 || f.points < kMinPointsForMedian) return false;
  const double area_kept = std::max(0.0, 1.0 - options_.constriction_area_loss_pct / 100.0);
  return f.points_median_radius_m < 0.5 * f.base.diameter_m * std::sqrt(area_kept);
}

SectionVerdict DefectDetector::judge(const SectionFit& f) const {
  SectionVerdict v;
  if (!f.reliable() || !f.fitted) {
    v.inside_not_measured = inside_not_measured(f);
    return v;
  }
  v.inward_bulge = f.inward_depth_m >= inward_threshold_m(f);
  v.deposit = f.deposit && f.deposit_height_pct >= options_.deposit_min_height_pct;

  if (f.ellipse_ok && f.ovality_pct >= options_.elliptical_ovality_pct) {
    const double r_mean = 0.5 * f.d_mean_m;
    const double d1 = r_mean - radius_around(f, f.minor_axis_clock_rad);
    const double d2 = r_mean - radius_around(f, f.minor_axis_clock_rad + std::numbers::pi);
    const double mean = 0.5 * (d1 + d2);
    const double tolerance = std::max(options_.elliptical_lobe_asymmetry * mean, 3.0 * f.residual_sigma_m);
    v.elliptical = d1 > 0.0 && d2 > 0.0 && std::abs(d1 - d2) <= tolerance;
  }

  if (f.base.diameter_m > 0.0) {
    bool area = f.area_loss_pct >= options_.constriction_area_loss_pct;
    if (area && v.inward_bulge) {
      // A dent removes area too; it is a constriction only if the section as a whole shrank: the
      // loss of a circle of the median profile radius must pass as well.
      std::array<double, SectionFitOptions::kMaxBins> r{};
      std::copy_n(f.radius_m.begin(), f.bins, r.begin());
      const auto mid = r.begin() + static_cast<std::ptrdiff_t>(f.bins / 2);
      std::nth_element(r.begin(), mid, r.begin() + static_cast<std::ptrdiff_t>(f.bins));
      const double ratio = 2.0 * *mid / f.base.diameter_m;
      area = 100.0 * (1.0 - ratio * ratio) >= options_.constriction_area_loss_pct;
    }
    const bool round_deflection = f.deflection_pct >= options_.constriction_deflection_pct &&
                                  f.ovality_pct < options_.elliptical_ovality_pct && !v.inward_bulge;
    v.constricted = area || round_deflection;
  }
  return v;
}

double DefectDetector::inward_threshold_m(const SectionFit& f) const {
  return std::max(options_.inward_min_depth_pct / 100.0 * reference_diameter_m(f),
                  options_.inward_noise_sigmas * f.residual_sigma_m);
}

DefectDetector::Measure DefectDetector::measure(DefectKind kind, const SectionFit& f) const {
  Measure m;
  const double d_ref = reference_diameter_m(f);
  switch (kind) {
    case DefectKind::Constriction: {
      m.value = f.area_loss_pct;
      m.sd = f.sd.area_loss_pct;
      m.clock = clock_hour(f.max_inward_clock_rad);
      const double by_area = margin(f.area_loss_pct, options_.constriction_area_loss_pct, m.sd);
      const double by_deflection =
          margin(f.deflection_pct, options_.constriction_deflection_pct, f.sd.deflection_pct);
      m.margin_sigmas = std::max(by_area, by_deflection);
      break;
    }
    case DefectKind::Elliptical:
      m.value = f.ovality_pct;
      m.sd = f.sd.ovality_pct;
      m.clock = clock_hour(f.minor_axis_clock_rad);
      m.opposite = opposite_hour(m.clock);
      m.clock_sd_h = kHoursPerRad * f.sd.minor_axis_clock_rad;
      m.margin_sigmas = margin(m.value, options_.elliptical_ovality_pct, m.sd);
      break;
    case DefectKind::InwardBulge:
      m.value = 100.0 * f.inward_depth_m / d_ref;
      m.sd = 100.0 * f.sd.inward_depth_m / d_ref;
      m.clock = clock_hour(f.inward_clock_rad);
      // The dent's centre is known to a point spacing.
      m.clock_sd_h = f.points > 0 ? 12.0 / static_cast<double>(f.points) * kUniformSdPerWidth : 0.0;
      m.margin_sigmas = margin(m.value, 100.0 * inward_threshold_m(f) / d_ref, m.sd);
      break;
    case DefectKind::InsideNotMeasured:
      m.value = 100.0 * (1.0 - 2.0 * f.points_median_radius_m / f.base.diameter_m);
      m.margin_sigmas = kUnboundedMargin;  // a stretch not measured is always said
      break;
    case DefectKind::Deposit: {
      m.value = f.deposit_area_pct;
      m.sd = f.sd.deposit_area_pct;
      m.clock = 6;
      m.margin_sigmas =
          margin(f.deposit_height_pct, options_.deposit_min_height_pct, f.sd.deposit_height_pct);
      break;
    }
  }
  return m;
}

void DefectDetector::extend(DefectKind kind, const SectionFit& f) {
  Run& run = state_.runs[slot(kind)];
  const double station = kind == DefectKind::InwardBulge ? f.inward_station_m : f.station_m;
  if (run.open && span_gap_m(run, f) > merge_gap_m(kind)) close(kind);
  const Measure m = measure(kind, f);
  const double span = std::abs(f.station_end_m - f.station_start_m);
  Defect& d = run.defect;
  if (!run.open) {
    run.open = true;
    d = Defect{};
    d.kind = kind;
    d.start_m = d.end_m = station;
    d.max_value = -1.0;
    d.margin_sigmas = -kUnboundedMargin;
    run.span_sum_m = 0.0;
    run.first_span_m = span;
    run.volume_var_m6 = 0.0;
    run.height_sum_m = run.height_sum_pct = run.height_sd_sum_pct = 0.0;
    run.first_area_m2 = f.deposit_area_m2;
  }
  d.start_m = std::min(d.start_m, station);
  d.end_m = std::max(d.end_m, station);
  ++d.sections;
  d.max_deflection_pct = std::max(d.max_deflection_pct, f.deflection_pct);
  d.max_area_loss_pct = std::max(d.max_area_loss_pct, f.area_loss_pct);
  d.margin_sigmas = std::max(d.margin_sigmas, m.margin_sigmas);
  if (m.value > d.max_value) {
    d.max_value = m.value;
    d.max_value_sd = m.sd;
    d.max_station_m = station;
    d.clock = m.clock;
    d.clock_opposite = m.opposite;
    d.clock_sd_h = m.clock_sd_h;
  }
  run.last_start_m = std::min(f.station_start_m, f.station_end_m);
  run.last_end_m = std::max(f.station_start_m, f.station_end_m);
  run.span_sum_m += run.last_end_m - run.last_start_m;
  if (kind == DefectKind::Deposit) add_deposit(run, f);
}

// The deposit's height and its volume: the trapezoid of the areas from the run's previous section.
void DefectDetector::add_deposit(Run& run, const SectionFit& f) {
  Defect& d = run.defect;
  run.height_sum_m += f.deposit_height_m;
  run.height_sum_pct += f.deposit_height_pct;
  run.height_sd_sum_pct += f.sd.deposit_height_pct;
  if (d.sections > 1) {
    const double step_m = std::max(0.0, f.station_m - run.last_station_m);
    d.volume_m3 += 0.5 * (f.deposit_area_m2 + run.last_area_m2) * step_m;
    // Sections a quarter turn apart share their points: their errors add, not in quadrature.
    const double sd = 0.5 * (f.sd.deposit_area_m2 + run.last_area_sd_m2) * step_m;
    run.volume_var_m6 += sd * sd;
  }
  run.last_station_m = f.station_m;
  run.last_area_m2 = f.deposit_area_m2;
  run.last_area_sd_m2 = f.sd.deposit_area_m2;
}

void DefectDetector::close(DefectKind kind) {
  Run& run = state_.runs[slot(kind)];
  if (!run.open) return;
  run.open = false;
  Defect d = run.defect;
  const double turn_m = d.sections > 0 ? run.span_sum_m / static_cast<double>(d.sections) : 0.0;
  const double min_length =
      kind == DefectKind::Constriction || kind == DefectKind::InsideNotMeasured
          ? options_.constriction_min_length_m
      : kind == DefectKind::Deposit ? options_.deposit_min_length_m
      : kind == DefectKind::Elliptical
          ? std::max(options_.elliptical_min_length_m, options_.elliptical_min_turns * turn_m)
          : 0.0;
  if (d.end_m - d.start_m < min_length) return;
  // An end lies somewhere within the helix pitch of the section that found it.
  d.start_sd_m = kUniformSdPerWidth * run.first_span_m;
  d.end_sd_m = kUniformSdPerWidth * (run.last_end_m - run.last_start_m);
  if (kind == DefectKind::Deposit) close_deposit(run, d);
  d.possible = d.margin_sigmas < options_.flag_margin_sigmas;
  d.severity = d.possible ? 0 : grade(d.max_value);
  publish(d);
}

double DefectDetector::merge_gap_m(DefectKind kind) const {
  return kind == DefectKind::Deposit ? options_.deposit_merge_gap_m : options_.merge_gap_m;
}

bool DefectDetector::at_invert(const Defect& d) const {
  auto near_six = [](int hour) {
    return hour >= 4 && hour <= 8;
  };  // the top's span: 25 % of D reaches 4 and 8
  switch (d.kind) {
    case DefectKind::Constriction:
    case DefectKind::InwardBulge:
      return near_six(d.clock);
    case DefectKind::Elliptical:
      return near_six(d.clock) || near_six(d.clock_opposite);
    case DefectKind::InsideNotMeasured:
      return true;
    case DefectKind::Deposit:
      return false;
  }
  return false;
}

void DefectDetector::publish(const Defect& d) {
  if (d.kind == DefectKind::Deposit) {
    drop_explained(d);
    state_.deposit_seen = true;
    state_.deposit_end_m = std::max(state_.deposit_end_m, d.end_m);
  } else if (at_invert(d)) {
    if (state_.deposit_seen && d.start_m <= state_.deposit_end_m + options_.deposit_edge_m) return;
    // Inside or beside an open deposit already long enough to be reported: its end or its wall.
    const Run& deposit = state_.runs[slot(DefectKind::Deposit)];
    if (deposit.open && deposit.defect.end_m - deposit.defect.start_m >= options_.deposit_min_length_m &&
        d.end_m >= deposit.defect.start_m - options_.deposit_edge_m)
      return;
    for (HeldDefect& h : state_.held)
      if (!h.held) {
        h = {d, true};
        return;
      }
  }
  if (closed_count_ < closed_.size()) closed_[closed_count_++] = d;
}

void DefectDetector::drop_explained(const Defect& deposit) {
  for (HeldDefect& h : state_.held)
    if (h.held && h.defect.end_m >= deposit.start_m - options_.deposit_edge_m &&
        h.defect.start_m <= deposit.end_m + options_.deposit_edge_m)
      h.held = false;
}

void DefectDetector::release_held(double station_m, bool all) {
  const Run& deposit = state_.runs[slot(DefectKind::Deposit)];
  for (HeldDefect& h : state_.held) {
    if (!h.held) continue;
    const double decided_m = h.defect.end_m + options_.deposit_edge_m;
    const bool deposit_may_explain = deposit.open && deposit.defect.start_m <= decided_m;
    if (!all && (station_m <= decided_m || deposit_may_explain)) continue;
    h.held = false;
    if (closed_count_ < closed_.size()) closed_[closed_count_++] = h.defect;
  }
}

// The volume's ends: half a section step of the end sections' areas beyond the first and last.
void DefectDetector::close_deposit(const Run& run, Defect& d) const {
  const double step_m = d.sections > 1 ? (d.end_m - d.start_m) / static_cast<double>(d.sections - 1) : 0.0;
  d.volume_m3 += 0.5 * step_m * (run.last_area_m2 + run.first_area_m2);
  const double overlap = step_m > 0.0 ? std::max(1.0, run.first_span_m / step_m) : 1.0;
  d.volume_sd_m3 = std::sqrt(run.volume_var_m6 * overlap);
  // The mean height; its sd is a section's over the independent turns it averages.
  const double n = static_cast<double>(d.sections);
  d.height_m = run.height_sum_m / n;
  d.height_pct = run.height_sum_pct / n;
  d.height_sd_pct = run.height_sd_sum_pct / n / std::sqrt(std::max(1.0, n / overlap));
}

std::span<const Defect> DefectDetector::update(const SectionFit& fit, SectionVerdict* verdict) {
  closed_count_ = 0;
  const SectionVerdict v = judge(fit);
  if (verdict) *verdict = v;
  const bool flagged[kDefectKinds] = {v.constricted, v.elliptical, v.inward_bulge, v.inside_not_measured,
                                      v.deposit};
  // The deposit first, so that a wall flag closing with this section sees it open.
  for (std::size_t k :
       {slot(DefectKind::Deposit), std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{3}}) {
    const auto kind = static_cast<DefectKind>(k);
    if (flagged[k]) {
      extend(kind, fit);
    } else if (state_.runs[k].open && span_gap_m(state_.runs[k], fit) > merge_gap_m(kind)) {
      close(kind);
    }
  }
  release_held(fit.station_m, false);
  return {closed_.data(), closed_count_};
}

std::span<const Defect> DefectDetector::finish() {
  closed_count_ = 0;
  for (std::size_t k = 0; k < kDefectKinds; ++k) close(static_cast<DefectKind>(k));
  release_held(0.0, true);
  return {closed_.data(), closed_count_};
}

}  // namespace pipescan::core
