#pragma once
// pipescan-view's command line: the paths to open, the inspection options `report` takes (one
// declaration, app/common/inspection_cli.h), a scripted screenshot, and labeling mode.
#include <CLI/CLI.hpp>
#include <optional>
#include <string>
#include <vector>

#include "inspection_cli.h"
#include "pipescan/pipeline/review/label_session.h"

namespace pipescan::view {

struct ViewArgs {
  std::vector<std::string> paths;
  app::InspectionArgs inspection;
  std::string screenshot;          // PNG to write, then exit
  std::optional<double> at_s;      // the cursor for the screenshot (default: the end of the first turn)
  std::string size = "1600x1000";  // WxH of the screenshot
  std::string view = "window";     // what the screenshot shows: a view name or the whole window
  std::string label_log, labels_file, labeler = "anonymous", order = "sequential";
  std::size_t every_nth = 10, limit = 0;
};

void add_view_options(CLI::App& cli, ViewArgs& args);
// "WxH" -> (w, h) with both in [16, 16384]; nullopt if malformed.
std::optional<std::pair<int, int>> parse_size(const std::string& text);
// The labeling options of the arguments; nullopt (with *error) when they are not valid.
std::optional<pipeline::LabelSessionOptions> label_options(const ViewArgs& args, std::string* error);

}  // namespace pipescan::view
