#pragma once
// Reads the inspection stages' options from the project config (TOML), keys = field names:
// [inspect.sections] (SectionBuilderOptions: window_rad, stride_rad, min_points, max_gap_rad,
// max_centre_gap_fraction, max_ping_gap_s), [inspect.section_fit] (SectionFitOptions: bins,
// max_radius_error_fraction, tukey_c, residual_scale_floor_m, gross_outlier_fraction, iterations,
// convergence_m, inward_support_points, max_residual_fraction, debias_axes, min_inlier_fraction),
// [inspect.base_diameter] (BaseDiameterOptions: use_clean_sections, min_clean_sections,
// max_ovality_pct, max_diameter_deviation_pct, max_inward_fraction) and [inspect.defects]
// (DefectDetectorOptions: every field; grade_limits_pct an array of four numbers). The nominal
// diameter of the fit and the base is the pipe's (nominal_diameter_m: twice the radius of --radius
// or the session), not a config key; the base diameter's polygon takes the section fit's bins.
// Absent keys keep the values passed in.
// Returns every problem ("file:line: section.key ...", wrong types, unknown keys, then each stage's
// validate()); empty = all read and valid. Not thread-safe.
#include <string>
#include <vector>

#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/io/config/config_file.h"

namespace pipescan::io {

struct InspectStageOptions {
  core::SectionBuilderOptions& sections;
  core::SectionFitOptions& fit;
  core::BaseDiameterOptions& base;
  core::DefectDetectorOptions& defects;
  double nominal_diameter_m = 0.0;  // > 0
};

std::vector<std::string> read_inspect_options(const ConfigFile& file, const InspectStageOptions& options);

}  // namespace pipescan::io
