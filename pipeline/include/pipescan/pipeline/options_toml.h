#pragma once
// The tunable options as a pipeline config (TOML) that --config reads back to the same values:
// [ranges...], [track]'s own keys and [inspect...], from the options' field lists. Left out: the
// estimator's and the circle fit's tables (resolve() tunes them to the pipe radius; written, they
// would pin one radius's values) and the mounting (command-line options).
#include <string>

#include "pipescan/pipeline/inspection_options.h"

namespace pipescan::pipeline {

std::string options_toml(const InspectionOptions& options);

}  // namespace pipescan::pipeline
