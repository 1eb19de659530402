#include "pipescan/reports/inspection_files.h"

#include <array>
#include <charconv>
#include <cmath>
#include <numbers>
#include <system_error>

#include "pipescan/io/output/output_file.h"
#include "pipescan/reports/inspection_report.h"
#include "pipescan/viz/colour_map.h"

namespace pipescan::reports {
namespace {

using nlohmann::json;

constexpr double kTwoPi = 2.0 * std::numbers::pi;
// Deviation colour scale of the mesh: +-5 % of the base radius spans the diverging map.
constexpr double kMeshDeviationScaleFraction = 0.05;

// Fixed-point text for CSV: deterministic and readable (mm resolution is 0.001 m).
// std::to_chars: the same correctly rounded digits as a stream's std::fixed, without a stream per
// value (they were most of sections.csv's cost).
std::string fixed(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  std::array<char, 512> buffer;  // any finite double: <= 309 digits before the point
  const auto end =
      std::to_chars(buffer.data(), buffer.data() + buffer.size(), v, std::chars_format::fixed, decimals);
  return end.ec == std::errc{} ? std::string(buffer.data(), end.ptr) : std::string();
}

}  // namespace

json defect_json(const core::Defect& d) {
  return {{"type", std::string(core::to_string(d.kind))},
          {"code", std::string(core::pacp_code(d.kind))},
          {"start_m", d.start_m},
          {"end_m", d.end_m},
          {"max_station_m", d.max_station_m},
          {"max_value", d.max_value},
          {"value_name", std::string(core::value_name(d.kind))},
          {"clock", d.clock},
          {"clock_opposite", d.clock_opposite},
          {"severity", d.severity},
          {"max_deflection_pct", d.max_deflection_pct},
          {"max_area_loss_pct", d.max_area_loss_pct},
          {"sections", d.sections},
          {"status", std::string(core::status(d))},
          {"max_value_sd", d.max_value_sd},
          {"start_sd_m", d.start_sd_m},
          {"end_sd_m", d.end_sd_m},
          {"clock_sd_h", d.clock_sd_h},
          {"margin_sigmas", d.margin_sigmas},
          {"height_m", d.height_m},
          {"height_pct", d.height_pct},
          {"height_sd_pct", d.height_sd_pct},
          {"volume_m3", d.volume_m3},
          {"volume_sd_m3", d.volume_sd_m3}};
}

json defects_json(const InspectionResult& r) {
  json a = json::array();
  for (const auto& d : r.defects) a.push_back(defect_json(d));
  return a;
}

json summary_json(const InspectionResult& r) {
  const std::size_t reliable = r.reliable_sections().size();
  json by_type = json::object();
  std::size_t possible = 0;
  for (const auto& d : r.defects) {
    by_type[std::string(core::to_string(d.kind))] =
        by_type.value(std::string(core::to_string(d.kind)), 0) + 1;
    possible += d.possible ? 1 : 0;
  }
  // The worst reliable value of a figure and its standard uncertainty there.
  auto worst_sd = [&](double core::SectionFit::*field, double core::SectionUncertainty::*sd) {
    const SectionRecord* s = r.worst_reliable_section(field);
    return s ? s->fit.sd.*sd : 0.0;
  };
  const InspectionResult::DepositTotals deposits = r.deposit_totals();
  const auto& m = r.session.metadata;
  json j{{"schema", "pipescan.summary/1"},
         {"id", r.id},
         {"pipe_id", m.pipe_id},
         {"material", m.material},
         {"date", m.date},
         {"location", m.location},
         {"length_m", r.length_m()},
         {"base_diameter_m", r.base.diameter_m},
         {"base_diameter_sd_m", r.base.diameter_sd_m},
         {"base_source", std::string(core::to_string(r.base.source))},
         {"worst_ovality_pct", r.worst_reliable(&core::SectionFit::ovality_pct)},
         {"worst_area_loss_pct", r.worst_reliable(&core::SectionFit::area_loss_pct)},
         {"worst_deflection_pct", r.worst_reliable(&core::SectionFit::deflection_pct)},
         {"worst_ovality_sd_pct",
          worst_sd(&core::SectionFit::ovality_pct, &core::SectionUncertainty::ovality_pct)},
         {"worst_area_loss_sd_pct",
          worst_sd(&core::SectionFit::area_loss_pct, &core::SectionUncertainty::area_loss_pct)},
         {"worst_deflection_sd_pct",
          worst_sd(&core::SectionFit::deflection_pct, &core::SectionUncertainty::deflection_pct)},
         {"worst_out_of_roundness_pct", r.worst_reliable(&core::SectionFit::out_of_roundness_pct)},
         {"worst_capacity_loss_pct", r.worst_reliable(&core::SectionFit::capacity_loss_pct)},
         {"worst_capacity_loss_sd_pct",
          worst_sd(&core::SectionFit::capacity_loss_pct, &core::SectionUncertainty::capacity_loss_pct)},
         {"deposits",
          {{"count", deposits.count},
           {"volume_m3", deposits.volume_m3},
           {"volume_sd_m3", deposits.volume_sd_m3},
           {"largest_height_pct", deposits.largest_height_pct}}},
         {"defects", defects_json(r)},
         {"defects_flagged", r.defects.size() - possible},
         {"defects_possible", possible},
         {"defects_by_type", by_type},
         {"sections", r.sections.size()},
         {"reliable_sections", reliable},
         {"pings", r.pings.size()},
         {"parse_problems", r.parse_problems},
         {"settings",
          {{"radius_m", r.radius_m},
           {"speed_of_sound_m_s", r.speed_of_sound_m_s},
           {"detector", r.detector},
           {"estimator", r.estimator},
           {"station_source", r.station_source}}}};
  if (m.nominal_diameter_m) j["nominal_diameter_m"] = *m.nominal_diameter_m;
  j["worst_defect"] = worst_defect_text(r);  // read back for the index when the report is up to date
  j["resolution"] = {{"helix_pitch_m", r.resolution.helix_pitch_m},
                     {"angular_step_deg", r.resolution.angular_step_rad * 180.0 / std::numbers::pi},
                     {"note", resolution_note(r.resolution)}};
  j["estimate"] = {{"pings_with_depth", r.pings_with_depth}, {"pings_with_attitude", r.pings_with_attitude},
                   {"pings_with_imu", r.pings_with_imu},     {"imu_used", r.imu_used},
                   {"wander_period_s", r.wander_period_s},   {"wander_period_from", r.wander_period_from}};
  j["options"] = r.options;
  json conventions = json::object();
  for (const auto& [field, convention] : core::section_conventions())
    conventions[std::string(field)] = std::string(convention);
  j["conventions"] = conventions;
  return j;
}

io::Result<void> write_sections_csv(const std::filesystem::path& file, const InspectionResult& r,
                                    const TimeWindow& window) {
  return io::write_file_with(file, [&](std::ostream& out) {
    out << "# pipescan sections of " << r.id << "; station source: " << r.station_source << "; base "
        << fixed(r.base.diameter_m, 4) << " m (" << core::to_string(r.base.source) << ")\n";
    for (const auto& [field, convention] : core::section_conventions())
      out << "# " << field << ": " << convention << "\n";
    out << "index,station_m,station_start_m,station_end_m,t_start_s,t_end_s,points,"
           "d_mean_m,d_min_m,d_max_m,d_horizontal_m,d_vertical_m,"
           "ovality_pct,out_of_roundness_pct,deflection_pct,area_m2,area_loss_pct,"
           "circle_x_m,circle_z_m,circle_radius_m,residual_sigma_m,"
           "max_inward_deviation_m,max_inward_clock,"
           "d_mean_sd_m,d_min_sd_m,d_max_sd_m,ovality_sd_pct,deflection_sd_pct,area_loss_sd_pct,"
           "max_inward_deviation_sd_m,"
           "deposit_height_m,deposit_height_pct,deposit_area_m2,flow_area_m2,flow_area_pct,"
           "deposit_height_sd_m,flow_area_sd_pct,"
           "constricted,elliptical,inward_bulge,deposit,reliable,reasons\n";
    for (const auto& s : r.sections) {
      const core::SectionFit& f = s.fit;
      if (f.t_end_s < window.from_s || f.t_start_s > window.to_s) continue;
      out << f.index << ',' << fixed(f.station_m, 3) << ',' << fixed(f.station_start_m, 3) << ','
          << fixed(f.station_end_m, 3) << ',' << fixed(f.t_start_s, 3) << ',' << fixed(f.t_end_s, 3) << ','
          << f.points << ',' << fixed(f.d_mean_m, 4) << ',' << fixed(f.d_min_m, 4) << ','
          << fixed(f.d_max_m, 4) << ',' << fixed(f.d_horizontal_m, 4) << ',' << fixed(f.d_vertical_m, 4)
          << ',' << fixed(f.ovality_pct, 2) << ',' << fixed(f.out_of_roundness_pct, 2) << ','
          << fixed(f.deflection_pct, 2) << ',' << fixed(f.area_m2, 5) << ',' << fixed(f.area_loss_pct, 2)
          << ',' << fixed(f.circle.centre_m.x(), 4) << ',' << fixed(f.circle.centre_m.y(), 4) << ','
          << fixed(f.circle.radius_m, 4) << ',' << fixed(f.residual_sigma_m, 4) << ','
          << fixed(f.max_inward_deviation_m, 4) << ',' << core::clock_hour(f.max_inward_clock_rad) << ','
          << fixed(f.sd.d_mean_m, 4) << ',' << fixed(f.sd.d_min_m, 4) << ',' << fixed(f.sd.d_max_m, 4) << ','
          << fixed(f.sd.ovality_pct, 2) << ',' << fixed(f.sd.deflection_pct, 2) << ','
          << fixed(f.sd.area_loss_pct, 2) << ',' << fixed(f.sd.max_inward_deviation_m, 4) << ','
          << fixed(f.deposit_height_m, 4) << ',' << fixed(f.deposit_height_pct, 2) << ','
          << fixed(f.deposit_area_m2, 5) << ',' << fixed(f.flow_area_m2, 5) << ','
          << fixed(f.flow_area_pct, 2) << ',' << fixed(f.sd.deposit_height_m, 4) << ','
          << fixed(f.sd.flow_area_pct, 2) << ',' << int{s.verdict.constricted} << ','
          << int{s.verdict.elliptical} << ',' << int{s.verdict.inward_bulge} << ',' << int{s.verdict.deposit}
          << ',' << int{f.reliable()} << ',' << f.reasons() << '\n';
    }
  });
}

io::Result<void> write_pings_csv(const std::filesystem::path& file, const InspectionResult& r,
                                 const TimeWindow& window) {
  return io::write_file_with(file, [&](std::ostream& out) {
    out << "# pipescan pings of " << r.id << "; detector " << r.detector << ", estimator " << r.estimator
        << "; an empty cell = none\n";
    out << "t_s,angle_rad,beam_clock_rad,range_m,raw_range_m,confidence,strength,intensity,station_m,e_x_m,e_"
           "z_m,"
           "var_x_m2,var_z_m2,w_x,w_z,roll_rad,pipe_x_m,pipe_z_m,track_flags\n";
    r.pings.for_each([&](const PingRecord& p) {
      if (p.t_s < window.from_s || p.t_s > window.to_s) return;
      out << fixed(p.t_s, 3);
      for (const float v : {p.angle_rad, p.beam_clock_rad, p.range_m, p.raw_range_m, p.confidence, p.strength,
                            p.intensity, p.station_m, p.e_x_m, p.e_z_m, p.var_x_m2, p.var_z_m2, p.w_x, p.w_z,
                            p.roll_rad, p.pipe_x_m, p.pipe_z_m})
        out << ',' << fixed(v, 6);
      out << ',' << p.track_flags << '\n';
    });
  });
}

io::Result<void> write_defects_files(const std::filesystem::path& csv, const std::filesystem::path& json_file,
                                     const InspectionResult& r) {
  auto written = io::write_file_with(csv, [&](std::ostream& out) {
    out << "# pipescan defects of " << r.id << "; station source: " << r.station_source << "\n";
    out << "type,code,start_m,end_m,max_station_m,max_value,value_name,clock,clock_opposite,severity,"
           "max_deflection_pct,max_area_loss_pct,sections,status,max_value_sd,start_sd_m,end_sd_m,clock_sd_h,"
           "margin_sigmas,height_m,height_pct,height_sd_pct,volume_m3,volume_sd_m3\n";
    for (const auto& d : r.defects) {
      out << core::to_string(d.kind) << ',' << core::pacp_code(d.kind) << ',' << fixed(d.start_m, 3) << ','
          << fixed(d.end_m, 3) << ',' << fixed(d.max_station_m, 3) << ',' << fixed(d.max_value, 2) << ','
          << core::value_name(d.kind) << ',' << d.clock << ',' << d.clock_opposite << ',' << d.severity << ','
          << fixed(d.max_deflection_pct, 2) << ',' << fixed(d.max_area_loss_pct, 2) << ',' << d.sections
          << ',' << core::status(d) << ',' << fixed(d.max_value_sd, 2) << ',' << fixed(d.start_sd_m, 3) << ','
          << fixed(d.end_sd_m, 3) << ',' << fixed(d.clock_sd_h, 1) << ',' << fixed(d.margin_sigmas, 1) << ','
          << fixed(d.height_m, 4) << ',' << fixed(d.height_pct, 2) << ',' << fixed(d.height_sd_pct, 2) << ','
          << fixed(d.volume_m3, 4) << ',' << fixed(d.volume_sd_m3, 4) << '\n';
    }
  });
  if (!written) return written;
  return io::write_file(json_file, defects_json(r).dump(2) + "\n");
}

io::Result<void> write_summary_json(const std::filesystem::path& file, const InspectionResult& r) {
  return io::write_file(file, summary_json(r).dump(2) + "\n");
}

io::Result<void> write_wall_ply(const std::filesystem::path& cloud_file,
                                const std::filesystem::path& mesh_file, const InspectionResult& r,
                                io::PlyEncoding encoding) {
  // The cloud: every detected wall point in the pipe frame (body point minus the centre track, rolled
  // level), at its station; streamed from the spooled pings (a first pass counts them for the header).
  const double base_radius = r.base.diameter_m > 0 ? r.base.diameter_m / 2 : r.radius_m;
  auto in_cloud = [](const PingRecord& p) { return std::isfinite(p.pipe_x_m) && std::isfinite(p.pipe_z_m); };
  std::size_t points = 0;
  r.pings.for_each([&](const PingRecord& p) { points += in_cloud(p) ? 1 : 0; });
  auto cloud = io::WallCloudWriter::open(cloud_file, points, encoding);
  if (!cloud) return tl::unexpected(cloud.error());
  r.pings.for_each([&](const PingRecord& p) {
    if (!in_cloud(p)) return;
    cloud->add({p.pipe_x_m, p.station_m, p.pipe_z_m, p.intensity, p.range_m, p.angle_rad, p.station_m,
                static_cast<float>(std::hypot(p.pipe_x_m, p.pipe_z_m) - base_radius)});
  });
  if (auto ok = cloud->finish(); !ok) return ok;
  // The mesh: each reliable section's radial profile around its fitted centre, at its bins' stations,
  // read back from the spool a row at a time.
  const std::vector<std::size_t> rows = r.reliable_sections();
  const viz::ColourTable& colours = viz::colour_table(viz::ColourMap::Diverging);
  const double scale = kMeshDeviationScaleFraction * base_radius;
  const std::size_t bins = r.section_profiles.bins();
  // The bins' clock directions, the same for every row.
  std::vector<Eigen::Vector2d> direction(bins);
  for (std::size_t b = 0; b < bins; ++b) {
    const double clock = kTwoPi * static_cast<double>(b) / static_cast<double>(bins);
    direction[b] = {std::sin(clock), std::cos(clock)};
  }
  return io::write_wall_mesh(
      mesh_file, static_cast<int>(rows.size()), static_cast<int>(bins),
      [&](int row, std::span<std::array<float, 3>> vertices, std::span<std::array<std::uint8_t, 3>> rgb) {
        const SectionRecord s = r.section(rows[static_cast<std::size_t>(row)]);
        const core::SectionFit& f = s.fit;
        const Eigen::Vector2d centre = f.ellipse_ok ? f.ellipse.centre_m : f.circle.centre_m;
        for (std::size_t b = 0; b < bins; ++b) {
          const double radius = f.radius_m[b];
          vertices[b] = {static_cast<float>(centre.x() + radius * direction[b].x()),
                         static_cast<float>(f.bin_station_m[b]),
                         static_cast<float>(centre.y() + radius * direction[b].y())};
          const double t = std::clamp(f.deviation_m[b] / scale, -1.0, 1.0);
          const QRgb c = colours[static_cast<std::size_t>(std::lround((t + 1.0) * 127.5))];
          rgb[b] = {static_cast<std::uint8_t>(qRed(c)), static_cast<std::uint8_t>(qGreen(c)),
                    static_cast<std::uint8_t>(qBlue(c))};
        }
      },
      encoding);
}

io::Result<void> write_inspection_files(const std::filesystem::path& out, const InspectionResult& r,
                                        io::PlyEncoding encoding) {
  std::filesystem::create_directories(out);
  if (auto ok = write_sections_csv(out / "sections.csv", r); !ok) return ok;
  if (auto ok = write_defects_files(out / "defects.csv", out / "defects.json", r); !ok) return ok;
  if (auto ok = write_summary_json(out / "summary.json", r); !ok) return ok;
  return write_wall_ply(out / "cloud.ply", out / "mesh.ply", r, encoding);
}

}  // namespace pipescan::reports
