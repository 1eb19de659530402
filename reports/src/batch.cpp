#include "pipescan/reports/batch.h"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <fstream>
#include <set>
#include <sstream>

#include "pipescan/io/labels/csv_line.h"
#include "pipescan/io/output/output_file.h"
#include "pipescan/io/session/session_folder.h"

namespace pipescan::reports {
namespace {

std::string id_of(const std::filesystem::path& relative) {
  std::string id = relative.generic_string();
  std::replace(id.begin(), id.end(), '/', '_');
  if (id.empty() || id == ".") id = "inspection";
  return id;
}

bool holds_ping360(const std::filesystem::path& folder) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(folder, ec)) {
    if (entry.is_regular_file() && io::recording_kind(entry.path()) == io::RecordingKind::Ping360Log)
      return true;
  }
  return false;
}

// A session folder that cannot be read is still an input: the index lists it as failed.
BatchInput session_input(const std::filesystem::path& folder, const std::string& id) {
  auto session = io::read_session(folder);
  BatchInput input{id, folder, true, {}, {}};
  if (!session) {
    input.problem = io::to_string(session.error());
    return input;
  }
  for (const auto& f : {session->ping360, session->ping1d, session->telemetry}) {
    if (f) input.files.push_back(*f);
  }
  const auto toml = folder / io::kSessionFileName;
  if (std::filesystem::exists(toml)) input.files.push_back(toml);
  return input;
}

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

std::vector<BatchInput> discover_inputs(const std::vector<std::filesystem::path>& inputs) {
  std::vector<BatchInput> found;
  for (const auto& input : inputs) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(input, ec)) {
      BatchInput log{id_of(input.stem()), input, false, {input}, {}};
      if (io::recording_kind(input) != io::RecordingKind::Ping360Log)
        log.problem = io::to_string(io::file_error(input, "input", "not a Ping360 log"));
      found.push_back(std::move(log));
      continue;
    }
    if (!std::filesystem::is_directory(input, ec)) {
      found.push_back({id_of(input.stem()),
                       input,
                       false,
                       {},
                       io::to_string(io::file_error(input, "input", "no such file or folder"))});
      continue;
    }
    if (std::filesystem::exists(input / io::kSessionFileName) || holds_ping360(input)) {
      found.push_back(session_input(input, id_of(std::filesystem::absolute(input).filename())));
      continue;
    }
    // Search: every folder below that is a session, in sorted order.
    std::vector<std::filesystem::path> folders;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(input, ec)) {
      if (entry.is_directory()) folders.push_back(entry.path());
    }
    std::sort(folders.begin(), folders.end());
    for (const auto& folder : folders) {
      if (!std::filesystem::exists(folder / io::kSessionFileName) && !holds_ping360(folder)) continue;
      found.push_back(session_input(folder, id_of(folder.lexically_relative(input))));
    }
  }
  // Unique ids: a repeated id gets -2, -3, ...
  std::set<std::string> seen;
  for (auto& f : found) {
    std::string id = f.id;
    for (int k = 2; seen.count(id); ++k) id = f.id + "-" + std::to_string(k);
    f.id = id;
    seen.insert(id);
  }
  return found;
}

std::optional<Shard> parse_shard(const std::string& text) {
  const auto slash = text.find('/');
  if (slash == std::string::npos) return std::nullopt;
  try {
    std::size_t used = 0;
    const int i = std::stoi(text.substr(0, slash), &used);
    if (used != slash) return std::nullopt;
    const std::string rest = text.substr(slash + 1);
    const int n = std::stoi(rest, &used);
    if (used != rest.size() || n < 1 || i < 1 || i > n) return std::nullopt;
    return Shard{i - 1, n};
  } catch (const std::exception&) {
    return std::nullopt;
  }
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

void write_index_csv(std::ostream& csv, const std::vector<IndexEntry>& entries) {
  csv << "id,input,status,reason,length_m,worst_defect,report\n";
  // One line an entry (read_index reads lines): a line break in a reason becomes a space.
  auto cell = [](std::string text) {
    std::replace_if(
        text.begin(), text.end(), [](char c) { return c == '\n' || c == '\r'; }, ' ');
    return io::csv_cell(text);
  };
  for (const auto& e : entries) {
    csv << cell(e.id) << ',' << cell(e.input) << ',' << cell(e.status) << ',' << cell(e.reason) << ',';
    if (e.length_m) csv << *e.length_m;
    csv << ',' << cell(e.worst_defect) << ',' << cell(e.report) << '\n';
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
    if (!e.report.empty()) page << "<a href=\"" << html(e.report) << "\">report.pdf</a>";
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
    IndexEntry e{cells[0], cells[1], cells[2], cells[3], io::parse_csv_number(cells[4]), cells[5], cells[6]};
    entries.push_back(std::move(e));
  }
  return entries;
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
