#pragma once
// Reads the inspection stages' options from the project config (TOML), keys = field names of
// CentreSmootherOptions [inspect.centre_smoothing], SectionBuilderOptions [inspect.sections],
// SectionFitOptions [inspect.section_fit], BaseDiameterOptions [inspect.base_diameter] and
// DefectDetectorOptions [inspect.defects] (grade_limits_pct: four numbers); not keys: the nominal diameters
// (the pipe's) and the base's bins (the fit's). Returns every problem ("file:line: section.key ...", unknown
// keys, each validate()).
#include <string>
#include <vector>

#include "pipescan/core/inspect/base_diameter.h"
#include "pipescan/core/inspect/centre_smoother.h"
#include "pipescan/core/inspect/defect_detector.h"
#include "pipescan/core/inspect/section_builder.h"
#include "pipescan/core/inspect/section_fit.h"
#include "pipescan/io/config/config_file.h"

namespace pipescan::io {

struct InspectStageOptions {
  core::CentreSmootherOptions& centre_smoothing;
  core::SectionBuilderOptions& sections;
  core::SectionFitOptions& fit;
  core::BaseDiameterOptions& base;
  core::DefectDetectorOptions& defects;
};

// Absent keys keep the values passed in; nominal_diameter_m (> 0: twice the pipe radius) is set on
// the fit and the base. Empty = all read and valid. Not thread-safe.
std::vector<std::string> read_inspect_options(const ConfigFile& file, const InspectStageOptions& options,
                                              double nominal_diameter_m);

}  // namespace pipescan::io
