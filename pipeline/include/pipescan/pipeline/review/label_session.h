#pragma once
// Ground-truth labeling of one log's profiles: the order they are walked in, the labels made (a wall
// range, no wall, or unsure: kept apart), back, undo and redo, and the labels file that
// `pipescan evaluate` reads, rewritten atomically after every change (a crash loses at most the label
// being made). Opening an existing file resumes it. Times come from the caller (no clock read).
#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "pipescan/io/io_error.h"
#include "pipescan/io/labels/range_labels.h"

namespace pipescan::pipeline {

enum class LabelOrder { Sequential, EveryNth, Stratified, Uncertainty };
std::optional<LabelOrder> parse_label_order(std::string_view name);  // "sequential", "every_nth", ...
std::string_view to_string(LabelOrder order);

struct LabelSessionOptions {
  LabelOrder order = LabelOrder::Sequential;
  std::size_t every_nth = 10;    // every_nth: profiles 0, N, 2N, ... (>= 1)
  std::size_t angle_strata = 8;  // stratified: cells of head angle x time, visited in turn (>= 1)
  std::size_t time_strata = 8;
  std::size_t limit = 0;  // profiles to walk; 0 = all that the order gives
  std::string labeler = "anonymous";
};
std::vector<std::string> validate(const LabelSessionOptions& options);

// A profile to label, with the detector's suggestion.
struct LabelCandidate {
  std::size_t ping_index = 0;  // in the log's usable Ping360 profiles
  double t_s = 0.0;            // the log's elapsed time
  double angle_grad = 0.0;
  std::optional<double> suggestion_m;
  double confidence = 0.0;  // the detection's, 0 without one
};

// The profiles of `candidates` in the order's sequence (indices into candidates).
std::vector<std::size_t> label_order(const std::vector<LabelCandidate>& candidates,
                                     const LabelSessionOptions& o);

class LabelSession {
 public:
  // The unsure profiles' file beside the labels file.
  static std::filesystem::path unsure_file(const std::filesystem::path& labels_file);
  // Reads labels_file (and its unsure file) when present and resumes at the first unlabelled profile.
  // Fails on an unreadable file or invalid options; labels of another log are kept as they are, and so
  // are rows of this log's name whose ping's time or head angle is not this log's (another log of the
  // same name: not_this_log() counts them).
  static io::Result<LabelSession> open(const std::filesystem::path& labels_file, std::string log_name,
                                       std::vector<LabelCandidate> candidates,
                                       const LabelSessionOptions& options);

  const LabelCandidate* current() const;  // nullptr once every profile of the order is done
  std::size_t position() const { return position_; }
  std::size_t total() const { return order_.size(); }
  std::size_t done() const;  // labelled or unsure, among the order's profiles
  std::optional<io::RangeLabel> label_of(std::size_t ping_index) const;
  bool is_unsure(std::size_t ping_index) const { return unsure_.count(ping_index) > 0; }
  std::size_t not_this_log() const { return not_this_log_; }

  // Each writes the files and moves on to the next profile not yet done; at_s dates it for the rate.
  io::Result<void> set_range(double range_m, double at_s);
  io::Result<void> set_no_wall(double at_s);
  io::Result<void> accept_suggestion(double at_s);  // no suggestion: no wall
  io::Result<void> set_unsure(double at_s);
  void back();  // to the previous profile of the order (its label can be changed)
  io::Result<void> undo();
  io::Result<void> redo();
  bool can_undo() const { return !undo_.empty(); }
  bool can_redo() const { return !redo_.empty(); }

  double rate_per_minute() const;       // over the labels made in this session
  std::optional<double> eta_s() const;  // at that rate
  const std::filesystem::path& file() const { return file_; }

 private:
  enum class Mark { None, Range, NoWall, Unsure };
  struct State {
    Mark mark = Mark::None;
    double range_m = 0.0;
  };
  struct Change {
    std::size_t position = 0;  // in the order
    std::size_t ping_index = 0;
    State before, after;
  };
  LabelSession() = default;
  State state_of(std::size_t ping_index) const;
  void apply(std::size_t ping_index, const State& s);
  io::Result<void> change(const State& after, double at_s);
  bool matches_a_ping(const io::RangeLabel& row) const;
  io::Result<void> save() const;
  // The file row of a mark on ping_index (no range: no wall, or unsure in the unsure file).
  io::RangeLabel row_of(std::size_t ping_index, std::optional<double> range_m) const;
  bool in_order(std::size_t ping_index) const;
  void advance();
  std::filesystem::path file_;
  std::string log_;
  LabelSessionOptions options_;
  std::vector<LabelCandidate> candidates_;
  std::vector<std::size_t> order_;
  std::unordered_map<std::size_t, std::size_t> candidate_of_;  // ping index -> index in candidates_
  std::vector<char> ordered_;                                  // by candidate: in order_
  std::size_t position_ = 0;
  std::map<std::size_t, io::RangeLabel> labels_;          // this log's, by ping index
  std::vector<io::RangeLabel> foreign_, foreign_unsure_;  // other logs' rows of the two files, kept
  std::set<std::size_t> unsure_;
  std::size_t not_this_log_ = 0;
  std::vector<Change> undo_, redo_;
  std::vector<double> made_at_s_;
};

}  // namespace pipescan::pipeline
