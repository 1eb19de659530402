#pragma once
// The open inspection every view observes: the session and its options, the profile index (grown by
// a worker while the log is read, so the first turn shows at once), the analysis `report` makes
// (reports::analyse_inspection, in a second worker; cancellable), and the one time cursor. Views
// read it and draw; the method stays in the layers. Lives in the GUI thread.
#include <QObject>
#include <QString>
#include <QStringList>
#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/pipeline/inspection_options.h"
#include "pipescan/pipeline/review/profile_index.h"
#include "pipescan/reports/inspection_result.h"

namespace pipescan::view {

class Document : public QObject {
  Q_OBJECT
 public:
  explicit Document(QObject* parent = nullptr);
  ~Document() override;

  // Opens a Ping360 log or a session folder; base holds the command line's options (the session's
  // values go under them, as in `report`). Returns false with *error set when it cannot be opened.
  bool open(const std::filesystem::path& path, const pipeline::InspectionOptions& base, QString* error);
  // Analyses again with other options (the tuning panel); the old result and its options stay until
  // the new one is in (a cancel or a failure keeps them).
  void reanalyse(const pipeline::InspectionOptions& options);
  // The last analysis's failure ("" after a success).
  QString analysis_error() const { return analysis_error_; }
  // A problem met by a front end (an export, an open): listed with the document's own.
  void add_problem(const QString& problem);
  void cancel_analysis();
  // Blocks until both workers are done (scripted runs and tests).
  void wait_until_ready();

  bool is_open() const { return source_ != nullptr; }
  const std::filesystem::path& path() const { return path_; }
  const io::Session& session() const { return session_; }
  const pipeline::InspectionOptions& options() const { return options_; }
  bool indexing() const { return indexing_; }
  bool analysing() const { return analysing_; }
  const pipeline::ProfileIndex& index() const { return index_; }
  const reports::InspectionResult* result() const { return result_.get(); }
  // The result before the last re-analysis (the tuning panel's "before"), if any.
  const reports::InspectionResult* previous_result() const { return previous_.get(); }
  QStringList problems() const { return problems_; }

  // The profile of an index entry (decoded on demand, cached); null when it cannot be read.
  std::shared_ptr<const pipeline::DecodedProfile> profile(std::size_t ping);
  // The analysis's record of an index entry, once the analysis is in.
  std::optional<reports::PingRecord> record(std::size_t ping) const;
  // The detector's stages on a profile, with the options the analysis ran with.
  core::DetectorStages stages(std::size_t ping);
  // The section whose span holds t_s (else the nearest), once the analysis is in.
  std::optional<std::size_t> section_at(double t_s) const;
  std::optional<double> station_at(double t_s) const;  // of the ping at t_s
  std::optional<double> time_at_station(double station_m) const;

  double start_s() const;
  double end_s() const;
  double cursor_s() const { return cursor_s_; }
  // The cursor's ping: the last at or before its time, or the one set (a log's clock may repeat or
  // step back, so a time alone does not name every ping).
  std::optional<std::size_t> cursor_ping() const { return cursor_ping_; }
  void set_cursor(double t_s);
  void set_cursor_ping(std::size_t ping);
  void step_pings(int pings);  // to the ping that many before or after the cursor's

 signals:
  void opened();
  void cursorChanged(double t_s);
  void indexChanged();
  void analysisChanged();
  void progressChanged(const QString& what, double fraction);
  void problemsChanged();

 private:
  void start_index();
  void start_analysis();
  void join_workers();
  std::filesystem::path path_;
  io::Session session_;
  pipeline::InspectionOptions options_;
  pipeline::ProfileIndex index_;
  std::unique_ptr<pipeline::ProfileSource> source_;
  std::unique_ptr<core::RangeExtractor> extractor_;
  // Options and extractor of an analysis still running: they become options_ and extractor_ with its result.
  std::optional<pipeline::InspectionOptions> pending_options_;
  std::unique_ptr<core::RangeExtractor> pending_extractor_;
  std::set<std::size_t> unreadable_;  // pings whose profile could not be read (reported once)
  QString analysis_error_;
  std::shared_ptr<const reports::InspectionResult> result_, previous_;
  QStringList problems_;
  double cursor_s_ = 0.0;
  std::optional<std::size_t> cursor_ping_;
  bool indexing_ = false, analysing_ = false;
  std::thread index_worker_, analysis_worker_;
  std::atomic<bool> stop_index_{false}, stop_analysis_{false};
  // Results of an older index or analysis are dropped: a new log bumps both, a re-analysis the second.
  int index_generation_ = 0, analysis_generation_ = 0;
};

}  // namespace pipescan::view
