#include "pipescan/io/labels/range_labels.h"

#include <cerrno>
#include <charconv>
#include <fstream>
#include <map>
#include <sstream>

#include "pipescan/io/labels/csv_line.h"
#include "pipescan/io/output/output_file.h"
#include "pipescan/io/ping_protocol/ping360_units.h"

namespace pipescan::io {
namespace {

template <class T>
bool parse_number(const std::string& text, T& value) {
  const char* end = text.data() + text.size();
  auto [ptr, ec] = std::from_chars(text.data(), end, value);
  return ec == std::errc() && ptr == end;
}

}  // namespace

Result<std::vector<RangeLabel>> read_range_labels(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return tl::unexpected(file_error(file, "labels", "cannot open the file", errno));
  const char* required[] = {"log", "ping_index", "time_s", "angle_grad", "range_m", "labeler"};
  std::map<std::string, std::size_t> column;
  std::vector<RangeLabel> labels;
  std::string line;
  std::size_t line_no = 0;
  auto fail = [&](const std::string& field, const std::string& what) {
    return tl::unexpected(IoError{file, 0, std::nullopt, "labels: " + field, what, line_no});
  };
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();  // CRLF
    if (line.empty() || line[0] == '#') continue;
    const auto cells = split_csv_line(line);
    if (column.empty()) {
      for (std::size_t i = 0; i < cells.size(); ++i) column[cells[i]] = i;
      for (const char* name : required) {
        if (!column.count(name)) return fail(name, "the header row has no such column");
      }
      continue;
    }
    auto cell = [&](const char* name) -> const std::string& {
      static const std::string empty;
      const std::size_t i = column[name];
      return i < cells.size() ? cells[i] : empty;
    };
    RangeLabel label;
    label.log = cell("log");
    label.labeler = cell("labeler");
    if (!parse_number(cell("ping_index"), label.ping_index))
      return fail("ping_index", "\"" + cell("ping_index") + "\" is not a count");
    const auto time_s = parse_csv_number(cell("time_s"));
    if (!time_s || *time_s < 0.0)
      return fail("time_s", "\"" + cell("time_s") + "\" is not a time (finite, >= 0)");
    label.time_s = *time_s;
    const auto angle = parse_csv_number(cell("angle_grad"));
    if (!angle || *angle < 0.0 || *angle >= ping::kPing360GradPerTurn)
      return fail("angle_grad", "\"" + cell("angle_grad") + "\" is not a head angle (0 <= a < 400)");
    label.angle_grad = *angle;
    if (!cell("range_m").empty()) {
      const auto r = parse_csv_number(cell("range_m"));
      if (!r || *r < 0.0 || *r > kMaxLabelRange_m)
        return fail("range_m", "\"" + cell("range_m") + "\" is not a range (0 to 100 m)");
      label.range_m = *r;
    }
    labels.push_back(std::move(label));
  }
  if (column.empty()) return fail("header", "no header row");
  return labels;
}

Result<void> write_range_labels(const std::filesystem::path& file, const std::vector<RangeLabel>& labels) {
  return write_file_with(file, [&](std::ostream& out) {
    out << "log,ping_index,time_s,angle_grad,range_m,labeler\n";
    out.precision(9);
    for (const RangeLabel& l : labels) {
      out << csv_cell(l.log) << ',' << l.ping_index << ',' << l.time_s << ',' << l.angle_grad << ',';
      if (l.range_m) out << *l.range_m;
      out << ',' << csv_cell(l.labeler) << '\n';
    }
  });
}

}  // namespace pipescan::io
