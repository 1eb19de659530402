#include "pipescan/io/config/track_options_file.h"

#include "pipescan/io/config/options_reader.h"

namespace pipescan::io {

std::vector<std::string> read_track_options(const ConfigFile& file, core::CentreTrackerOptions& t,
                                            timeline::NavInterpolatorOptions& nav) {
  std::vector<std::string> errors;
  // [track] holds the tracker's and the interpolation's keys; the caller validates them all, after
  // its command-line overrides.
  OptionsReader reader(file, "track", false);
  visit_fields(reader, t);
  visit_fields(reader, nav);
  reader.finish(t, errors);
  return errors;
}

std::vector<std::string> read_track_estimator_options(const ConfigFile& file,
                                                      core::CentreEstimatorOptions& e) {
  std::vector<std::string> errors;
  OptionsReader::read_table(file, "track.circle_fit", e.circle_fit, errors, false);
  OptionsReader::read_table(file, "track.estimator", e, errors, false);
  if (errors.empty()) {
    for (auto& m : core::validate(e)) errors.push_back(file.file().string() + ": " + std::move(m));
  }
  return errors;
}

}  // namespace pipescan::io
