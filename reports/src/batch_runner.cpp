#include "pipescan/reports/batch_runner.h"

#include <algorithm>
#include <atomic>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "pipescan/io/output/folder_lock.h"
#include "pipescan/io/session/session_folder.h"
#include "pipescan/pipeline/options_json.h"
#include "pipescan/pipeline/output_folder.h"
#include "pipescan/reports/inspection_analysis.h"
#include "pipescan/reports/inspection_report.h"

namespace pipescan::reports {
namespace {

// Every file an inspection reads, beyond the batch input's own.
std::vector<std::filesystem::path> option_files(const pipeline::InspectionOptions& o) {
  std::vector<std::filesystem::path> files(o.timeline.logs.begin(), o.timeline.logs.end());
  if (o.timeline.ping1d) files.push_back(*o.timeline.ping1d);
  if (o.timeline.telemetry) files.push_back(*o.timeline.telemetry);
  if (!o.station.table.empty()) files.push_back(o.station.table);
  if (o.config) files.push_back(o.config->file());
  return files;
}

// The summary columns of an up-to-date inspection, from the summary.json kept beside its stamp.
void read_kept_summary(const std::filesystem::path& out, IndexEntry& e) {
  std::ifstream in(out / "summary.json");
  const auto j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) return;
  if (j.contains("length_m") && j["length_m"].is_number()) e.length_m = j["length_m"].get<double>();
  if (j.contains("worst_defect") && j["worst_defect"].is_string())
    e.worst_defect = j["worst_defect"].get<std::string>();
}

void check(const io::Result<void>& ok) {
  if (!ok) throw std::runtime_error(io::to_string(ok.error()));
}

IndexEntry run_one(const BatchInput& input, const BatchRunOptions& options) {
  IndexEntry e;
  e.id = input.id;
  e.input = input.path.string();
  const auto out = options.out / input.id;
  if (input.skipped) {
    e.status = "skipped";
    e.reason = input.problem;
    return e;
  }
  try {
    if (!input.problem.empty()) throw std::runtime_error(input.problem);
    const auto read = session_of(input);
    if (!read) throw std::runtime_error(io::to_string(read.error()));
    const io::Session& session = *read;
    pipeline::InspectionOptions o = options.inspection;
    pipeline::apply_session(session, o);
    check(pipeline::check_output_folder(out, session, o));
    auto lock = io::FolderLock::acquire(out);
    check(lock ? io::Result<void>{} : tl::unexpected(lock.error()));
    const std::string stamp = inspection_stamp(input, o, options.version);
    if (!options.force && up_to_date(out, stamp)) {
      e.status = "skipped (up to date)";
      e.report = input.id + "/report.pdf";
      read_kept_summary(out, e);
      return e;
    }
    check(remove_stamp(out));  // from here until the new stamp, the folder is never up to date
    auto result = analyse_inspection(session, o);
    if (!result) throw std::runtime_error(io::to_string(result.error()));
    result->id = input.id;
    ReportOptions ro;
    ro.rules = o.defects;
    ro.ping360_zero_clock_hour = o.tracker.mounting.ping360.zero_clock_hour;
    ro.ping360_clockwise = !o.tracker.mounting.ping360.counter_clockwise;
    check(write_report(out, *result, ro));
    e.length_m = result->length_m();
    e.worst_defect = worst_defect_text(*result);
    e.report = input.id + "/report.pdf";
    // A report that measured nothing has failed (and is redone next time: no stamp).
    if (const std::string nothing = result->measured_nothing(); !nothing.empty()) {
      e.status = "failed";
      e.reason = nothing;
      e.worst_defect.clear();  // not "none": nothing was measured, so nothing is known to be clean
      return e;
    }
    check(write_stamp(out, stamp));
    e.status = "ok";
  } catch (const std::exception& ex) {
    e.status = "failed";
    e.reason = ex.what();
  }
  return e;
}

}  // namespace

std::string inspection_stamp(const BatchInput& input, const pipeline::InspectionOptions& options,
                             const std::string& version) {
  std::vector<std::filesystem::path> files = input.files;
  for (auto& f : option_files(options)) files.push_back(std::move(f));
  std::sort(files.begin(), files.end());
  files.erase(std::unique(files.begin(), files.end()), files.end());
  std::ostringstream s;
  s << "pipescan " << version << "\n";
  for (const auto& f : files) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(f, ec);
    const auto mtime = std::filesystem::last_write_time(f, ec).time_since_epoch().count();
    s << f.string() << " " << size << " " << mtime << "\n";
  }
  s << "options " << pipeline::options_json(options).dump() << "\n";
  return s.str();
}

std::vector<IndexEntry> run_batch(const std::vector<BatchInput>& inputs, const BatchRunOptions& options,
                                  const std::function<void(const IndexEntry&)>& done) {
  std::vector<IndexEntry> entries(inputs.size());
  std::atomic<std::size_t> next{0};
  std::mutex done_mutex;
  auto worker = [&]() {
    for (std::size_t k = next++; k < inputs.size(); k = next++) {
      entries[k] = run_one(inputs[k], options);
      if (done) {
        std::lock_guard lock(done_mutex);
        done(entries[k]);
      }
    }
  };
  std::vector<std::thread> threads;
  const int n = std::min<int>(std::max(options.jobs, 1), static_cast<int>(inputs.size()));
  for (int t = 1; t < n; ++t) threads.emplace_back(worker);
  worker();
  for (auto& t : threads) t.join();
  return entries;
}

}  // namespace pipescan::reports
