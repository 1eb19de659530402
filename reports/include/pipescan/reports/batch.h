#pragma once
// A batch of inspections: finding them among the inputs, splitting them across machines, deciding
// what is up to date, and the index over the results.
// - An input is a Ping360 log (by content), a session folder (session.toml, or a folder with one
//   Ping360 log; its subfolders are searched too) or a directory searched for those. Each inspection gets an id
//   (its path relative to the input it came from, '/' -> '_'), unique in the batch.
// - Every entry met is accounted: what cannot be read, a link loop, a recording outside any session.
// - --shard i/n keeps the inspections whose position in the id-sorted list is i mod n: with no
//   coordination, n machines given the same inputs cover each inspection exactly once.
// - An inspection is up to date when its output folder's stamp matches (batch_runner.h).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/session/session_folder.h"

namespace pipescan::reports {

struct BatchInput {
  std::string id;              // output folder name, unique in the batch
  std::filesystem::path path;  // a log file or a session folder
  bool session = false;
  std::vector<std::filesystem::path> files;  // what the inspection reads (for the stamp)
  std::string problem;                       // why it cannot be inspected; empty when it can
  bool skipped = false;                      // with a problem: nothing to inspect, nothing failed
};

// Finds the inspections (batch_discovery.cpp). An explicit input that is not a Ping360 log or a
// folder, an unreadable folder or log, and a session whose session.toml cannot be read are failed
// rows; a link loop, a repeat and a recording that belongs to no session are skipped rows.
std::vector<BatchInput> discover_inputs(const std::vector<std::filesystem::path>& inputs);

// The session of one input: a bare log's folder holds it alone; a session folder's session.toml.
io::Result<io::Session> session_of(const BatchInput& input);

struct Shard {
  int index = 0;  // 0-based
  int count = 1;
};
// "2/8" (1-based index, as Slurm array and GNU parallel give it) -> {1, 8}; nullopt if malformed.
std::optional<Shard> parse_shard(const std::string& text);
std::vector<BatchInput> select_shard(std::vector<BatchInput> inputs, const Shard& shard);

// The stamp's text is batch_runner.h's inspection_stamp().
bool up_to_date(const std::filesystem::path& out_dir, const std::string& stamp);
io::Result<void> write_stamp(const std::filesystem::path& out_dir, const std::string& stamp);
// Before a redo: a folder without a stamp is never taken as up to date.
io::Result<void> remove_stamp(const std::filesystem::path& out_dir);
inline constexpr const char* kStampFile = ".pipescan-stamp";

// One line of the index: an inspection's outcome and its worst finding.
struct IndexEntry {
  std::string id;
  std::string input;
  std::string status;  // "ok", "failed", "skipped (up to date)", "skipped" (nothing to inspect)
  std::string reason;  // why it failed
  std::optional<double> length_m;
  std::string worst_defect;  // e.g. "DFBI severity 4 at 12.3 m (9 o'clock)", or "none"
  std::string report;        // path of report.pdf relative to the batch folder
};
io::Result<void> write_index(const std::filesystem::path& out_dir, const std::vector<IndexEntry>& entries);
// The entries of a batch folder's index.csv, as write_index wrote them.
io::Result<std::vector<IndexEntry>> read_index(const std::filesystem::path& dir);
// Before a rerun's index: the entries of the folder's earlier index.csv whose report is still there
// and whose id this run did not redo, appended to entries (a partial rerun keeps the others).
// Returns how many were kept.
std::size_t keep_earlier_entries(const std::filesystem::path& out_dir, std::vector<IndexEntry>& entries);
// One index over several batch folders (the shards of one batch, each with its index.csv) written
// into out_dir, each report link made relative to it; an id met twice keeps its last folder's entry.
// Returns the number of entries.
io::Result<std::size_t> merge_indexes(const std::filesystem::path& out_dir,
                                      const std::vector<std::filesystem::path>& dirs);

}  // namespace pipescan::reports
