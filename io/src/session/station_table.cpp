#include "pipescan/io/session/station_table.h"

#include <cerrno>
#include <cmath>
#include <fstream>
#include <optional>
#include <string>
#include <string_view>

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

std::string names_of(std::initializer_list<const char*> names) {
  std::string text;
  for (const char* n : names) text += (text.empty() ? "" : " or ") + std::string(n);
  return text;
}

// A UTF-8 byte order mark (spreadsheets write one) before the header.
void drop_bom(std::string& line) {
  constexpr std::string_view kBom = "\xEF\xBB\xBF";
  if (line.rfind(kBom, 0) == 0) line.erase(0, kBom.size());
}

// A pipe is at most this long, a log this far from the Unix epoch (year 2286).
constexpr double kMaxDistance_m = 1e6, kMaxTime_s = 1e10;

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
    if (line_no == 1) drop_bom(line);
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split_csv_line(line);
    if (!t_col) {
      t_col = find_column(cells, time_columns);
      d_col = find_column(cells, distance_columns);
      if (!t_col || !d_col)
        return fail("header", "needs a time column (" + names_of(time_columns) + ") and a distance column (" +
                                  names_of(distance_columns) + ")");
      continue;
    }
    if (*t_col >= cells.size() || *d_col >= cells.size()) return fail("row", "has too few cells");
    const auto t = parse_csv_number(cells[*t_col]);
    const auto d = parse_csv_number(cells[*d_col]);
    if (!t) return fail("time", "'" + cells[*t_col] + "' is not a finite number");
    if (!d) return fail("distance", "'" + cells[*d_col] + "' is not a finite number");
    if (std::abs(*t) > kMaxTime_s)
      return fail("time", "'" + cells[*t_col] + "' is not a time (|t| <= 1e10 s)");
    if (std::abs(*d) > kMaxDistance_m)
      return fail("distance", "'" + cells[*d_col] + "' is not a station (|d| <= 1e6 m)");
    if (!rows.empty() && *t <= rows.back().t_s) {
      // The simulator's truth repeats a time when two pings share a millisecond: keep the first.
      if (*t == rows.back().t_s) continue;
      return fail("time", "goes back (" + cells[*t_col] + " after " + std::to_string(rows.back().t_s) + ")");
    }
    rows.push_back({*t, *d});
  }
  if (!t_col) return fail("header", "the table is empty");
  if (rows.empty()) return fail("rows", "the table has a header but no rows");
  if (rows.size() < 2) return fail("rows", "needs two rows at least: one row spans no distance");
  return rows;
}

}  // namespace pipescan::io
