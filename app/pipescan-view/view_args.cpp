#include "view_args.h"

#include "cli_checks.h"

namespace pipescan::view {
namespace {

constexpr int kMinSidePx = 16, kMaxSidePx = 16384;

}  // namespace

void add_view_options(CLI::App& cli, ViewArgs& a) {
  cli.add_option("paths", a.paths, "Ping360 logs or session folders to open (the first is shown)");
  app::add_inspection_options(cli, a.inspection);
  cli.add_option("--screenshot", a.screenshot, "Render to this PNG and exit (no window is shown)");
  cli.add_option("--at", a.at_s, "Cursor time for --screenshot (s on the log's clock)")
      ->check(app::finite_in(-1e9, 1e9));
  cli.add_option("--size", a.size, "Screenshot size WxH in pixels")->capture_default_str();
  cli.add_option(
         "--view", a.view,
         "What --screenshot shows: window, fan, waterfall, ascan, track, section, along, defects, 3d, tuning")
      ->capture_default_str();
  cli.add_option("--label", a.label_log, "Open this log straight into labeling mode")
      ->check(CLI::ExistingPath);
  cli.add_option("--labels", a.labels_file, "The labels CSV to write (resumed when it exists)");
  cli.add_option("--labeler", a.labeler, "Who labels (recorded in every row)")->capture_default_str();
  cli.add_option("--order", a.order, "Labeling order: sequential, every_nth, stratified or uncertainty")
      ->capture_default_str();
  cli.add_option("--every", a.every_nth, "every_nth: label every Nth profile")->check(CLI::Range(1, 1000000));
  cli.add_option("--limit", a.limit, "Profiles to label (0 = all the order gives)");
}

std::optional<std::pair<int, int>> parse_size(const std::string& text) {
  const auto x = text.find('x');
  if (x == std::string::npos) return std::nullopt;
  try {
    std::size_t used_w = 0, used_h = 0;
    const int w = std::stoi(text.substr(0, x), &used_w), h = std::stoi(text.substr(x + 1), &used_h);
    if (used_w != x || used_h != text.size() - x - 1) return std::nullopt;
    if (w < kMinSidePx || h < kMinSidePx || w > kMaxSidePx || h > kMaxSidePx) return std::nullopt;
    return std::pair{w, h};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

std::optional<pipeline::LabelSessionOptions> label_options(const ViewArgs& a, std::string* error) {
  pipeline::LabelSessionOptions o;
  const auto order = pipeline::parse_label_order(a.order);
  if (!order) {
    *error = "--order " + a.order + ": not sequential, every_nth, stratified or uncertainty";
    return std::nullopt;
  }
  o.order = *order;
  o.every_nth = a.every_nth;
  o.limit = a.limit;
  o.labeler = a.labeler;
  if (const auto problems = pipeline::validate(o); !problems.empty()) {
    *error = problems.front();
    return std::nullopt;
  }
  if (a.labels_file.empty()) {
    *error = "--label needs --labels FILE";
    return std::nullopt;
  }
  return o;
}

}  // namespace pipescan::view
