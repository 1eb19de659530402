#pragma once
// The machine-readable outputs of one inspection (docs/outputs.md has every column and field):
//   sections.csv   one row per cross-section: station, diameters, ovality, area loss, reliability
//   defects.csv    one row per defect; defects.json the same objects as a JSON array
//   cloud.ply      the wall points (x, y, z, intensity, range, angle, station, deviation)
//   mesh.ply       the wall surface (sections x angle bins), coloured by radial deviation
//   summary.json   length, base diameter, worst ovality and area loss, defects, settings
// Every file names the conventions and sources behind its numbers. Deterministic: the same result
// gives the same bytes.
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "pipescan/io/io_error.h"
#include "pipescan/io/ply/wall_ply.h"
#include "pipescan/reports/inspection_result.h"

namespace pipescan::reports {

nlohmann::json defect_json(const core::Defect& defect);
nlohmann::json defects_json(const InspectionResult& result);
nlohmann::json summary_json(const InspectionResult& result);

// A span of the timeline (s) an export keeps: the sections that overlap it, the pings inside it.
struct TimeWindow {
  double from_s = -INFINITY, to_s = INFINITY;
};
io::Result<void> write_sections_csv(const std::filesystem::path& file, const InspectionResult& result,
                                    const TimeWindow& window = {});
// One row per Ping360 ping: time, angle, range, confidence, station, centre, variances, weights,
// the wall point in the pipe frame and the tracker's flags (the viewer's CSV export).
io::Result<void> write_pings_csv(const std::filesystem::path& file, const InspectionResult& result,
                                 const TimeWindow& window = {});
io::Result<void> write_defects_files(const std::filesystem::path& csv, const std::filesystem::path& json,
                                     const InspectionResult& result);
io::Result<void> write_summary_json(const std::filesystem::path& file, const InspectionResult& result);
// cloud.ply and mesh.ply.
io::Result<void> write_wall_ply(const std::filesystem::path& cloud, const std::filesystem::path& mesh,
                                const InspectionResult& result, io::PlyEncoding encoding);

// All of the above into out_dir with their standard names.
io::Result<void> write_inspection_files(const std::filesystem::path& out_dir, const InspectionResult& result,
                                        io::PlyEncoding encoding = io::PlyEncoding::Binary);

}  // namespace pipescan::reports
