#include "pipescan/reports/inspection_report.h"

#include <QString>
#include <algorithm>
#include <map>
#include <set>

#include "pipescan/reports/inspection_files.h"
#include "pipescan/reports/pdf_document.h"
#include "pipescan/reports/report_figures.h"
#include "pipescan/viz/png_file.h"

namespace pipescan::reports {
namespace {

std::string fmt(double v, int decimals) { return QString::number(v, 'f', decimals).toStdString(); }
std::string or_dash(const std::string& s) { return s.empty() ? "-" : s; }

// A redo draws as many fan and section figures as its data gives: PNGs of an earlier run go.
void remove_other_figures(const std::filesystem::path& out, const std::vector<Figure>& figures) {
  std::set<std::string> written;
  for (const auto& f : figures) written.insert(f.file);
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(out, ec)) {
    const auto name = entry.path().filename().string();
    if (entry.path().extension() == ".png" && !written.count(name)) std::filesystem::remove(entry.path(), ec);
  }
}

// "12.30 ± 0.45 %": a section figure's worst reliable value with its standard uncertainty there.
std::string worst_with_sd(const InspectionResult& r, double core::SectionFit::*field,
                          double core::SectionUncertainty::*sd) {
  const SectionRecord* s = r.worst_reliable_section(field);
  if (!s) return "0.00 %";
  return fmt(s->fit.*field, 2) + " ± " + fmt(s->fit.sd.*sd, 2) + " % at " + fmt(s->fit.station_m, 2) + " m";
}

// The deposits' count, total volume and largest height.
std::string deposits_text(const InspectionResult& r) {
  const InspectionResult::DepositTotals t = r.deposit_totals();
  if (t.count == 0) return "none";
  return std::to_string(t.count) + ", " + fmt(t.volume_m3, 3) + " ± " + fmt(t.volume_sd_m3, 3) +
         " m3 in all, up to " + fmt(t.largest_height_pct, 1) + " % of D high";
}

// A defect's largest value for the table; a deposit's height and volume with it.
std::string value_text(const core::Defect& d) {
  std::string text = fmt(d.max_value, 1) + " ± " + fmt(d.max_value_sd, 1) + " (" +
                     std::string(core::value_name(d.kind)) + ")";
  if (d.kind == core::DefectKind::Deposit)
    text += "; height " + fmt(d.height_pct, 1) + " ± " + fmt(d.height_sd_pct, 1) + " % of D (" +
            fmt(d.height_m, 3) + " m), " + fmt(d.volume_m3, 3) + " ± " + fmt(d.volume_sd_m3, 3) + " m3";
  return text;
}

std::string clock_text(const core::Defect& d) {
  if (d.kind == core::DefectKind::Constriction || d.kind == core::DefectKind::InsideNotMeasured)
    return "all round";
  if (d.kind == core::DefectKind::Deposit) return "6 (invert)";
  return std::to_string(d.clock);
}

}  // namespace

std::string worst_defect_text(const InspectionResult& r) {
  const core::Defect* worst = nullptr;
  for (const auto& d : r.defects) {
    if (!worst || d.severity > worst->severity ||
        (d.severity == worst->severity && d.max_value > worst->max_value))
      worst = &d;
  }
  if (!worst) return "none";
  if (worst->possible)
    return "possible " + or_dash(std::string(core::pacp_code(worst->kind))) + " at " +
           fmt(worst->max_station_m, 2) + " m (within its uncertainty)";
  if (worst->kind == core::DefectKind::InsideNotMeasured)
    return std::string(core::to_string(worst->kind)) + " " + fmt(worst->max_value, 1) + " % at " +
           fmt(worst->start_m, 2) + "-" + fmt(worst->end_m, 2) + " m";
  if (worst->kind == core::DefectKind::Deposit)
    return "DSZ severity " + std::to_string(worst->severity) + " at " + fmt(worst->start_m, 2) + "-" +
           fmt(worst->end_m, 2) + " m, " + fmt(worst->height_pct, 1) + " % of D high, " +
           fmt(worst->volume_m3, 3) + " m3";
  return std::string(core::pacp_code(worst->kind)) + " severity " + std::to_string(worst->severity) + " at " +
         fmt(worst->max_station_m, 2) + " m, " + std::to_string(worst->clock) + " o'clock";
}

io::Result<void> write_report(const std::filesystem::path& out, const InspectionResult& r,
                              const ReportOptions& o) {
  if (auto ok = write_inspection_files(out, r); !ok) return ok;
  if (!o.figures) return {};
  const auto figures = all_figures(r, o.rules, o.ping360_zero_clock_hour, o.ping360_clockwise);
  for (const auto& f : figures) {
    if (auto ok = viz::write_png(f.image, out / f.file); !ok) return ok;
  }
  const auto& m = r.session.metadata;
  PdfDocument pdf(out / "report.pdf", {"pipescan inspection report: " + r.id, 150, 15.0, 10});
  pdf.heading("Pipe inspection report: " + (m.pipe_id.empty() ? r.id : m.pipe_id));
  pdf.table(
      {"field", "value"},
      {{"pipe", or_dash(m.pipe_id)},
       {"date", or_dash(m.date)},
       {"location", or_dash(m.location)},
       {"material", or_dash(m.material)},
       {"nominal diameter", m.nominal_diameter_m ? fmt(*m.nominal_diameter_m, 3) + " m"
                                                 : fmt(2 * r.radius_m, 3) + " m (from the radius setting)"},
       {"Ping360 log", r.session.ping360 ? r.session.ping360->filename().string() : "-"},
       {"Ping1D log", r.session.ping1d ? r.session.ping1d->filename().string() : "none"},
       {"telemetry", r.session.telemetry ? r.session.telemetry->filename().string() : "none"},
       {"station source",
        r.stations_assumed ? "ASSUMED, not measured: " + r.station_source : r.station_source},
       {"detector / estimator", r.detector + " / " + r.estimator},
       {"speed of sound", fmt(r.speed_of_sound_m_s, 0) + " m/s"}},
      {0.3, 0.7});
  pdf.heading("Summary", 2);
  std::map<std::string, int> by_code;
  std::size_t possible = 0;
  for (const auto& d : r.defects) {
    if (d.possible)
      ++possible;
    else
      by_code[or_dash(std::string(core::pacp_code(d.kind)))]++;
  }
  std::string counts;
  for (const auto& [code, n] : by_code)
    counts += (counts.empty() ? "" : ", ") + code + ": " + std::to_string(n);
  const std::size_t reliable = r.reliable_sections().size();
  pdf.table(
      {"quantity", "value"},
      {{"length inspected", fmt(r.length_m(), 2) + (r.stations_assumed ? " m (assumed stations)" : " m")},
       {"base diameter", fmt(r.base.diameter_m, 4) + " ± " + fmt(r.base.diameter_sd_m, 4) + " m (" +
                             std::string(core::to_string(r.base.source)) + ")"},
       {"worst ovality (ASTM F1216: 100 (D_mean - D_min) / D_mean)",
        worst_with_sd(r, &core::SectionFit::ovality_pct, &core::SectionUncertainty::ovality_pct)},
       {"worst out-of-roundness (ISO 3162 / DNV: 100 (D_max - D_min) / D_nominal)",
        fmt(r.worst_reliable(&core::SectionFit::out_of_roundness_pct), 2) + " %"},
       {"least flow area (capacity lost, % of the nominal section)",
        worst_with_sd(r, &core::SectionFit::capacity_loss_pct, &core::SectionUncertainty::capacity_loss_pct)},
       {"settled deposits", deposits_text(r)},
       {"worst area loss",
        worst_with_sd(r, &core::SectionFit::area_loss_pct, &core::SectionUncertainty::area_loss_pct)},
       {"worst deflection",
        worst_with_sd(r, &core::SectionFit::deflection_pct, &core::SectionUncertainty::deflection_pct)},
       {"defects", std::to_string(r.defects.size() - possible) + " flagged" +
                       (counts.empty() ? "" : " (" + counts + ")") + ", " + std::to_string(possible) +
                       " possible (within their uncertainty of the threshold)"},
       {"sections", std::to_string(r.sections.size()) + " (" + std::to_string(reliable) + " reliable)"},
       {"pings", std::to_string(r.pings.size())},
       {"estimate used", "depth " + std::to_string(r.pings_with_depth) + ", attitude " +
                             std::to_string(r.pings_with_attitude) + ", IMU " +
                             (r.imu_used ? std::to_string(r.pings_with_imu) : std::string("not used")) +
                             " pings; wander period " + fmt(r.wander_period_s, 1) + " s (" +
                             r.wander_period_from + ")"},
       {"parse problems", std::to_string(r.parse_problems)}},
      {0.4, 0.6});
  pdf.heading("Defects", 2);
  if (r.defects.empty()) {
    pdf.paragraph("No defect beyond the thresholds: constriction " +
                  fmt(o.rules.constriction_area_loss_pct, 1) + " % area loss, elliptical deformation " +
                  fmt(o.rules.elliptical_ovality_pct, 1) + " % ovality, inward bulge " +
                  fmt(o.rules.inward_min_depth_pct, 1) + " % of the diameter, settled deposit " +
                  fmt(o.rules.deposit_min_height_pct, 1) + " % of the diameter high.");
  } else {
    std::vector<std::vector<std::string>> rows;
    for (const auto& d : r.defects) {
      rows.push_back({or_dash(std::string(core::pacp_code(d.kind))), std::string(core::to_string(d.kind)),
                      fmt(d.start_m, 2) + " ± " + fmt(d.start_sd_m, 2),
                      fmt(d.end_m, 2) + " ± " + fmt(d.end_sd_m, 2), value_text(d), clock_text(d),
                      d.possible ? std::string("possible") : std::to_string(d.severity)});
    }
    pdf.table({"code", "type", "start (m)", "end (m)", "largest value ± 1 sd", "clock", "severity"}, rows,
              {0.07, 0.25, 0.12, 0.12, 0.26, 0.08, 0.1});
    pdf.paragraph(
        "Each ± is one standard uncertainty (docs/inspection.md, \"Uncertainty\"). A possible defect "
        "exceeds its threshold by less than " +
        fmt(o.rules.flag_margin_sigmas, 1) + " standard uncertainties: it is listed, not graded.");
  }
  pdf.paragraph(core::describe_rules(o.rules));
  pdf.paragraph(resolution_note(r.resolution));
  pdf.heading("Figures", 2);
  for (const auto& f : figures)
    pdf.image(f.image, f.caption, f.image.width() == f.image.height() ? 0.6 : 1.0);
  if (!r.warnings.empty()) {
    pdf.heading("Notes from the analysis", 2);
    std::string notes;
    for (std::size_t k = 0; k < r.warnings.size() && k < 40; ++k) notes += r.warnings[k] + "\n";
    if (r.warnings.size() > 40) notes += "... " + std::to_string(r.warnings.size() - 40) + " more\n";
    pdf.paragraph(notes);
  }
  if (auto ok = pdf.finish(); !ok) return ok;
  remove_other_figures(out, figures);
  return {};
}

}  // namespace pipescan::reports
