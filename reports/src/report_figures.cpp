#include "pipescan/reports/report_figures.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include "pipescan/reports/pipe_surface.h"
#include "pipescan/viz/raster.h"
#include "pipescan/viz/sonar_fan.h"

namespace pipescan::reports {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
const QColor kBlue(31, 119, 180), kOrange(255, 127, 14), kGreen(44, 160, 44), kGrey(120, 120, 120);
const QColor kBand(255, 0, 0, 35);
const QColor kDeposit(140, 86, 40);  // sediment brown
// Positions round the section are given in clock hours everywhere (the defect list's and PACP's unit).
constexpr double kClockHours = 12.0;
// The report's 3D picture: its size, the view, and the longest pipe drawn in diameters.
constexpr int kPipe3dWidthPx = 1000, kPipe3dHeightPx = 420;
constexpr double kPipe3dYaw_rad = 1.1, kPipe3dPitch_rad = 0.3, kPipe3dDiameters = 8.0;
// The along-pipe figures' uncertainty lines: the value +- this many standard uncertainties.
constexpr double kBandSigmas = 2.0;
constexpr int kFanSizePx = 640;
constexpr std::size_t kEllipsePoints = 180;
constexpr int kHeldColumns = 3;  // waterfall columns a ping fills after it, when no ping follows

std::string fmt(double v, int decimals) { return QString::number(v, 'f', decimals).toStdString(); }

}  // namespace

QImage fan_figure(const InspectionResult& r, const SweepSnapshot& sweep, double zero_clock_hour,
                  bool clockwise) {
  viz::SonarFanOptions o;
  o.size_px = kFanSizePx;
  o.zero_clock_hour = zero_clock_hour;
  o.clockwise = clockwise;
  o.max_range_m = std::max(0.1, 2.5 * r.radius_m);
  viz::SonarFan fan(o);
  std::vector<std::uint8_t> buffer;
  for (const auto& p : sweep.profiles) {
    core::SonarProfile profile;
    profile.angle_rad = p.angle_rad;
    // Any speed of sound does: the fan only needs the range step it gives back.
    profile.speed_of_sound_m_s = r.speed_of_sound_m_s;
    profile.sample_period_s = 2.0 * p.range_step_m / r.speed_of_sound_m_s;
    profile.intensity = p.intensity;
    fan.add_profile(profile, p.width_rad);
  }
  for (const auto& p : sweep.profiles) {
    if (std::isfinite(p.range_m)) fan.add_point(p.angle_rad, p.range_m, QColor(255, 60, 60));
  }
  // The fitted section around the track's centre (display frame = body frame: x starboard, z up).
  if (sweep.section) {
    const core::SectionFit& f = r.sections[*sweep.section].fit;
    fan.add_circle(sweep.centre_body_m.x(), sweep.centre_body_m.y(), f.circle.radius_m, QColor(80, 255, 80));
  }
  fan.add_circle(sweep.centre_body_m.x(), sweep.centre_body_m.y(), r.radius_m, QColor(255, 255, 255, 120));
  return fan.render();
}

viz::Plot waterfall_plot(const InspectionResult& r) {
  const Waterfall& w = r.waterfall;
  viz::PlotOptions o;
  o.title = "Waterfall: echo intensity by range over time, detected wall ranges in red";
  o.x_label = "time (s)";
  o.y_label = "range (m)";
  o.legend = false;
  viz::Plot plot(o);
  std::vector<double> v(w.cells.size());
  // Rows of the image run from the far range (top) to 0 (bottom). A column no ping fell in (fewer
  // pings than columns) shows the ping before it, up to kHeldColumns: a longer gap stays black.
  for (int row = 0; row < Waterfall::kRangeBins; ++row) {
    double held = NAN;
    int held_for = 0;
    for (int col = 0; col < Waterfall::kTimeBins; ++col) {
      double cell = w.cells[static_cast<std::size_t>(row) * Waterfall::kTimeBins + col];
      if (std::isnan(cell) && held_for < kHeldColumns) {
        cell = held;
        ++held_for;
      } else if (!std::isnan(cell)) {
        held = cell;
        held_for = 0;
      }
      v[static_cast<std::size_t>(Waterfall::kRangeBins - 1 - row) * Waterfall::kTimeBins + col] = cell;
    }
  }
  plot.set_raster({viz::colourise(v, Waterfall::kRangeBins, Waterfall::kTimeBins, viz::ColourMap::Ocean, 0,
                                  255, QColor(0, 0, 0)),
                   w.t0_s, w.t1_s, 0.0, w.max_range_m});
  plot.set_colour_bar({viz::ColourMap::Ocean, 0, 255, "intensity (0-255)"});
  viz::PlotSeries s{"detected", {}, {}, QColor(255, 60, 60), viz::PlotSeries::Style::Points, 1.2};
  r.pings.for_each([&](const PingRecord& p) {
    s.x.push_back(p.t_s);
    s.y.push_back(p.range_m);
  });
  plot.add_series(s);
  return plot;
}

namespace {

// 8 grad an angle bin: about one head step of the paper's sweep (and finer for finer steps).
constexpr int kAngleBins = 50;

// The detected range by (angle bin, time bin), row 0 the largest angle; each angle keeps its last
// range until the head comes round again, a bin the head's step jumps over takes its neighbours' mean.
std::vector<double> angle_range_grid(const InspectionResult& r) {
  constexpr int kTimeBins = Waterfall::kTimeBins;
  const Waterfall& w = r.waterfall;
  const double span_s = std::max(w.t1_s - w.t0_s, 1e-9);
  std::vector<double> v(static_cast<std::size_t>(kTimeBins) * kAngleBins, NAN);
  r.pings.for_each([&](const PingRecord& p) {
    if (!std::isfinite(p.range_m)) return;
    const int col = std::clamp(static_cast<int>((p.t_s - w.t0_s) / span_s * kTimeBins), 0, kTimeBins - 1);
    double a = std::fmod(p.angle_rad / kTwoPi, 1.0);
    if (a < 0) a += 1.0;
    const int row = kAngleBins - 1 - std::clamp(static_cast<int>(a * kAngleBins), 0, kAngleBins - 1);
    v[static_cast<std::size_t>(row) * kTimeBins + col] = p.range_m;
  });
  for (int row = 0; row < kAngleBins; ++row)
    for (int col = 1; col < kTimeBins; ++col) {
      double& cell = v[static_cast<std::size_t>(row) * kTimeBins + col];
      if (std::isnan(cell)) cell = v[static_cast<std::size_t>(row) * kTimeBins + col - 1];
    }
  for (int col = 0; col < kTimeBins; ++col)
    for (int row = 1; row + 1 < kAngleBins; ++row) {
      const auto at = [&](int rr) -> double& { return v[static_cast<std::size_t>(rr) * kTimeBins + col]; };
      if (std::isnan(at(row)) && std::isfinite(at(row - 1)) && std::isfinite(at(row + 1)))
        at(row) = 0.5 * (at(row - 1) + at(row + 1));
    }
  return v;
}

}  // namespace

viz::Plot angle_waterfall_plot(const InspectionResult& r) {
  const Waterfall& w = r.waterfall;
  const std::vector<double> v = angle_range_grid(r);
  viz::PlotOptions o;
  o.title = "Detected wall range by head angle over time";
  o.x_label = "time (s)";
  o.y_label = "head angle (grad)";
  o.legend = false;
  viz::Plot plot(o);
  const double high = 2.0 * r.radius_m;
  plot.set_raster({viz::colourise(v, kAngleBins, Waterfall::kTimeBins, viz::ColourMap::Viridis, 0.0, high,
                                  QColor(0, 0, 0)),
                   w.t0_s, w.t1_s, 0.0, io::ping::kPing360GradPerTurn});
  plot.set_colour_bar({viz::ColourMap::Viridis, 0.0, high, "wall range (m)"});
  return plot;
}

viz::Plot ranges_plot(const InspectionResult& r) {
  viz::PlotOptions o;
  o.title = "Wall range per ping (" + r.detector + " detector)";
  o.x_label = "time (s)";
  o.y_label = "range (m)";
  o.y_min = 0.0;
  viz::Plot plot(o);
  viz::PlotSeries s{"range", {}, {}, kBlue, viz::PlotSeries::Style::Points, 1.5};
  r.pings.for_each([&](const PingRecord& p) {
    s.x.push_back(p.t_s);
    s.y.push_back(p.range_m);
  });
  plot.add_series(s);
  plot.add_hline(r.radius_m, kGrey, "nominal radius");
  return plot;
}

viz::Plot centre_track_plot(const InspectionResult& r) {
  viz::PlotOptions o;
  o.title = "Pipe centre in the body frame (" + r.estimator + " estimator), 1-sigma bands";
  o.x_label = "time (s)";
  o.y_label = "offset (m)";
  viz::Plot plot(o);
  viz::PlotSeries ex{"e_x (starboard)", {}, {}, kBlue}, ez{"e_z (up)", {}, {}, kOrange};
  viz::PlotSeries exl{"", {}, {}, kBlue.lighter(160), viz::PlotSeries::Style::Line, 0.8}, exh = exl;
  viz::PlotSeries ezl{"", {}, {}, kOrange.lighter(140), viz::PlotSeries::Style::Line, 0.8}, ezh = ezl;
  r.pings.for_each([&](const PingRecord& p) {
    const double sx = std::sqrt(std::max(0.0f, p.var_x_m2)), sz = std::sqrt(std::max(0.0f, p.var_z_m2));
    for (auto* s : {&ex, &ez, &exl, &exh, &ezl, &ezh}) s->x.push_back(p.t_s);
    ex.y.push_back(p.e_x_m);
    ez.y.push_back(p.e_z_m);
    exl.y.push_back(p.e_x_m - sx);
    exh.y.push_back(p.e_x_m + sx);
    ezl.y.push_back(p.e_z_m - sz);
    ezh.y.push_back(p.e_z_m + sz);
  });
  for (auto* s : {&exl, &exh, &ezl, &ezh, &ex, &ez}) plot.add_series(*s);
  plot.add_hline(0.0, kGrey);
  return plot;
}

viz::Plot confidence_plot(const InspectionResult& r) {
  viz::PlotOptions o;
  o.title = "Control confidence weights w = 1 / (1 + sigma^2)";
  o.x_label = "time (s)";
  o.y_label = "weight";
  o.y_min = 0.0;
  o.y_max = 1.05;
  viz::Plot plot(o);
  viz::PlotSeries wx{"w_x", {}, {}, kBlue}, wz{"w_z", {}, {}, kOrange};
  r.pings.for_each([&](const PingRecord& p) {
    wx.x.push_back(p.t_s);
    wz.x.push_back(p.t_s);
    wx.y.push_back(p.w_x);
    wz.y.push_back(p.w_z);
  });
  plot.add_series(wx);
  plot.add_series(wz);
  return plot;
}

// A deposit's level top: the chord between the wall's points at its height (the profile's wall).
viz::PlotSeries deposit_top(const core::SectionFit& f, const Eigen::Vector2d& centre) {
  viz::PlotSeries top{"deposit top", {}, {}, kDeposit, viz::PlotSeries::Style::Line, 2.5};
  const double z = centre.y() - f.deposit_top_below_centre_m;
  const double r = 0.5 * f.d_mean_m;
  const double half =
      std::sqrt(std::max(0.0, r * r - f.deposit_top_below_centre_m * f.deposit_top_below_centre_m));
  top.x = {centre.x() - half, centre.x() + half};
  top.y = {z, z};
  return top;
}

viz::Plot section_plot(const InspectionResult& r, const SectionRecord& s, const std::string& title) {
  const core::SectionFit& f = s.fit;
  viz::PlotOptions o;
  o.width_px = 520;
  o.height_px = 520;
  o.equal_aspect = true;
  o.title = title;
  o.x_label = "x starboard (m)";
  o.y_label = "z up (m)";
  const double lim = 1.35 * r.radius_m;
  o.x_min = -lim;
  o.x_max = lim;
  o.y_min = -lim;
  o.y_max = lim;
  viz::Plot plot(o);
  viz::PlotSeries nominal{"nominal", {}, {}, kGrey, viz::PlotSeries::Style::Line, 1.0};
  viz::PlotSeries profile{"wall (profile)", {}, {}, kBlue, viz::PlotSeries::Style::Line, 2.0};
  viz::PlotSeries ellipse{"ellipse fit", {}, {}, kOrange, viz::PlotSeries::Style::Line, 1.2};
  for (std::size_t k = 0; k <= kEllipsePoints; ++k) {
    const double a = kTwoPi * static_cast<double>(k) / kEllipsePoints;
    nominal.x.push_back(r.radius_m * std::sin(a));
    nominal.y.push_back(r.radius_m * std::cos(a));
    if (f.ellipse_ok) {
      const double rr = f.ellipse.radius_at(a);
      ellipse.x.push_back(f.ellipse.centre_m.x() + rr * std::sin(a));
      ellipse.y.push_back(f.ellipse.centre_m.y() + rr * std::cos(a));
    }
  }
  const Eigen::Vector2d c = f.ellipse_ok ? f.ellipse.centre_m : f.circle.centre_m;
  for (std::size_t k = 0; k <= f.bins && f.bins > 0; ++k) {
    const std::size_t i = k % f.bins;
    const double a = kTwoPi * static_cast<double>(i) / static_cast<double>(f.bins);
    profile.x.push_back(c.x() + f.radius_m[i] * std::sin(a));
    profile.y.push_back(c.y() + f.radius_m[i] * std::cos(a));
  }
  plot.add_series(nominal);
  if (f.ellipse_ok) plot.add_series(ellipse);
  plot.add_series(profile);
  if (f.deposit) plot.add_series(deposit_top(f, c));
  return plot;
}

// A section's value of an along-pipe metric and its standard uncertainty.
std::pair<double, double> metric_value(const core::SectionFit& f, const std::string& metric) {
  if (metric == "d_mean_m") return {f.d_mean_m, f.sd.d_mean_m};
  if (metric == "ovality_pct") return {f.ovality_pct, f.sd.ovality_pct};
  if (metric == "deposit_height_pct") return {f.deposit_height_pct, f.sd.deposit_height_pct};
  if (metric == "flow_area_pct") return {f.flow_area_pct, f.sd.flow_area_pct};
  return {f.area_loss_pct, f.sd.area_loss_pct};
}

viz::Plot metric_plot(const InspectionResult& r, const std::string& metric,
                      const core::DefectDetectorOptions& rules) {
  viz::PlotOptions o;
  o.x_label = "station (m, " + r.station_source + ")";
  viz::Plot plot(o);
  viz::PlotSeries s{metric, {}, {}, kBlue, viz::PlotSeries::Style::Line, 1.8};
  viz::PlotSeries lo{"", {}, {}, kBlue.lighter(160), viz::PlotSeries::Style::Line, 0.8};
  viz::PlotSeries hi{"2-sigma band", {}, {}, kBlue.lighter(160), viz::PlotSeries::Style::Line, 0.8};
  viz::PlotSeries bad{"unreliable section", {}, {}, kGrey, viz::PlotSeries::Style::Points, 2.5};
  double threshold = 0.0;
  for (const auto& sec : r.sections) {
    const core::SectionFit& f = sec.fit;
    const auto [v, sd] = metric_value(f, metric);
    for (auto* line : {&s, &lo, &hi}) line->x.push_back(f.station_m);
    // Unreliable sections break the lines.
    s.y.push_back(f.reliable() ? v : NAN);
    lo.y.push_back(f.reliable() ? v - kBandSigmas * sd : NAN);
    hi.y.push_back(f.reliable() ? v + kBandSigmas * sd : NAN);
    if (!f.reliable()) {
      bad.x.push_back(f.station_m);
      bad.y.push_back(metric == "d_mean_m" ? r.base.diameter_m : 0.0);
    }
  }
  if (metric == "d_mean_m") {
    o.title = "Mean diameter D_mean along the pipe";
    plot = viz::Plot([&] {
      auto p = o;
      p.y_label = "D_mean (m)";
      p.title = "Mean diameter D_mean along the pipe (base " + fmt(r.base.diameter_m, 4) + " m)";
      return p;
    }());
    plot.add_hline(r.base.diameter_m, kGreen, "base diameter");
    plot.add_hline(2 * r.radius_m, kGrey, "nominal diameter");
  } else if (metric == "ovality_pct") {
    o.y_label = "ovality (%)";
    o.title = "Ovality along the pipe (ASTM F1216: 100 (D_mean - D_min) / D_mean)";
    o.y_min = 0.0;
    plot = viz::Plot(o);
    threshold = rules.elliptical_ovality_pct;
  } else if (metric == "deposit_height_pct") {
    o.y_label = "deposit height (% of D)";
    o.title = "Settled deposit height along the pipe (level top above the invert, % of D_nominal)";
    o.y_min = 0.0;
    plot = viz::Plot(o);
    threshold = rules.deposit_min_height_pct;
  } else if (metric == "flow_area_pct") {
    o.y_label = "flow area (% of nominal)";
    o.title = "Remaining flow area (capacity) along the pipe, % of the nominal section";
    plot = viz::Plot(o);
    plot.add_hline(100.0, kGrey, "nominal section");
  } else {
    o.y_label = "area loss (%)";
    o.title = "Cross-sectional area loss along the pipe";
    plot = viz::Plot(o);
    threshold = rules.constriction_area_loss_pct;
  }
  if (threshold > 0) {
    double top = threshold * 2;
    for (double v : s.y) {
      if (std::isfinite(v)) top = std::max(top, v * 1.1);
    }
    plot.add_band({threshold, top, kBand, "defect threshold (" + fmt(threshold, 1) + " %)"});
  }
  plot.add_series(lo);
  plot.add_series(hi);
  plot.add_series(s);
  if (!bad.x.empty()) plot.add_series(bad);
  return plot;
}

DeviationGrid deviation_grid(const InspectionResult& r, int max_columns) {
  DeviationGrid g;
  const std::vector<std::size_t> fits = r.reliable_sections();
  if (fits.empty() || r.section_profiles.bins() != r.section_bins || max_columns < 1) return g;
  g.rows = static_cast<int>(r.section_bins);
  g.columns = static_cast<int>(std::min<std::size_t>(fits.size(), static_cast<std::size_t>(max_columns)));
  g.station_first_m = r.sections[fits.front()].fit.station_m;
  g.station_last_m = r.sections[fits.back()].fit.station_m;
  g.values_mm.assign(static_cast<std::size_t>(g.rows) * static_cast<std::size_t>(g.columns), NAN);
  core::SectionFit f;
  for (std::size_t i = 0; i < fits.size(); ++i) {
    const auto c = static_cast<std::size_t>(i * static_cast<std::size_t>(g.columns) / fits.size());
    r.section_profiles.read(fits[i], f);
    for (int k = 0; k < g.rows; ++k) {
      // Row 0 at the top = the largest clock angle.
      double& cell =
          g.values_mm[static_cast<std::size_t>(g.rows - 1 - k) * static_cast<std::size_t>(g.columns) + c];
      const double v = f.deviation_m[static_cast<std::size_t>(k)] * 1000.0;
      if (!(std::abs(cell) >= std::abs(v))) cell = v;  // NaN cell: taken
    }
  }
  return g;
}

viz::Plot deviation_map_plot(const InspectionResult& r) {
  viz::PlotOptions o;
  o.title = "Unrolled radial deviation from the base circle (+ outward)";
  o.x_label = "station (m)";
  o.y_label = "clock position (o'clock; 3 starboard, 6 invert)";
  o.legend = false;
  viz::Plot plot(o);
  const double scale_mm = std::max(5.0, 0.1 * r.radius_m * 1000.0);  // +-10 % of the radius
  const DeviationGrid g = deviation_grid(r);
  if (g.columns == 0) return plot;
  plot.set_raster(
      {viz::colourise(g.values_mm, g.rows, g.columns, viz::ColourMap::Diverging, -scale_mm, scale_mm),
       g.station_first_m, std::max(g.station_last_m, g.station_first_m + 1e-3), 0.0, kClockHours});
  plot.set_colour_bar({viz::ColourMap::Diverging, -scale_mm, scale_mm, "deviation (mm)"});
  return plot;
}

std::vector<std::size_t> sections_to_show(const InspectionResult& r, std::size_t regular) {
  std::vector<std::size_t> shown;
  for (const auto& d : r.defects) {
    std::optional<std::size_t> best;
    for (std::size_t k = 0; k < r.sections.size(); ++k) {
      const auto& f = r.sections[k].fit;
      if (!f.fitted) continue;
      if (!best || std::abs(f.station_m - d.max_station_m) <
                       std::abs(r.sections[*best].fit.station_m - d.max_station_m))
        best = k;
    }
    if (best && std::find(shown.begin(), shown.end(), *best) == shown.end()) shown.push_back(*best);
  }
  const std::vector<std::size_t> fitted = r.reliable_sections();
  for (std::size_t i = 0; i < regular && !fitted.empty(); ++i) {
    const std::size_t k = fitted[(fitted.size() - 1) * i / std::max<std::size_t>(1, regular - 1)];
    if (std::find(shown.begin(), shown.end(), k) == shown.end()) shown.push_back(k);
  }
  return shown;
}

// The whole pipe in 3D, its length drawn at most kPipe3dDiameters diameters long (stated).
Figure pipe_3d_figure(const InspectionResult& r) {
  PipeSurfaceView v;
  const auto fits = r.reliable_sections();
  const double length =
      fits.empty() ? 0.0 : r.sections[fits.back()].fit.station_m - r.sections[fits.front()].fit.station_m;
  const double d = r.base.diameter_m > 0.0 ? r.base.diameter_m : 2.0 * r.radius_m;
  v.along_scale = length > 0.0 ? std::min(1.0, kPipe3dDiameters * d / length) : 1.0;
  v.yaw_rad = kPipe3dYaw_rad;
  v.pitch_rad = kPipe3dPitch_rad;
  const std::string scale = v.along_scale < 1.0
                                ? "along-pipe distance drawn at 1:" + fmt(1.0 / v.along_scale, 1)
                                : std::string("true scale");
  v.title =
      "Reconstructed pipe, " + fmt(length, 2) + " m (" + scale + "); colour: deviation from the base radius";
  QImage image = render_pipe_surface(r, v, QSize(kPipe3dWidthPx, kPipe3dHeightPx)).image;
  return {
      "pipe_3d.png",
      "The reconstructed wall in 3D: every reliable section's profile joined into a surface, coloured by "
      "its deviation from the base radius (blue inward, red outward), with each defect's code at its worst "
      "station; " +
          scale + ".",
      image};
}

std::vector<Figure> all_figures(const InspectionResult& r, const core::DefectDetectorOptions& rules,
                                double zero_clock_hour, bool clockwise) {
  std::vector<Figure> figures;
  for (std::size_t k = 0; k < r.sweeps.size(); ++k) {
    const auto& s = r.sweeps[k];
    figures.push_back({"fan_" + std::to_string(k + 1) + ".png",
                       "Ping360 polar image of the sweep at station " + fmt(s.station_m, 2) +
                           " m (t = " + fmt(s.t_start_s, 1) + "-" + fmt(s.t_end_s, 1) +
                           " s): detected wall points (red), fitted section (green), nominal circle (white), "
                           "rings every " +
                           fmt(2.5 * r.radius_m / 4, 3) + " m.",
                       fan_figure(r, s, zero_clock_hour, clockwise)});
  }
  figures.push_back(
      {"waterfall.png",
       "Waterfall of every Ping360 profile (intensity by range over time), with the detected wall ranges.",
       waterfall_plot(r).render()});
  figures.push_back({"ranges.png", "Wall range of every ping over time.", ranges_plot(r).render()});
  figures.push_back({"centre_track.png",
                     "Estimated pipe centre relative to the vehicle (the offset the controller drives to "
                     "zero) with 1-sigma bands.",
                     centre_track_plot(r).render()});
  figures.push_back({"confidence.png",
                     "Confidence weights of the centre estimate (paper: w = 1 / (1 + sigma^2)).",
                     confidence_plot(r).render()});
  const auto shown = sections_to_show(r, 4);
  for (std::size_t i = 0; i < shown.size(); ++i) {
    const auto& f = r.sections[shown[i]].fit;
    const std::string title = "Section at " + fmt(f.station_m, 2) + " m: D_mean " +
                              fmt(f.d_mean_m * 1000, 0) + " ± " + fmt(f.sd.d_mean_m * 1000, 0) +
                              " mm, ovality " + fmt(f.ovality_pct, 1) + " ± " + fmt(f.sd.ovality_pct, 1) +
                              " %" +
                              (f.deposit ? ", deposit " + fmt(f.deposit_height_pct, 1) + " % of D" : "");
    figures.push_back({"section_" + std::to_string(i + 1) + ".png",
                       "Cross-section at station " + fmt(f.station_m, 2) +
                           " m against the nominal circle (grey): the wall's radial profile (blue), the "
                           "ellipse fit (orange) and a settled deposit's level top (brown).",
                       section_plot(r, r.section(shown[i]), title).render()});
  }
  figures.push_back({"d_mean.png",
                     "Mean diameter along the pipe against the base and nominal diameters, with its 2-sigma "
                     "band (light); grey points are unreliable sections.",
                     metric_plot(r, "d_mean_m", rules).render()});
  figures.push_back({"ovality.png",
                     "Ovality along the pipe with its 2-sigma band (light); the shaded band is beyond the "
                     "elliptical-deformation threshold.",
                     metric_plot(r, "ovality_pct", rules).render()});
  figures.push_back({"area_loss.png",
                     "Area loss along the pipe with its 2-sigma band (light); the shaded band is beyond the "
                     "constriction threshold.",
                     metric_plot(r, "area_loss_pct", rules).render()});
  figures.push_back(
      {"capacity.png",
       "Remaining flow area (the free cross-section: the wall's area less any deposit) along the "
       "pipe, % of the nominal section, with its 2-sigma band (light).",
       metric_plot(r, "flow_area_pct", rules).render()});
  const bool any_deposit =
      std::any_of(r.sections.begin(), r.sections.end(), [](const SectionRecord& s) { return s.fit.deposit; });
  if (any_deposit)
    figures.push_back(
        {"deposit.png",
         "Settled deposit height along the pipe (% of D_nominal) with its 2-sigma band (light); "
         "the shaded band is at or beyond the deposit threshold. Its volume is in the defect "
         "table.",
         metric_plot(r, "deposit_height_pct", rules).render()});
  figures.push_back(pipe_3d_figure(r));
  figures.push_back(
      {"deviation_map.png",
       "Unrolled radial deviation from the base circle, station by clock angle (blue inward, red outward).",
       deviation_map_plot(r).render()});
  return figures;
}

}  // namespace pipescan::reports
