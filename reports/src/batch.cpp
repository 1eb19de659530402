#include "pipescan/reports/batch.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <chrono>
#include <fstream>
#include <set>
#include <sstream>

#include "pipescan/io/labels/csv_line.h"
#include "pipescan/io/output/output_file.h"
#include "pipescan/io/session/session_folder.h"

namespace pipescan::reports {
namespace {

std::string html(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '&':
        out += "&amp;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out.push_back(c);
    }
  }
  return out;
}

}  // namespace

std::optional<Shard> parse_shard(const std::string& text) {
  // Digits only: no blanks, signs or exponents ("2/8", never " 2/8" or "+2/8").
  auto whole = [](std::string_view digits, int& value) {
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    return ec == std::errc() && end == digits.data() + digits.size() && !digits.empty() &&
           digits.front() != '-';
  };
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  int i = 0, n = 0;
  const std::string_view view(text);
  if (!whole(view.substr(0, slash), i) || !whole(view.substr(slash + 1), n)) return std::nullopt;
  if (n < 1 || i < 1 || i > n) return std::nullopt;
  return Shard{i - 1, n};
}

std::vector<BatchInput> select_shard(std::vector<BatchInput> inputs, const Shard& shard) {
  std::sort(inputs.begin(), inputs.end(), [](const auto& a, const auto& b) { return a.id < b.id; });
  std::vector<BatchInput> mine;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (static_cast<int>(k % static_cast<std::size_t>(shard.count)) == shard.index) mine.push_back(inputs[k]);
  }
  return mine;
}

bool up_to_date(const std::filesystem::path& out_dir, const std::string& stamp) {
  std::ifstream in(out_dir / kStampFile);
  if (!in) return false;
  std::stringstream text;
  text << in.rdbuf();
  return text.str() == stamp;
}

io::Result<void> write_stamp(const std::filesystem::path& out_dir, const std::string& stamp) {
  return io::write_file(out_dir / kStampFile, stamp);
}

io::Result<void> remove_stamp(const std::filesystem::path& out_dir) {
  const auto file = out_dir / kStampFile;
  std::error_code ec;
  std::filesystem::remove(file, ec);
  if (ec) return tl::unexpected(io::file_error(file, "stamp", "cannot remove", ec.value()));
  return {};
}

namespace {

// A spreadsheet takes a cell that starts with one of these for a formula ("=1+1", "@SUM(...)").
constexpr std::string_view kFormulaStarts = "=+-@\t";

// A link target as a URL path: every byte but the unreserved ones and '/' as %XX.
std::string url_path(const std::string& path) {
  static constexpr char kHex[] = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : path) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~' || c == '/') {
      out.push_back(static_cast<char>(c));
    } else {
      out += {'%', kHex[c >> 4], kHex[c & 15]};
    }
  }
  return out;
}

// The report column keeps a line break in a folder name as %0A (and '%' as %25): the link must
// still lead to the folder, and read_index reads one line an entry.
std::string link_cell(const std::string& link) {
  std::string out;
  for (char c : link) out += c == '%' ? "%25" : c == '\n' ? "%0A" : c == '\r' ? "%0D" : std::string(1, c);
  return out;
}
std::string link_of_cell(const std::string& cell) {
  std::string out;
  for (std::size_t k = 0; k < cell.size(); ++k) {
    const std::string_view code = std::string_view(cell).substr(k, 3);
    const char c = code == "%25" ? '%' : code == "%0A" ? '\n' : code == "%0D" ? '\r' : 0;
    if (c) k += 2;
    out.push_back(c ? c : cell[k]);
  }
  return out;
}

void write_index_csv(std::ostream& csv, const std::vector<IndexEntry>& entries) {
  csv << "id,input,status,reason,length_m,worst_defect,report\n";
  // One line an entry (read_index reads lines): a line break in a reason becomes a space. A text
  // that a spreadsheet would run as a formula gets a leading ' (OWASP's CSV injection rule).
  auto cell = [](std::string text) {
    std::replace_if(
        text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    if (!text.empty() && kFormulaStarts.find(text.front()) != std::string_view::npos) text.insert(0, "'");
    return io::csv_cell(text);
  };
  for (const auto& e : entries) {
    csv << cell(e.id) << ',' << cell(e.input) << ',' << cell(e.status) << ',' << cell(e.reason) << ',';
    if (e.length_m) csv << *e.length_m;
    csv << ',' << cell(e.worst_defect) << ',' << cell(link_cell(e.report)) << '\n';
  }
}

void write_index_html(std::ostream& page, const std::vector<IndexEntry>& entries) {
  page << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>pipescan batch</title>\n"
       << "<style>body{font-family:sans-serif}table{border-collapse:collapse}td,th{border:1px solid #aaa;"
       << "padding:4px 8px}th{background:#e6ecf5}.failed{color:#b00}</style></head><body>\n"
       << "<h1>pipescan batch: " << entries.size() << " inspections</h1>\n<table>\n"
       << "<tr><th>inspection</th><th>status</th><th>length (m)</th><th>worst "
          "defect</th><th>report</th></tr>\n";
  for (const auto& e : entries) {
    page << "<tr><td>" << html(e.id) << "</td><td" << (e.status == "failed" ? " class=\"failed\"" : "") << ">"
         << html(e.status) << (e.reason.empty() ? "" : ": " + html(e.reason)) << "</td><td>";
    if (e.length_m) page << *e.length_m;
    page << "</td><td>" << html(e.worst_defect) << "</td><td>";
    if (!e.report.empty()) page << "<a href=\"" << html(url_path(e.report)) << "\">report.pdf</a>";
    page << "</td></tr>\n";
  }
  page << "</table>\n</body></html>\n";
}

}  // namespace

io::Result<void> write_index(const std::filesystem::path& out_dir, const std::vector<IndexEntry>& entries) {
  auto csv =
      io::write_file_with(out_dir / "index.csv", [&](std::ostream& o) { write_index_csv(o, entries); });
  if (!csv) return csv;
  return io::write_file_with(out_dir / "index.html", [&](std::ostream& o) { write_index_html(o, entries); });
}

io::Result<std::vector<IndexEntry>> read_index(const std::filesystem::path& dir) {
  const auto file = dir / "index.csv";
  std::ifstream in(file);
  if (!in) return tl::unexpected(io::file_error(file, "index", "cannot open the file", errno));
  std::vector<IndexEntry> entries;
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    if (++line_no == 1) continue;  // the header
    if (line.empty()) continue;
    const auto cells = io::split_csv_line(line);
    if (cells.size() != 7)
      return tl::unexpected(io::IoError{file, 0, std::nullopt, "index",
                                        "expected 7 cells, got " + std::to_string(cells.size()), line_no});
    auto text = [](std::string cell) {  // write_index_csv's formula guard undone
      if (cell.size() > 1 && cell.front() == '\'' && kFormulaStarts.find(cell[1]) != std::string_view::npos)
        cell.erase(0, 1);
      return cell;
    };
    IndexEntry e{text(cells[0]),
                 text(cells[1]),
                 text(cells[2]),
                 text(cells[3]),
                 io::parse_csv_number(cells[4]),
                 text(cells[5]),
                 link_of_cell(text(cells[6]))};
    entries.push_back(std::move(e));
  }
  return entries;
}

std::size_t keep_earlier_entries(const std::filesystem::path& out_dir, std::vector<IndexEntry>& entries) {
  if (!std::filesystem::exists(out_dir / "index.csv")) return 0;
  auto earlier = read_index(out_dir);
  if (!earlier) return 0;  // an unreadable index is replaced, as before
  std::set<std::string> ids;
  for (const auto& e : entries) ids.insert(e.id);
  std::size_t kept = 0;
  for (auto& e : *earlier) {
    std::error_code ec;
    if (ids.count(e.id) || e.report.empty() || !std::filesystem::exists(out_dir / e.report, ec)) continue;
    entries.push_back(std::move(e));
    ++kept;
  }
  return kept;
}

io::Result<std::size_t> merge_indexes(const std::filesystem::path& out_dir,
                                      const std::vector<std::filesystem::path>& dirs) {
  std::vector<IndexEntry> merged;
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  const auto out_abs = std::filesystem::weakly_canonical(std::filesystem::absolute(out_dir), ec);
  for (const auto& dir : dirs) {
    auto entries = read_index(dir);
    if (!entries) return tl::unexpected(entries.error());
    const auto dir_abs = std::filesystem::weakly_canonical(std::filesystem::absolute(dir), ec);
    auto relative = dir_abs.lexically_relative(out_abs);
    if (relative.empty()) relative = dir_abs;  // no relative path between them: link absolutely
    for (auto& e : *entries) {
      if (!e.report.empty()) e.report = (relative / e.report).lexically_normal().generic_string();
      const auto same =
          std::find_if(merged.begin(), merged.end(), [&](const IndexEntry& m) { return m.id == e.id; });
      if (same != merged.end())
        *same = std::move(e);
      else
        merged.push_back(std::move(e));
    }
  }
  std::sort(merged.begin(), merged.end(),
            [](const IndexEntry& a, const IndexEntry& b) { return a.id < b.id; });
  if (auto ok = write_index(out_dir, merged); !ok) return tl::unexpected(ok.error());
  return merged.size();
}

io::Result<io::Session> session_of(const BatchInput& input) {
  if (input.session) return io::read_session(input.path);
  io::Session session;
  session.folder = input.path.parent_path();
  session.ping360 = input.path;
  return session;
}

}  // namespace pipescan::reports
