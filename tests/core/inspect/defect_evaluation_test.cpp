// Evaluation of the inspection chain on seeded simulated traversals with known deformations (issue 5
// goals): detection >= 95 %, false flags <= 1 per 100 m of clean pipe, location within 0.25 m, D_mean
// within 1 % of truth, ovality within 1 percentage point. Wall ranges are the true slant ranges of
// the beam centre traced through sim::PipeModel from the sim::Trajectory pose (no acoustic render:
// 20+ traversals must run in seconds, under ASan too), with 3 mm Gaussian noise, 5 % dropouts and 2 %
// outliers (half multipath at twice the range, half anywhere); centre track = the true pipe centre in
// the body frame; station = true station. The table printed here is the one in docs/inspection.md.
// PIPESCAN_INSPECT_EVAL_CASES=N runs the first N cases only (>= 20 is required for the goals).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/core/centre/mounting.h"
#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/core/inspect/station_source.h"
#include "pipescan/sim/pipe_model.h"
#include "pipescan/sim/random.h"
#include "pipescan/sim/simulation.h"
#include "pipescan/sim/trajectory.h"

namespace pipescan::core {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRadius = 0.23;
constexpr double kRangeNoise_m = 0.003;
constexpr double kDropout = 0.05;
constexpr double kOutlier = 0.02;
constexpr double kPingRate_hz = 15.0;
constexpr int kStepGrad = 10;

struct Case {
  std::string name;
  sim::PipeOptions pipe;
  sim::TrajectoryOptions trajectory;
  double duration_s = 120.0;
  int seed = 1;
};

sim::TrajectoryOptions slow_trajectory() {
  sim::TrajectoryOptions t;
  t.start_station_m = 1.0;
  t.forward_speed_m_s = 0.1;
  t.speed_wander_m_s = 0.02;
  return t;
}

sim::PipeOptions plain_pipe() {
  sim::PipeOptions p;
  p.radius_m = kRadius;
  p.length_m = 16.0;
  return p;
}

// True F1216 ovality of an area-preserving ellipse of aspect k (radius r): D_mean = 2 x mean polar
// radius, D_min = 2b, D_max = 2a.
double ellipse_ovality_pct(double k) {
  const double a = kRadius * std::sqrt(k), b = kRadius / std::sqrt(k);
  double sum = 0.0;
  const int n = 3600;
  for (int i = 0; i < n; ++i) {
    const double t = 2.0 * kPi * i / n;
    sum += a * b / std::sqrt(std::pow(b * std::cos(t), 2) + std::pow(a * std::sin(t), 2));
  }
  const double d_mean = 2.0 * sum / n;
  return 100.0 * std::max(d_mean - 2.0 * b, 2.0 * a - d_mean) / d_mean;
}

double aspect_for_ovality(double q_pct) {
  double lo = 1.0, hi = 3.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ellipse_ovality_pct(mid) < q_pct ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

std::vector<Case> all_cases() {
  std::vector<Case> cases;
  int seed = 100;
  auto add = [&](std::string name, sim::PipeOptions pipe, sim::TrajectoryOptions traj = slow_trajectory()) {
    cases.push_back({std::move(name), std::move(pipe), traj, 120.0, seed++});
  };
  // Clean pipes: straight, bends, drift, wander, a small corrugation (not a defect).
  add("clean_straight", plain_pipe());
  {
    auto p = plain_pipe();
    p.bend.push_back({3.0, 11.0, 0.25, 0.0});
    add("clean_lateral_bend", p);
  }
  {
    auto p = plain_pipe();
    p.bend.push_back({4.0, 12.0, 0.1, -0.2});
    p.drift_lateral_m_per_m = 0.02;
    add("clean_vertical_bend_drift", p);
  }
  {
    auto t = slow_trajectory();
    t.lateral_wander_m = 0.07;
    t.vertical_wander_m = 0.06;
    t.max_offset_m = 0.1;
    t.roll_wander_rad = 0.08;
    add("clean_wandering_vehicle", plain_pipe(), t);
  }
  {
    auto p = plain_pipe();
    p.corrugation.push_back({0.0, 20.0, 0.003, 0.15});
    add("clean_corrugated_3mm", p);
  }
  {
    auto t = slow_trajectory();
    t.start_offset_x_m = 0.06;
    t.start_offset_z_m = -0.05;
    auto p = plain_pipe();
    p.bend.push_back({2.0, 9.0, -0.2, 0.1});
    add("clean_offset_start_bend", p, t);
  }
  // Constriction rings, 5..30 % radius loss (= deflection).
  const double severities[] = {0.05, 0.12, 0.20, 0.30};
  double where = 4.0;
  for (double s : severities) {
    auto p = plain_pipe();
    p.constriction.push_back({where, where + 2.5, 0.4, s});
    add("constriction_" + std::to_string(static_cast<int>(s * 100 + 0.5)) + "pct", p);
    where += 1.5;
  }
  // Elliptical sections, ovality q 5..30 %, various major-axis clocks.
  const double clocks[] = {3.0, 12.0, 1.5, 4.5};
  for (int i = 0; i < 4; ++i) {
    auto p = plain_pipe();
    p.ellipse.push_back({3.0 + i, 7.0 + i, 0.6, aspect_for_ovality(severities[i] * 100.0), clocks[i]});
    add("ellipse_q" + std::to_string(static_cast<int>(severities[i] * 100 + 0.5)) + "pct", p);
  }
  // Dents, depth 5..30 % of the diameter, various clocks and widths.
  const double dent_clocks[] = {3.0, 12.0, 7.0, 10.0};
  const double widths[] = {0.6, 0.8, 0.5, 0.7};
  for (int i = 0; i < 4; ++i) {
    auto p = plain_pipe();
    p.dent.push_back({5.0 + 1.5 * i, severities[i] * 2.0 * kRadius, widths[i], 1.2, dent_clocks[i]});
    add("dent_" + std::to_string(static_cast<int>(severities[i] * 100 + 0.5)) + "pct", p);
  }
  // Mixed: defects in bends, with a wandering vehicle, two per pipe.
  {
    auto p = plain_pipe();
    p.bend.push_back({2.0, 12.0, 0.3, 0.0});
    p.constriction.push_back({6.0, 8.0, 0.4, 0.08});
    add("constriction_8pct_in_bend", p);
  }
  {
    auto p = plain_pipe();
    p.ellipse.push_back({3.0, 6.0, 0.5, aspect_for_ovality(8.0), 2.0});
    p.dent.push_back({10.0, 0.15 * 2.0 * kRadius, 0.6, 1.0, 5.0});
    add("ellipse_8pct_and_dent_15pct", p);
  }
  {
    auto p = plain_pipe();
    p.dent.push_back({4.0, 0.07 * 2.0 * kRadius, 0.6, 1.2, 1.0});
    p.constriction.push_back({8.0, 10.5, 0.5, 0.15});
    add("dent_7pct_and_constriction_15pct", p);
  }
  {
    auto t = slow_trajectory();
    t.lateral_wander_m = 0.06;
    t.max_offset_m = 0.09;
    auto p = plain_pipe();
    p.bend.push_back({2.0, 10.0, 0.0, 0.25});
    p.ellipse.push_back({5.0, 9.0, 0.8, aspect_for_ovality(15.0), 3.0});
    add("ellipse_15pct_in_vertical_bend_wander", p, t);
  }
  {
    auto p = plain_pipe();
    p.drift_vertical_m_per_m = 0.02;
    p.dent.push_back({6.0, 0.10 * 2.0 * kRadius, 0.7, 1.4, 6.0});
    p.dent.push_back({10.0, 0.25 * 2.0 * kRadius, 0.6, 0.9, 9.0});
    add("two_dents_10_25pct_drift", p);
  }
  return cases;
}

// The truth a section is compared with, from the pipe model at one station.
struct TruthShape {
  double d_mean_m = 0.0;
  double ovality_pct = 0.0;
  double area_loss_pct = 0.0;
};

TruthShape truth_at(const sim::PipeModel& pipe, double station_m) {
  constexpr int n = 360;
  std::array<double, n> r{};
  double sum = 0.0, area2 = 0.0;
  for (int i = 0; i < n; ++i) {
    r[i] = pipe.wall_radius_m(station_m, 2.0 * kPi * i / n);
    sum += r[i];
  }
  double d_min = 1e9, d_max = 0.0;
  for (int i = 0; i < n; ++i) {
    area2 += r[i] * r[(i + 1) % n];
    if (i < n / 2) {
      d_min = std::min(d_min, r[i] + r[i + n / 2]);
      d_max = std::max(d_max, r[i] + r[i + n / 2]);
    }
  }
  TruthShape t;
  t.d_mean_m = 2.0 * sum / n;
  t.ovality_pct = 100.0 * std::max(t.d_mean_m - d_min, d_max - t.d_mean_m) / t.d_mean_m;
  const double area = 0.5 * area2 * std::sin(2.0 * kPi / n);
  const double base = 0.5 * n * kRadius * kRadius * std::sin(2.0 * kPi / n);
  t.area_loss_pct = 100.0 * (base - area) / base;
  return t;
}

struct Traversal {
  std::vector<SectionFit> sections;
  std::vector<Defect> defects;
  double start_station_m = 0.0, end_station_m = 0.0;
  std::size_t pings = 0;
};

Traversal run_case(const Case& c) {
  const sim::PipeModel pipe(c.pipe);
  const sim::Trajectory trajectory(c.trajectory, pipe, c.duration_s, static_cast<std::uint64_t>(c.seed));
  sim::Rng rng(static_cast<std::uint64_t>(c.seed), 77);
  const Ping360MountingOptions mounting;  // head 0 up, clockwise: the simulator's default mount

  SectionBuilder builder;
  SectionFitOptions fit_options;
  fit_options.nominal_diameter_m = 2.0 * kRadius;
  SectionFitter fitter(fit_options);
  BaseDiameterOptions base_options;
  base_options.nominal_diameter_m = 2.0 * kRadius;
  BaseDiameterTracker base(base_options);

  Traversal out;
  const auto pings = static_cast<std::size_t>(std::floor(c.duration_s * kPingRate_hz)) + 1;
  out.pings = pings;
  for (std::size_t i = 0; i < pings; ++i) {
    const double t = static_cast<double>(i) / kPingRate_hz;
    const sim::VehiclePose pose = trajectory.pose(t);
    const double head_rad = 2.0 * kPi * static_cast<double>((i * kStepGrad) % 400) / 400.0;
    const double clock = ping360_beam_clock_angle_rad(mounting, head_rad);
    const Eigen::Vector3d beam_body(std::sin(clock), 0.0, std::cos(clock));
    const Eigen::Vector3d dir = pose.body_to_world() * beam_body;
    const auto hit = pipe.intersect(pose.position_world_m, dir, 3.0);
    SectionPing ping;
    ping.t_s = t;
    ping.station_m = pose.position_world_m.y();
    ping.beam_clock_body_rad = clock;
    ping.centre_body_m = sim::centre_offset_body_m(pipe, pose);
    ping.roll_rad = pose.roll_rad + 0.003 * rng.normal();
    const double u = rng.uniform(), noise = rng.normal(), v = rng.uniform(), which = rng.uniform();
    if (hit && u >= kDropout) {
      double range = hit->range_m + kRangeNoise_m * noise;
      if (v < kOutlier) range = which < 0.5 ? 2.0 * hit->range_m : 0.05 + 0.55 * which * 2.0 - 0.55;
      if (range > 0.0) ping.wall_body_m = ping360_wall_point(mounting, head_rad, range);
    }
    if (i == 0) out.start_station_m = ping.station_m;
    out.end_station_m = ping.station_m;
    if (builder.add(ping)) {
      out.sections.push_back(fitter.fit(builder.section(), base.current()));
    }
  }
  // Report mode: the clean-section base over the whole traversal, re-applied, then the detector.
  for (const auto& f : out.sections) base.add(f);
  const SectionBase final_base = base.current();
  DefectDetector detector;
  for (auto& f : out.sections) {
    apply_base(f, final_base, fit_options.nominal_diameter_m);
    for (const Defect& d : detector.update(f)) out.defects.push_back(d);
  }
  for (const Defect& d : detector.finish()) out.defects.push_back(d);
  return out;
}

DefectKind expected_kind(sim::DefectType type) {
  switch (type) {
    case sim::DefectType::Dent: return DefectKind::InwardBulge;
    case sim::DefectType::Ellipse: return DefectKind::Elliptical;
    default: return DefectKind::Constriction;
  }
}

bool is_flaggable(sim::DefectType type) {
  return type == sim::DefectType::Dent || type == sim::DefectType::Ellipse || type == sim::DefectType::Constriction;
}

// Truth extent of a defect under the detector's own rule (the stations where the true metric passes
// the threshold), so that start/end errors measure location, not the choice of threshold.
std::pair<double, double> truth_extent(const sim::PipeModel& pipe, const sim::Defect& d,
                                       const DefectDetectorOptions& o) {
  if (d.type == sim::DefectType::Dent) {
    const double s = 0.5 * (d.start_m + d.end_m);
    return {s, s};
  }
  double first = 1e9, last = -1e9;
  for (double s = d.start_m - 0.1; s <= d.end_m + 0.1; s += 0.01) {
    const TruthShape t = truth_at(pipe, s);
    const bool on = d.type == sim::DefectType::Constriction ? t.area_loss_pct >= o.constriction_area_loss_pct
                                                            : t.ovality_pct >= o.elliptical_ovality_pct;
    if (on) {
      first = std::min(first, s);
      last = std::max(last, s);
    }
  }
  return {first, last};
}

TEST(DefectEvaluation, SimulatedTraversalsMeetTheIssueGoals) {
  auto cases = all_cases();
  if (const char* env = std::getenv("PIPESCAN_INSPECT_EVAL_CASES")) {
    const auto n = static_cast<std::size_t>(std::max(1, std::atoi(env)));
    if (n < cases.size()) cases.resize(n);
  }
  const DefectDetectorOptions detector_options;
  std::size_t truths = 0, detected = 0, false_flags = 0;
  double clean_length_m = 0.0, worst_location_m = 0.0;
  std::vector<double> d_mean_errors_pct, ovality_errors_pp;
  std::printf("| case | truth (type, stations, severity) | detected (code, start-end, max, clock, grade) | loc. err (m) |\n");
  std::printf("|---|---|---|---|\n");
  for (const Case& c : cases) {
    const Traversal tr = run_case(c);
    const sim::PipeModel pipe(c.pipe);
    std::vector<bool> matched(tr.defects.size(), false);
    double defect_length = 0.0;
    std::string truth_text, found_text, loc_text;
    for (const sim::Defect& d : pipe.defects()) {
      if (!is_flaggable(d.type)) continue;
      ++truths;
      defect_length += d.end_m - d.start_m;
      const auto extent = truth_extent(pipe, d, detector_options);
      const DefectKind kind = expected_kind(d.type);
      double severity = 0.0;
      if (d.type == sim::DefectType::Dent) severity = 100.0 * d.magnitude / (2.0 * kRadius);
      if (d.type == sim::DefectType::Constriction) severity = 100.0 * d.magnitude;
      if (d.type == sim::DefectType::Ellipse) severity = ellipse_ovality_pct(d.magnitude);
      char buf[160];
      std::snprintf(buf, sizeof buf, "%s%s %.2f-%.2f %.0f%%%s", truth_text.empty() ? "" : "; ",
                    sim::to_string(d.type).c_str(), d.start_m, d.end_m, severity,
                    d.clock_h ? (" @" + std::to_string(static_cast<int>(*d.clock_h * 10) / 10.0).substr(0, 4)).c_str() : "");
      truth_text += buf;
      bool hit = false;
      for (std::size_t k = 0; k < tr.defects.size(); ++k) {
        const Defect& f = tr.defects[k];
        if (f.kind != kind || f.end_m < d.start_m - 0.25 || f.start_m > d.end_m + 0.25) continue;
        matched[k] = true;
        if (hit) continue;
        hit = true;
        const double err = d.type == sim::DefectType::Dent
                               ? std::abs(f.max_station_m - extent.first)
                               : std::max(std::abs(f.start_m - extent.first), std::abs(f.end_m - extent.second));
        worst_location_m = std::max(worst_location_m, err);
        EXPECT_LE(err, 0.25) << c.name << ": " << to_string(kind);
        std::snprintf(buf, sizeof buf, "%s%.2f", loc_text.empty() ? "" : "; ", err);
        loc_text += buf;
      }
      if (hit) ++detected;
      else {
        ADD_FAILURE() << c.name << ": missed " << sim::to_string(d.type) << " at " << d.start_m;
        loc_text += loc_text.empty() ? "missed" : "; missed";
      }
    }
    for (std::size_t k = 0; k < tr.defects.size(); ++k) {
      const Defect& f = tr.defects[k];
      char buf[200];
      std::snprintf(buf, sizeof buf, "%s%s%s %.2f-%.2f %.1f %d/%d g%d", found_text.empty() ? "" : "; ",
                    matched[k] ? "" : "FALSE ", std::string(pacp_code(f.kind)).c_str(), f.start_m, f.end_m,
                    f.max_value, f.clock, f.clock_opposite, f.severity);
      found_text += buf;
      if (!matched[k]) ++false_flags;
    }
    clean_length_m += std::max(0.0, (tr.end_station_m - tr.start_station_m) - defect_length);
    // Shape accuracy on reliable sections; ovality away from dents (a dent has no F1216 ovality).
    for (const SectionFit& f : tr.sections) {
      if (!f.reliable()) continue;
      const TruthShape t = truth_at(pipe, f.station_m);
      d_mean_errors_pct.push_back(100.0 * std::abs(f.d_mean_m - t.d_mean_m) / t.d_mean_m);
      bool near_dent = false;
      for (const auto& d : pipe.defects())
        if (d.type == sim::DefectType::Dent && f.station_end_m > d.start_m - 0.1 && f.station_start_m < d.end_m + 0.1)
          near_dent = true;
      if (!near_dent) ovality_errors_pp.push_back(std::abs(f.ovality_pct - t.ovality_pct));
    }
    std::printf("| %s | %s | %s | %s |\n", c.name.c_str(), truth_text.empty() ? "none" : truth_text.c_str(),
                found_text.empty() ? "none" : found_text.c_str(), loc_text.empty() ? "-" : loc_text.c_str());
  }
  auto percentile = [](std::vector<double> v, double p) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
  };
  const double detection = truths ? static_cast<double>(detected) / static_cast<double>(truths) : 1.0;
  const double false_per_100m = 100.0 * static_cast<double>(false_flags) / std::max(clean_length_m, 1.0);
  std::printf("\ncases %zu, defects %zu, detected %zu (%.1f %%), false flags %zu over %.1f m clean (%.2f / 100 m), "
              "worst location error %.3f m\n",
              cases.size(), truths, detected, 100.0 * detection, false_flags, clean_length_m, false_per_100m,
              worst_location_m);
  std::printf("D_mean |error|: median %.3f %%, p95 %.3f %%, max %.3f %% (%zu sections)\n",
              percentile(d_mean_errors_pct, 0.5), percentile(d_mean_errors_pct, 0.95),
              percentile(d_mean_errors_pct, 1.0), d_mean_errors_pct.size());
  std::printf("ovality |error|: median %.3f pp, p95 %.3f pp, max %.3f pp (%zu sections)\n",
              percentile(ovality_errors_pp, 0.5), percentile(ovality_errors_pp, 0.95),
              percentile(ovality_errors_pp, 1.0), ovality_errors_pp.size());
  if (cases.size() >= 20) {
    EXPECT_GE(detection, 0.95);
    EXPECT_LE(false_per_100m, 1.0);
  }
  EXPECT_LE(percentile(d_mean_errors_pct, 0.95), 1.0);
  EXPECT_LE(percentile(ovality_errors_pp, 0.95), 1.0);
}

}  // namespace
}  // namespace pipescan::core
