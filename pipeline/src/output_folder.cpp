#include "pipescan/pipeline/output_folder.h"

#include <vector>

namespace pipescan::pipeline {
namespace {

std::filesystem::path canonical_of(const std::filesystem::path& p) {
  std::error_code ec;
  auto c = std::filesystem::weakly_canonical(std::filesystem::absolute(p, ec), ec);
  return ec ? p.lexically_normal() : c;
}

}  // namespace

io::Result<void> check_output_folder(const std::filesystem::path& out, const io::Session& session,
                                     const InspectionOptions& options) {
  const auto folder = canonical_of(out);
  std::error_code ec;
  if (std::filesystem::exists(folder / io::kSessionFileName, ec))
    return tl::unexpected(io::file_error(
        out, "--out",
        "is a session folder (it holds session.toml); its recordings and truth stay untouched"));
  std::vector<std::filesystem::path> inputs(options.timeline.logs.begin(), options.timeline.logs.end());
  for (const auto& f : {session.ping360, session.ping1d, session.telemetry, options.timeline.ping1d,
                        options.timeline.telemetry})
    if (f) inputs.push_back(*f);
  if (!options.station.table.empty()) inputs.push_back(options.station.table);
  if (options.config) inputs.push_back(options.config->file());
  for (const auto& input : inputs) {
    if (canonical_of(input).parent_path() == folder)
      return tl::unexpected(io::file_error(
          out, "--out", "holds an input (" + input.string() + "); write the outputs to another folder"));
  }
  return {};
}

}  // namespace pipescan::pipeline
