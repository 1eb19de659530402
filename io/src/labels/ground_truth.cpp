#include "pipescan/io/labels/ground_truth.h"

#include <cmath>
#include <fstream>
#include <vector>

#include "pipescan/io/labels/csv_line.h"
#include "pipescan/io/labels/range_labels.h"

namespace pipescan::io {
namespace {

// The simulator's truth, or nullopt when the file is not one (then it is read as a labels file).
std::optional<Result<GroundTruth>> read_sim_truth(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line) && (++line_no, line.empty() || line[0] == '#')) {
  }
  const auto header = split_csv_line(line);
  std::map<std::string, std::size_t> column;
  for (std::size_t i = 0; i < header.size(); ++i) column[header[i]] = i;
  if (!column.count("wall_range_m") || !column.count("index")) return std::nullopt;
  auto fail = [&](const std::string& field, const std::string& what) -> std::optional<Result<GroundTruth>> {
    return Result<GroundTruth>(
        tl::unexpected(IoError{file, 0, std::nullopt, "truth: " + field, what, line_no}));
  };
  for (const char* name : {"time_s", "angle_grad"})
    if (!column.count(name)) return fail(name, "the truth header has no such column");
  GroundTruth truth;
  truth.kind = "simulator truth";
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty() || line[0] == '#' || line == "\r") continue;
    const auto cells = split_csv_line(line);
    auto cell = [&](const char* name) -> std::string {
      const auto it = column.find(name);
      return it != column.end() && it->second < cells.size() ? cells[it->second] : std::string();
    };
    TruthPing t;
    const auto index = parse_csv_number(cell("index"));
    const auto time = parse_csv_number(cell("time_s"));
    const auto angle = parse_csv_number(cell("angle_grad"));
    constexpr double kMaxIndex = 1e15;  // far beyond any log, well inside size_t and exact in a double
    if (!index || *index < 0 || *index > kMaxIndex || *index != std::floor(*index))
      return fail("index", "'" + cell("index") + "' is not a ping index");
    if (!time) return fail("time_s", "'" + cell("time_s") + "' is not a finite number");
    if (!angle) return fail("angle_grad", "'" + cell("angle_grad") + "' is not a finite number");
    t.time_s = *time;
    t.angle_grad = *angle;
    if (!cell("wall_range_m").empty()) {
      t.range_m = parse_csv_number(cell("wall_range_m"));
      if (!t.range_m || *t.range_m < 0.0 || *t.range_m > kMaxLabelRange_m)
        return fail("wall_range_m", "'" + cell("wall_range_m") + "' is not a range (0 to 100 m)");
    }
    if (cell("dropout") == "1") t.range_m.reset();  // nothing was rendered: no wall to find
    truth.pings[static_cast<std::size_t>(*index)] = t;
  }
  return Result<GroundTruth>(std::move(truth));
}

}  // namespace

Result<GroundTruth> read_ground_truth(const std::filesystem::path& file, const std::string& log_name) {
  if (auto sim = read_sim_truth(file)) return std::move(*sim);
  auto labels = read_range_labels(file);
  if (!labels) return tl::unexpected(labels.error());
  GroundTruth truth;
  truth.kind = "labels";
  for (const auto& l : *labels) {
    if (!l.log.empty() && l.log != log_name) {
      ++truth.other_logs;
      continue;
    }
    truth.duplicates += truth.pings.count(l.ping_index);
    truth.pings[l.ping_index] = TruthPing{l.range_m, l.time_s, l.angle_grad};
  }
  return truth;
}

}  // namespace pipescan::io
