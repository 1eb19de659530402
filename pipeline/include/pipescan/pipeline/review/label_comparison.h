#pragma once
// Two labelers' files for one log compared (core/eval/label_agreement.h): what `pipescan evaluate
// --labels A --labels B` prints and the desktop app shows, as text and as JSON.
#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "pipescan/core/eval/label_agreement.h"
#include "pipescan/io/io_error.h"

namespace pipescan::pipeline {

struct LabelComparison {
  std::filesystem::path a, b;
  core::LabelAgreement agreement;
};

// Reads both files (labels CSVs or simulator truth) for the log named log_name.
io::Result<LabelComparison> compare_labels(const std::filesystem::path& a, const std::filesystem::path& b,
                                           const std::string& log_name);
// The totals, kappa and range differences, then the `listed` largest per-profile differences.
std::string comparison_text(const LabelComparison& c, std::size_t listed = 10);
// Everything, every profile's difference included.
nlohmann::json comparison_json(const LabelComparison& c);

}  // namespace pipescan::pipeline
