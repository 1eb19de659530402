#include "pipescan/io/config/inspect_options_file.h"

#include "pipescan/io/config/options_reader.h"

namespace pipescan::io {

std::vector<std::string> read_inspect_options(const ConfigFile& file, const InspectStageOptions& o,
                                              double nominal_diameter_m) {
  std::vector<std::string> errors;
  OptionsReader::read_table(file, "inspect.centre_smoothing", o.centre_smoothing, errors);
  OptionsReader::read_table(file, "inspect.sections", o.sections, errors);
  o.fit.nominal_diameter_m = nominal_diameter_m;
  const std::size_t before_fit = errors.size();
  OptionsReader::read_table(file, "inspect.section_fit", o.fit, errors);
  const bool fit_ok = errors.size() == before_fit;
  o.base.bins = o.fit.bins;
  o.base.nominal_diameter_m = nominal_diameter_m;
  // The fit's bins are reported under [inspect.section_fit] only.
  OptionsReader base(file, "inspect.base_diameter");
  visit_fields(base, o.base);
  core::BaseDiameterOptions checked = o.base;
  if (!fit_ok) checked.bins = core::BaseDiameterOptions{}.bins;
  base.finish(checked, errors);
  OptionsReader::read_table(file, "inspect.defects", o.defects, errors);
  return errors;
}

}  // namespace pipescan::io
