#include "pipescan/io/session/station_table.h"

#include <cerrno>
#include <fstream>
#include <optional>
#include <string>

#include "pipescan/io/labels/csv_line.h"

namespace pipescan::io {
namespace {

std::optional<std::size_t> find_column(const std::vector<std::string>& header,
                                       std::initializer_list<const char*> names) {
  for (const char* name : names)
    for (std::size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return i;
  return std::nullopt;
}

}  // namespace

Result<std::vector<core::DistanceSample>> read_station_table(
    const std::filesystem::path& file, std::initializer_list<const char*> time_columns,
    std::initializer_list<const char*> distance_columns) {
  std::ifstream in(file);
  if (!in) return tl::unexpected(file_error(file, "station table", "cannot open the file", errno));
  std::optional<std::size_t> t_col, d_col;
  std::vector<core::DistanceSample> rows;
  std::string line;
  std::size_t line_no = 0;
  auto fail = [&](const std::string& field, const std::string& what) {
    return tl::unexpected(IoError{file, 0, std::nullopt, "station table: " + field, what, line_no});
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split_csv_line(line);
    if (!t_col) {
      t_col = find_column(cells, time_columns);
      d_col = find_column(cells, distance_columns);
      if (!t_col || !d_col)
        return fail("header",
                    "needs a time column (t_s or time_s) and a distance column (distance_m or y_m)");
      continue;
    }
    if (*t_col >= cells.size() || *d_col >= cells.size()) return fail("row", "has too few cells");
    const auto t = parse_csv_number(cells[*t_col]);
    const auto d = parse_csv_number(cells[*d_col]);
    if (!t) return fail("time", "'" + cells[*t_col] + "' is not a finite number");
    if (!d) return fail("distance", "'" + cells[*d_col] + "' is not a finite number");
    if (!rows.empty() && *t <= rows.back().t_s) {
      // The simulator's truth repeats a time when two pings share a millisecond: keep the first.
      if (*t == rows.back().t_s) continue;
      return fail("time", "goes back (" + cells[*t_col] + " after " + std::to_string(rows.back().t_s) + ")");
    }
    rows.push_back({*t, *d});
  }
  if (!t_col) return fail("header", "the table is empty");
  if (rows.empty()) return fail("rows", "the table has a header but no rows");
  return rows;
}

}  // namespace pipescan::io
