#pragma once
// One inspection's complete report into a folder: the machine-readable files (inspection_files.h),
// the PNG figures (report_figures.h) and report.pdf: metadata, summary table, defect table, and every
// figure with its caption and scale. Headless (needs a QGuiApplication on the offscreen platform).
#include <filesystem>

#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/io/io_error.h"
#include "pipescan/reports/inspection_result.h"

namespace pipescan::reports {

struct ReportOptions {
  core::DefectDetectorOptions rules;  // the thresholds drawn as bands
  double ping360_zero_clock_hour = 12.0;
  bool ping360_clockwise = true;
  bool figures = true;  // false: files only (the analysis benchmark)
};

io::Result<void> write_report(const std::filesystem::path& out_dir, const InspectionResult& result,
                              const ReportOptions& options);

// One line for a batch index: the worst defect ("DFBI severity 4 at 12.30 m, 9 o'clock") or "none".
std::string worst_defect_text(const InspectionResult& result);

}  // namespace pipescan::reports
