// discover_inputs (batch.h): the walk over the inputs, every entry accounted.
#include <algorithm>
#include <set>

#include "pipescan/io/session/session_folder.h"
#include "pipescan/reports/batch.h"

namespace pipescan::reports {
namespace {

namespace fs = std::filesystem;

constexpr int kMaxDepth = 64;  // folders below an input; deeper is a generated tree, not a survey

std::string id_of(const fs::path& relative) {
  std::string id = relative.generic_string();
  std::replace(id.begin(), id.end(), '/', '_');
  if (id.empty() || id == ".") id = "inspection";
  return id;
}

// The name a folder is known by: its canonical last component ("dive/" and "dive/." say "dive").
std::string name_of(const fs::path& path) {
  std::error_code ec;
  const auto canonical = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return id_of(canonical.filename());
}

std::string kind_text(io::RecordingKind kind) {
  switch (kind) {
    case io::RecordingKind::Ping1dLog:
      return "a Ping1D log";
    case io::RecordingKind::Tlog:
      return "a MAVLink .tlog";
    case io::RecordingKind::PingViewerLogOtherSensor:
      return "a Ping Viewer log of another sensor";
    default:
      return "not a Ping Viewer log or .tlog";
  }
}

BatchInput row(const std::string& id, const fs::path& path, const std::string& what, bool skipped) {
  BatchInput input{id, path, false, {}, io::to_string(io::file_error(path, "input", what))};
  input.skipped = skipped;
  return input;
}

// A session folder that cannot be read is still an input: the index lists it as failed.
BatchInput session_input(const fs::path& folder, const std::string& id) {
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
  std::error_code ec;
  if (fs::exists(toml, ec)) input.files.push_back(toml);
  return input;
}

// What one folder holds, each entry followed through links.
struct Listing {
  std::vector<fs::path> folders, ping360_logs;
  std::vector<std::pair<fs::path, std::string>> others;      // recordings that are no Ping360 log
  std::vector<std::pair<fs::path, std::string>> unreadable;  // .bin/.tlog files that cannot be read
};

class Walk {
 public:
  explicit Walk(std::vector<BatchInput>& found) : found_(found) {}
  void input(const fs::path& path);

 private:
  bool search(const fs::path& folder, const fs::path& root, int depth);
  bool first_visit(const fs::path& path, const std::string& id);
  std::string id_in(const fs::path& path, const fs::path& root, bool strip_extension) const;
  std::optional<Listing> list(const fs::path& folder, const fs::path& root);
  void add_log(const fs::path& file, const std::string& id);
  std::vector<BatchInput>& found_;
  std::set<fs::path> visited_;  // canonical paths: a link loop or a second name is met once
};

std::string Walk::id_in(const fs::path& path, const fs::path& root, bool strip_extension) const {
  fs::path relative = path.lexically_relative(root);
  if (relative.empty() || relative == ".") return name_of(root);
  if (strip_extension) relative.replace_extension();
  return id_of(relative);
}

bool Walk::first_visit(const fs::path& path, const std::string& id) {
  std::error_code ec;
  const auto canonical = fs::canonical(path, ec);
  if (ec) return true;  // the caller reports what cannot be read
  if (visited_.insert(canonical).second) return true;
  found_.push_back(
      row(id, path, "already searched as " + canonical.string() + " (a link or a repeat)", true));
  return false;
}

void Walk::add_log(const fs::path& file, const std::string& id) {
  if (const std::string why = io::unreadable_reason(file); !why.empty()) {
    found_.push_back(row(id, file, "cannot read: " + why, false));
    return;
  }
  const auto kind = io::recording_kind(file);
  if (kind != io::RecordingKind::Ping360Log) {
    found_.push_back(row(id, file, "not a Ping360 log (" + kind_text(kind) + ")", false));
    return;
  }
  found_.push_back({id, file, false, {file}, {}});
}

void Walk::input(const fs::path& path) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  const std::string id = name_of(path.has_filename() ? fs::path(path).replace_extension() : path);
  if (ec && ec != std::errc::no_such_file_or_directory) {  // a folder on the way without rights
    found_.push_back(row(id, path, "cannot read: " + ec.message(), false));
    return;
  }
  if (ec || !fs::exists(status)) {
    const bool link = fs::is_symlink(fs::symlink_status(path, ec));
    found_.push_back(row(id, path, link ? "a link that leads nowhere" : "no such file or folder", false));
    return;
  }
  if (!first_visit(path, id)) return;
  if (fs::is_regular_file(status)) return add_log(path, id);
  if (!fs::is_directory(status)) {
    const bool fifo = status.type() == fs::file_type::fifo;
    return found_.push_back(
        row(id, path,
            io::file_type_text(status.type()) + (fifo ? " (report reads files; inspect reads pipes)" : ""),
            false));
  }
  search(path, path, 0);
}

std::optional<Listing> Walk::list(const fs::path& folder, const fs::path& root) {
  Listing listing;
  std::error_code ec;
  fs::directory_iterator it(folder, ec), end;
  for (; !ec && it != end; it.increment(ec)) {
    const fs::path& path = it->path();
    std::error_code link;
    const auto status = fs::status(path, link);
    if (link) {
      found_.push_back(row(id_in(path, root, false), path, "cannot follow: " + link.message(), true));
    } else if (fs::is_directory(status)) {
      listing.folders.push_back(path);
    } else if (fs::is_regular_file(status)) {
      const auto kind = io::recording_kind(path);
      const auto ext = path.extension();
      if (kind == io::RecordingKind::Ping360Log)
        listing.ping360_logs.push_back(path);
      else if (kind != io::RecordingKind::Unknown)
        listing.others.emplace_back(path, kind_text(kind));
      else if (const std::string why = io::unreadable_reason(path);
               !why.empty() && (ext == ".bin" || ext == ".tlog"))
        listing.unreadable.emplace_back(path, "cannot read: " + why);
      else if (ext == ".bin" || ext == ".tlog")
        listing.others.emplace_back(path, kind_text(kind));
    }
  }
  if (ec) {
    found_.push_back(
        row(id_in(folder, root, false), folder, "cannot read the folder: " + ec.message(), false));
    return std::nullopt;
  }
  for (auto* v : {&listing.folders, &listing.ping360_logs}) std::sort(v->begin(), v->end());
  std::sort(listing.others.begin(), listing.others.end());
  std::sort(listing.unreadable.begin(), listing.unreadable.end());
  return listing;
}

// A folder with session.toml is a session. A folder with one Ping360 log is a session too (its
// Ping1D log and tlog with it), and its subfolders are searched as well. A folder with several is
// no session: each Ping360 log is an inspection of its own, its other recordings are skipped rows.
bool Walk::search(const fs::path& folder, const fs::path& root, int depth) {
  const std::string id = id_in(folder, root, false);
  std::error_code ec;  // an unreadable folder is found out by its listing below
  if (fs::exists(folder / io::kSessionFileName, ec)) {
    found_.push_back(session_input(folder, id));
    return true;
  }
  if (depth > kMaxDepth) {
    found_.push_back(
        row(id, folder, "deeper than " + std::to_string(kMaxDepth) + " folders: not searched", true));
    return false;
  }
  const auto listing = list(folder, root);
  if (!listing) return false;
  for (const auto& [file, why] : listing->unreadable)
    found_.push_back(row(id_in(file, root, true), file, why, false));
  const bool session = listing->ping360_logs.size() == 1;
  if (session) found_.push_back(session_input(folder, id));
  bool below = false;
  for (const auto& sub : listing->folders)
    if (first_visit(sub, id_in(sub, root, false))) below |= search(sub, root, depth + 1);
  if (session) return true;
  for (const auto& log : listing->ping360_logs)
    found_.push_back({id_in(log, root, true), log, false, {log}, {}});
  for (const auto& [file, what] : listing->others)
    found_.push_back(row(id_in(file, root, true), file, what + " outside a session folder", true));
  return below || !listing->ping360_logs.empty();
}

}  // namespace

std::vector<BatchInput> discover_inputs(const std::vector<fs::path>& inputs) {
  std::vector<BatchInput> found;
  Walk walk(found);
  for (const auto& input : inputs) walk.input(input);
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

}  // namespace pipescan::reports
