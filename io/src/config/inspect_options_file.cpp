#include "pipescan/io/config/inspect_options_file.h"

#include <algorithm>
#include <string>

namespace pipescan::io {

std::vector<std::string> read_inspect_options(const ConfigFile& file, const InspectStageOptions& o,
                                              double nominal_diameter_m) {
  std::vector<std::string> errors;
  auto sections = file.section("inspect.sections");
  sections.read("window_rad", o.sections.window_rad);
  sections.read("stride_rad", o.sections.stride_rad);
  sections.read("min_points", o.sections.min_points);
  sections.read("max_gap_rad", o.sections.max_gap_rad);
  sections.read("max_centre_gap_fraction", o.sections.max_centre_gap_fraction);
  sections.read("max_ping_gap_s", o.sections.max_ping_gap_s);
  sections.add_errors(core::validate(o.sections));
  sections.append_errors_to(errors);

  o.fit.nominal_diameter_m = nominal_diameter_m;
  auto fit = file.section("inspect.section_fit");
  fit.read("bins", o.fit.bins);
  fit.read("max_radius_error_fraction", o.fit.max_radius_error_fraction);
  fit.read("tukey_c", o.fit.tukey_c);
  fit.read("residual_scale_floor_m", o.fit.residual_scale_floor_m);
  fit.read("gross_outlier_fraction", o.fit.gross_outlier_fraction);
  fit.read("iterations", o.fit.iterations);
  fit.read("convergence_m", o.fit.convergence_m);
  fit.read("inward_support_points", o.fit.inward_support_points);
  fit.read("max_residual_fraction", o.fit.max_residual_fraction);
  fit.read("debias_axes", o.fit.debias_axes);
  fit.read("min_inlier_fraction", o.fit.min_inlier_fraction);
  const auto fit_rules = core::validate(o.fit);
  fit.add_errors(fit_rules);
  fit.append_errors_to(errors);

  auto base = file.section("inspect.base_diameter");
  base.read("use_clean_sections", o.base.use_clean_sections);
  base.read("min_clean_sections", o.base.min_clean_sections);
  base.read("max_ovality_pct", o.base.max_ovality_pct);
  base.read("max_diameter_deviation_pct", o.base.max_diameter_deviation_pct);
  base.read("max_inward_fraction", o.base.max_inward_fraction);
  o.base.bins = o.fit.bins;
  o.base.nominal_diameter_m = nominal_diameter_m;
  // The fit's bins are reported under [inspect.section_fit] only.
  core::BaseDiameterOptions checked = o.base;
  if (!fit_rules.empty()) checked.bins = core::BaseDiameterOptions{}.bins;
  base.add_errors(core::validate(checked));
  base.append_errors_to(errors);

  auto defects = file.section("inspect.defects");
  defects.read("constriction_area_loss_pct", o.defects.constriction_area_loss_pct);
  defects.read("constriction_deflection_pct", o.defects.constriction_deflection_pct);
  defects.read("constriction_min_length_m", o.defects.constriction_min_length_m);
  defects.read("elliptical_ovality_pct", o.defects.elliptical_ovality_pct);
  defects.read("elliptical_min_length_m", o.defects.elliptical_min_length_m);
  defects.read("elliptical_lobe_asymmetry", o.defects.elliptical_lobe_asymmetry);
  defects.read("inward_min_depth_pct", o.defects.inward_min_depth_pct);
  defects.read("inward_noise_sigmas", o.defects.inward_noise_sigmas);
  defects.read("merge_gap_m", o.defects.merge_gap_m);
  std::vector<double> limits(o.defects.grade_limits_pct.begin(), o.defects.grade_limits_pct.end());
  defects.read("grade_limits_pct", limits);
  if (limits.size() == o.defects.grade_limits_pct.size()) {
    std::copy(limits.begin(), limits.end(), o.defects.grade_limits_pct.begin());
  } else {
    defects.add_errors({"grade_limits_pct: " + std::to_string(limits.size()) + " values, expected " +
                        std::to_string(o.defects.grade_limits_pct.size())});
  }
  defects.add_errors(core::validate(o.defects));
  defects.append_errors_to(errors);
  return errors;
}

}  // namespace pipescan::io
