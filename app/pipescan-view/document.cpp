#include "document.h"

#include <QCoreApplication>
#include <QMetaObject>
#include <algorithm>
#include <cmath>
#include <utility>

#include "pipescan/reports/batch.h"
#include "pipescan/reports/inspection_analysis.h"

namespace pipescan::view {
namespace {

// Index chunks: a small first one, so the first turn shows at once, then large ones.
constexpr std::size_t kFirstChunkProfiles = 1024;
constexpr std::size_t kChunkProfiles = 32768;
constexpr int kWaitSliceMs = 20;

QString text_of(const io::IoError& e) { return QString::fromStdString(io::to_string(e)); }

}  // namespace

Document::Document(QObject* parent) : QObject(parent) {}

Document::~Document() { join_workers(); }

void Document::join_workers() {
  stop_index_ = true;
  stop_analysis_ = true;
  if (index_worker_.joinable()) index_worker_.join();
  if (analysis_worker_.joinable()) analysis_worker_.join();
  stop_index_ = false;
  stop_analysis_ = false;
}

bool Document::open(const std::filesystem::path& path, const pipeline::InspectionOptions& base,
                    QString* error) {
  auto inputs = reports::discover_inputs({path});
  std::erase_if(inputs, [](const reports::BatchInput& i) { return i.skipped; });  // nothing to open there
  if (inputs.empty() || !inputs.front().problem.empty()) {
    *error = QString::fromStdString(
        path.string() + ": " +
        (inputs.empty() ? "no Ping360 log or session folder" : inputs.front().problem));
    return false;
  }
  auto session = reports::session_of(inputs.front());
  if (!session) {
    *error = text_of(session.error());
    return false;
  }
  if (!session->ping360) {
    *error = QString::fromStdString(path.string() + ": the session names no Ping360 log");
    return false;
  }
  pipeline::InspectionOptions options = base;
  pipeline::apply_session(*session, options);
  auto resolved = pipeline::resolve(options, options.timeline.telemetry.has_value());
  if (!resolved) {
    *error = text_of(resolved.error());
    return false;
  }
  join_workers();
  ++index_generation_;
  ++analysis_generation_;
  previous_.reset();
  path_ = path;
  session_ = *session;
  options_ = options;
  extractor_ = std::make_unique<core::RangeExtractor>(resolved->ranges);
  index_ = {};
  source_ = std::make_unique<pipeline::ProfileSource>(*session_.ping360, options.timeline.speed_of_sound_m_s);
  result_.reset();
  problems_.clear();
  for (const auto& w : session_.warnings) problems_ << QString::fromStdString(w);
  cursor_s_ = 0.0;
  cursor_ping_.reset();
  unreadable_.clear();
  pending_options_.reset();
  pending_extractor_.reset();
  analysis_error_.clear();
  start_index();
  start_analysis();
  emit opened();
  emit analysisChanged();
  emit problemsChanged();
  return true;
}

void Document::start_index() {
  indexing_ = true;
  const auto log = *session_.ping360;
  const int generation = index_generation_;
  index_worker_ = std::thread([this, log, generation] {
    auto indexer = pipeline::ProfileIndexer::open(log);
    std::vector<io::IoError> problems;
    if (!indexer) problems.push_back(indexer.error());
    bool first = true;
    while (indexer && !indexer->done() && !stop_index_) {
      auto chunk = indexer->next_chunk(first ? kFirstChunkProfiles : kChunkProfiles, &problems);
      first = false;
      const double fraction = indexer->fraction_read();
      QMetaObject::invokeMethod(this, [this, chunk = std::move(chunk), problems, fraction, generation] {
        if (generation != index_generation_) return;
        const bool was_empty = index_.size() == 0;
        index_.append(chunk);
        for (const auto& p : problems) problems_ << "index: " + text_of(p);
        if (!problems.empty()) emit problemsChanged();
        if (was_empty && index_.size() > 0) {
          cursor_ping_ = index_.turn_end(0);
          cursor_s_ = index_.entries()[*cursor_ping_].t_s;
        }
        emit progressChanged(tr("Indexing"), fraction);
        emit indexChanged();
      });
      problems.clear();
    }
    QMetaObject::invokeMethod(this, [this, problems, generation] {
      if (generation != index_generation_) return;
      for (const auto& p : problems) problems_ << "index: " + text_of(p);
      indexing_ = false;
      emit problemsChanged();
      emit indexChanged();
    });
  });
}

void Document::start_analysis() {
  analysing_ = true;
  const int generation = analysis_generation_;
  analysis_worker_ = std::thread([this, session = session_, options = pending_options_.value_or(options_),
                                  generation] {
    auto result = reports::analyse_inspection(session, options, {}, [this](double fraction) {
      QMetaObject::invokeMethod(this, [this, fraction] { emit progressChanged(tr("Analysing"), fraction); });
      return !stop_analysis_.load();
    });
    std::shared_ptr<reports::InspectionResult> shared;
    QString error;
    if (result)
      shared = std::make_shared<reports::InspectionResult>(std::move(*result));
    else
      error = text_of(result.error());
    QMetaObject::invokeMethod(this, [this, shared, error, generation] {
      if (generation != analysis_generation_) return;
      analysing_ = false;
      if (shared) {
        if (result_) previous_ = result_;
        result_ = shared;
        if (pending_options_) options_ = *std::exchange(pending_options_, std::nullopt);
        if (pending_extractor_) extractor_ = std::move(pending_extractor_);
        analysis_error_.clear();
        for (const auto& w : shared->warnings) problems_ << QString::fromStdString(w);
      } else {
        pending_options_.reset();
        pending_extractor_.reset();
        analysis_error_ = error;
        problems_ << "analysis: " + error;
      }
      emit problemsChanged();
      emit analysisChanged();
    });
  });
}

void Document::reanalyse(const pipeline::InspectionOptions& options) {
  auto resolved = pipeline::resolve(options, options.timeline.telemetry.has_value());
  if (!resolved) {
    problems_ << text_of(resolved.error());
    emit problemsChanged();
    return;
  }
  cancel_analysis();
  ++analysis_generation_;
  pending_options_ = options;
  pending_extractor_ = std::make_unique<core::RangeExtractor>(resolved->ranges);
  start_analysis();
  emit analysisChanged();
}

void Document::cancel_analysis() {
  stop_analysis_ = true;
  if (analysis_worker_.joinable()) analysis_worker_.join();
  stop_analysis_ = false;
  analysing_ = false;
}

void Document::wait_until_ready() {
  while (indexing_ || analysing_) QCoreApplication::processEvents(QEventLoop::AllEvents, kWaitSliceMs);
  QCoreApplication::processEvents();
}

std::shared_ptr<const pipeline::DecodedProfile> Document::profile(std::size_t ping) {
  if (!source_ || ping >= index_.size() || unreadable_.count(ping)) return nullptr;
  auto p = source_->read(ping, index_.entries()[ping]);
  if (!p) {
    unreadable_.insert(ping);
    add_problem(text_of(p.error()));
    return nullptr;
  }
  return *p;
}

void Document::add_problem(const QString& problem) {
  problems_ << problem;
  emit problemsChanged();
}

std::optional<reports::PingRecord> Document::record(std::size_t ping) const {
  if (!result_ || ping >= index_.size()) return std::nullopt;
  const auto& pings = result_->pings;
  if (pings.empty()) return std::nullopt;
  if (pings.size() == index_.size()) return pings[ping];
  // Counts differ (a log still being indexed): the record at the same time.
  const double t = index_.entries()[ping].t_s;
  std::size_t lo = 0, hi = pings.size();
  while (hi - lo > 1) {
    const std::size_t mid = (lo + hi) / 2;
    (pings[mid].t_s <= t ? lo : hi) = mid;
  }
  return pings[lo];
}

core::DetectorStages Document::stages(std::size_t ping) {
  const auto p = profile(ping);
  if (!p || !extractor_) return {};
  return extractor_->stages(p->view());
}

std::optional<std::size_t> Document::section_at(double t_s) const {
  if (!result_ || result_->sections.empty()) return std::nullopt;
  const auto& s = result_->sections;
  std::size_t best = 0;
  double best_d = INFINITY;
  for (std::size_t k = 0; k < s.size(); ++k) {
    const double d = t_s < s[k].fit.t_start_s ? s[k].fit.t_start_s - t_s
                     : t_s > s[k].fit.t_end_s ? t_s - s[k].fit.t_end_s
                                              : 0.0;
    if (d < best_d) best_d = d, best = k;
  }
  return best;
}

std::optional<double> Document::station_at(double t_s) const {
  const auto ping = index_.at_time(t_s);
  if (!ping) return std::nullopt;
  const auto r = record(*ping);
  return r ? std::optional<double>(r->station_m) : std::nullopt;
}

std::optional<double> Document::time_at_station(double station_m) const {
  if (!result_ || result_->sections.empty()) return std::nullopt;
  const auto& s = result_->sections;
  const auto it = std::min_element(s.begin(), s.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.fit.station_m - station_m) < std::abs(b.fit.station_m - station_m);
  });
  return 0.5 * (it->fit.t_start_s + it->fit.t_end_s);
}

double Document::start_s() const { return index_.size() ? index_.entries().front().t_s : 0.0; }
double Document::end_s() const { return index_.size() ? index_.max_t_s() : 0.0; }

void Document::set_cursor(double t_s) {
  const double t = std::clamp(t_s, start_s(), end_s());
  const auto ping = index_.at_time(t);
  if (t == cursor_s_ && ping == cursor_ping_) return;
  cursor_s_ = t;
  cursor_ping_ = ping;
  emit cursorChanged(t);
}

void Document::set_cursor_ping(std::size_t ping) {
  if (ping >= index_.size()) return;
  if (cursor_ping_ == ping) return;
  cursor_ping_ = ping;
  cursor_s_ = index_.entries()[ping].t_s;
  emit cursorChanged(cursor_s_);
}

void Document::step_pings(int pings) {
  const auto at = cursor_ping();
  if (!at) return;
  const auto target = static_cast<long long>(*at) + pings;
  set_cursor_ping(
      static_cast<std::size_t>(std::clamp<long long>(target, 0, static_cast<long long>(index_.size()) - 1)));
}

}  // namespace pipescan::view
