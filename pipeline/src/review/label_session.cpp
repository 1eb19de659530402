#include "pipescan/pipeline/review/label_session.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "pipescan/io/ping_protocol/ping360_units.h"

namespace pipescan::pipeline {
namespace {

constexpr std::array<std::pair<LabelOrder, std::string_view>, 4> kOrderNames{{
    {LabelOrder::Sequential, "sequential"},
    {LabelOrder::EveryNth, "every_nth"},
    {LabelOrder::Stratified, "stratified"},
    {LabelOrder::Uncertainty, "uncertainty"},
}};
constexpr double kSecondsPerMinute = 60.0;
// A label row is this log's ping when its time and head angle agree to within these (the rows keep 9
// significant digits; a ping is ~70 ms and a head step at least 1 grad from the next).
constexpr double kSamePingTime_s = 0.01, kSamePingAngle_grad = 0.5;
// The rate is taken over the last labels made, so a pause long ago does not weigh on the ETA.
constexpr std::size_t kRateWindowLabels = 30;

// i-th term of the base-2 van der Corput sequence in [0, 1): spreads picks evenly over a cell.
double van_der_corput(std::size_t i) {
  double value = 0.0, scale = 0.5;
  for (; i > 0; i >>= 1, scale *= 0.5) value += static_cast<double>(i & 1U) * scale;
  return value;
}

// Cells of angle x time, each visited in turn; within a cell, picks spread by van der Corput.
std::vector<std::size_t> stratified_order(const std::vector<LabelCandidate>& c,
                                          const LabelSessionOptions& o) {
  if (c.empty()) return {};
  const auto [lo, hi] =
      std::minmax_element(c.begin(), c.end(), [](const auto& a, const auto& b) { return a.t_s < b.t_s; });
  const double span_s = std::max(hi->t_s - lo->t_s, 1e-9);
  std::vector<std::vector<std::size_t>> cells(o.angle_strata * o.time_strata);
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double a =
        std::fmod(c[i].angle_grad, io::ping::kPing360GradPerTurn) / io::ping::kPing360GradPerTurn;
    const auto ai =
        std::min(o.angle_strata - 1, static_cast<std::size_t>(a * static_cast<double>(o.angle_strata)));
    const double f = (c[i].t_s - lo->t_s) / span_s;
    const auto ti =
        std::min(o.time_strata - 1, static_cast<std::size_t>(f * static_cast<double>(o.time_strata)));
    cells[ti * o.angle_strata + ai].push_back(i);
  }
  std::vector<std::vector<std::size_t>> picks(cells.size());
  for (std::size_t k = 0; k < cells.size(); ++k) {
    std::vector<bool> taken(cells[k].size(), false);
    for (std::size_t i = 0; picks[k].size() < cells[k].size(); ++i) {
      auto j = static_cast<std::size_t>(van_der_corput(i) * static_cast<double>(cells[k].size()));
      while (taken[j]) j = (j + 1) % cells[k].size();
      taken[j] = true;
      picks[k].push_back(cells[k][j]);
    }
  }
  std::vector<std::size_t> order;
  for (std::size_t round = 0; order.size() < c.size(); ++round)
    for (const auto& p : picks)
      if (round < p.size()) order.push_back(p[round]);
  return order;
}

}  // namespace

std::optional<LabelOrder> parse_label_order(std::string_view name) {
  for (const auto& [order, text] : kOrderNames)
    if (text == name) return order;
  return std::nullopt;
}

std::string_view to_string(LabelOrder order) {
  for (const auto& [o, text] : kOrderNames)
    if (o == order) return text;
  return "sequential";
}

std::vector<std::string> validate(const LabelSessionOptions& o) {
  std::vector<std::string> problems;
  if (o.every_nth < 1) problems.push_back("LabelSessionOptions::every_nth = 0: must be >= 1");
  if (o.angle_strata < 1) problems.push_back("LabelSessionOptions::angle_strata = 0: must be >= 1");
  if (o.time_strata < 1) problems.push_back("LabelSessionOptions::time_strata = 0: must be >= 1");
  if (o.labeler.empty()) problems.push_back("LabelSessionOptions::labeler is empty: name who labels");
  return problems;
}

std::vector<std::size_t> label_order(const std::vector<LabelCandidate>& c, const LabelSessionOptions& o) {
  std::vector<std::size_t> order;
  switch (o.order) {
    case LabelOrder::Sequential:
      for (std::size_t i = 0; i < c.size(); ++i) order.push_back(i);
      break;
    case LabelOrder::EveryNth:
      for (std::size_t i = 0; i < c.size(); ++i)
        if (c[i].ping_index % o.every_nth == 0) order.push_back(i);
      break;
    case LabelOrder::Stratified:
      order = stratified_order(c, o);
      break;
    case LabelOrder::Uncertainty:
      for (std::size_t i = 0; i < c.size(); ++i) order.push_back(i);
      std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
        const double ca = c[a].suggestion_m ? c[a].confidence : -1.0;
        const double cb = c[b].suggestion_m ? c[b].confidence : -1.0;
        return ca < cb;
      });
      break;
  }
  if (o.limit > 0 && order.size() > o.limit) order.resize(o.limit);
  return order;
}

std::filesystem::path LabelSession::unsure_file(const std::filesystem::path& labels_file) {
  auto p = labels_file;
  p += ".unsure.csv";
  return p;
}

io::Result<LabelSession> LabelSession::open(const std::filesystem::path& labels_file, std::string log_name,
                                            std::vector<LabelCandidate> candidates,
                                            const LabelSessionOptions& options) {
  if (const auto problems = validate(options); !problems.empty())
    return tl::unexpected(io::file_error(labels_file, "labeling", problems.front()));
  LabelSession s;
  s.file_ = labels_file;
  s.log_ = std::move(log_name);
  s.options_ = options;
  s.candidates_ = std::move(candidates);
  s.order_ = label_order(s.candidates_, options);
  s.ordered_.assign(s.candidates_.size(), 0);
  for (std::size_t i : s.order_) s.ordered_[i] = 1;
  for (std::size_t i = 0; i < s.candidates_.size(); ++i) s.candidate_of_[s.candidates_[i].ping_index] = i;
  for (const auto& [file, unsure] :
       {std::pair{labels_file, false}, std::pair{unsure_file(labels_file), true}}) {
    std::error_code ec;
    if (!std::filesystem::exists(file, ec)) continue;
    auto rows = io::read_range_labels(file);
    if (!rows) return tl::unexpected(rows.error());
    for (auto& l : *rows) {
      const bool same_name = l.log == s.log_;
      if (same_name && !s.matches_a_ping(l)) ++s.not_this_log_;
      if (!same_name || !s.matches_a_ping(l)) {
        (unsure ? s.foreign_unsure_ : s.foreign_).push_back(std::move(l));
      } else if (unsure) {
        s.unsure_.insert(l.ping_index);
      } else {
        s.labels_[l.ping_index] = std::move(l);
      }
    }
  }
  s.position_ = 0;
  if (s.current() && s.state_of(s.current()->ping_index).mark != Mark::None) s.advance();
  return s;
}

// A row is this log's when its ping is one of the candidates at the same time and head angle.
bool LabelSession::matches_a_ping(const io::RangeLabel& l) const {
  const auto it = candidate_of_.find(l.ping_index);
  if (it == candidate_of_.end()) return false;
  const LabelCandidate& c = candidates_[it->second];
  return std::abs(c.t_s - l.time_s) <= kSamePingTime_s &&
         std::abs(c.angle_grad - l.angle_grad) <= kSamePingAngle_grad;
}

const LabelCandidate* LabelSession::current() const {
  return position_ < order_.size() ? &candidates_[order_[position_]] : nullptr;
}

bool LabelSession::in_order(std::size_t ping_index) const {
  const auto it = candidate_of_.find(ping_index);
  return it != candidate_of_.end() && ordered_[it->second];
}

// Counted over the marks, not the order: a whole log's order is a million profiles, its marks a few.
std::size_t LabelSession::done() const {
  std::size_t n = 0;
  for (const auto& [ping, label] : labels_) n += in_order(ping) && !unsure_.count(ping) ? 1 : 0;
  for (std::size_t ping : unsure_) n += in_order(ping) ? 1 : 0;
  return n;
}

io::RangeLabel LabelSession::row_of(std::size_t ping_index, std::optional<double> range_m) const {
  io::RangeLabel l;
  l.log = log_;
  l.ping_index = ping_index;
  if (const auto it = candidate_of_.find(ping_index); it != candidate_of_.end()) {
    l.time_s = candidates_[it->second].t_s;
    l.angle_grad = candidates_[it->second].angle_grad;
  }
  l.range_m = range_m;
  l.labeler = options_.labeler;
  return l;
}

std::optional<io::RangeLabel> LabelSession::label_of(std::size_t ping_index) const {
  if (auto it = labels_.find(ping_index); it != labels_.end()) return it->second;
  return std::nullopt;
}

LabelSession::State LabelSession::state_of(std::size_t ping_index) const {
  if (unsure_.count(ping_index)) return {Mark::Unsure, 0.0};
  if (auto it = labels_.find(ping_index); it != labels_.end())
    return it->second.range_m ? State{Mark::Range, *it->second.range_m} : State{Mark::NoWall, 0.0};
  return {};
}

void LabelSession::apply(std::size_t ping_index, const State& s) {
  labels_.erase(ping_index);
  unsure_.erase(ping_index);
  if (s.mark == Mark::Unsure) unsure_.insert(ping_index);
  if (s.mark != Mark::Range && s.mark != Mark::NoWall) return;
  labels_[ping_index] =
      row_of(ping_index, s.mark == Mark::Range ? std::optional<double>(s.range_m) : std::nullopt);
}

io::Result<void> LabelSession::save() const {
  std::vector<io::RangeLabel> rows = foreign_;
  for (const auto& [index, l] : labels_) rows.push_back(l);
  if (auto ok = io::write_range_labels(file_, rows); !ok) return ok;
  std::vector<io::RangeLabel> unsure = foreign_unsure_;
  for (std::size_t index : unsure_) unsure.push_back(row_of(index, std::nullopt));
  return io::write_range_labels(unsure_file(file_), unsure);
}

void LabelSession::advance() {
  ++position_;
  while (position_ < order_.size() && state_of(candidates_[order_[position_]].ping_index).mark != Mark::None)
    ++position_;
}

io::Result<void> LabelSession::change(const State& after, double at_s) {
  const LabelCandidate* c = current();
  if (!c) return {};
  Change ch{position_, c->ping_index, state_of(c->ping_index), after};
  apply(ch.ping_index, after);
  if (auto ok = save(); !ok) {
    apply(ch.ping_index, ch.before);
    return ok;
  }
  undo_.push_back(ch);
  redo_.clear();
  made_at_s_.push_back(at_s);
  advance();
  return {};
}

io::Result<void> LabelSession::set_range(double range_m, double at_s) {
  return change({Mark::Range, range_m}, at_s);
}
io::Result<void> LabelSession::set_no_wall(double at_s) { return change({Mark::NoWall, 0.0}, at_s); }
io::Result<void> LabelSession::set_unsure(double at_s) { return change({Mark::Unsure, 0.0}, at_s); }
io::Result<void> LabelSession::accept_suggestion(double at_s) {
  const LabelCandidate* c = current();
  if (c && c->suggestion_m) return set_range(*c->suggestion_m, at_s);
  return set_no_wall(at_s);
}

void LabelSession::back() {
  if (position_ > 0) --position_;
}

io::Result<void> LabelSession::undo() {
  if (undo_.empty()) return {};
  const Change ch = undo_.back();
  apply(ch.ping_index, ch.before);
  if (auto ok = save(); !ok) {
    apply(ch.ping_index, ch.after);
    return ok;
  }
  undo_.pop_back();
  redo_.push_back(ch);
  position_ = ch.position;
  return {};
}

io::Result<void> LabelSession::redo() {
  if (redo_.empty()) return {};
  const Change ch = redo_.back();
  apply(ch.ping_index, ch.after);
  if (auto ok = save(); !ok) {
    apply(ch.ping_index, ch.before);
    return ok;
  }
  redo_.pop_back();
  undo_.push_back(ch);
  position_ = ch.position;
  advance();
  return {};
}

double LabelSession::rate_per_minute() const {
  if (made_at_s_.size() < 2) return 0.0;
  const std::size_t n = std::min(made_at_s_.size(), kRateWindowLabels);
  const double span_s = made_at_s_.back() - made_at_s_[made_at_s_.size() - n];
  return span_s > 0.0 ? static_cast<double>(n - 1) / span_s * kSecondsPerMinute : 0.0;
}

std::optional<double> LabelSession::eta_s() const {
  const double rate = rate_per_minute();
  if (rate <= 0.0) return std::nullopt;
  return static_cast<double>(total() - done()) / rate * kSecondsPerMinute;
}

}  // namespace pipescan::pipeline
