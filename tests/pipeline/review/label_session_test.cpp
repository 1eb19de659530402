// Labeling: each order walks the profiles it promises; labels, no-wall and unsure marks land in the
// files at once (the file on disk after every call holds every label made); back, undo and redo
// change what is written; reopening resumes at the first profile not done; other logs' rows stay.
#include "pipescan/pipeline/review/label_session.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "pipescan/io/output/output_file.h"

namespace pipescan::pipeline {
namespace {

std::vector<LabelCandidate> candidates(std::size_t n) {
  std::vector<LabelCandidate> c;
  for (std::size_t i = 0; i < n; ++i) {
    LabelCandidate x;
    x.ping_index = i;
    x.t_s = 0.1 * static_cast<double>(i);
    x.angle_grad = static_cast<double>((i * 7) % 400);
    if (i % 5 != 4) x.suggestion_m = 0.2 + 0.001 * static_cast<double>(i);
    x.confidence = static_cast<double>((i * 37) % 100) / 100.0;
    c.push_back(x);
  }
  return c;
}

std::filesystem::path fresh_file(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / "label_session_test";
  std::filesystem::create_directories(dir);
  const auto f = dir / name;
  std::filesystem::remove(f);
  std::filesystem::remove(LabelSession::unsure_file(f));
  return f;
}

std::vector<io::RangeLabel> on_disk(const std::filesystem::path& f) {
  auto rows = io::read_range_labels(f);
  EXPECT_TRUE(rows) << io::to_string(rows.error());
  return rows ? *rows : std::vector<io::RangeLabel>{};
}

TEST(LabelOrder, EachOrderWalksWhatItPromises) {
  const auto c = candidates(1000);
  LabelSessionOptions o;
  EXPECT_EQ(label_order(c, o).size(), 1000U);
  o.order = LabelOrder::EveryNth;
  o.every_nth = 25;
  const auto nth = label_order(c, o);
  ASSERT_EQ(nth.size(), 40U);
  for (std::size_t i : nth) EXPECT_EQ(c[i].ping_index % 25, 0U);
  o.order = LabelOrder::Uncertainty;
  const auto unc = label_order(c, o);
  EXPECT_FALSE(c[unc.front()].suggestion_m);  // no detection first
  for (std::size_t k = 250; k + 1 < unc.size(); ++k)
    EXPECT_LE(c[unc[k]].confidence, c[unc[k + 1]].confidence);
  o.order = LabelOrder::Stratified;
  o.limit = 64;
  const auto strat = label_order(c, o);
  ASSERT_EQ(strat.size(), 64U);
  std::set<std::pair<int, int>> cells;  // 64 picks from 8 x 8 cells: every cell once
  for (std::size_t i : strat)
    cells.insert({static_cast<int>(c[i].angle_grad / 50), static_cast<int>(c[i].t_s / (99.9 / 8 + 1e-9))});
  EXPECT_GE(cells.size(), 60U);
  EXPECT_EQ(parse_label_order("uncertainty"), LabelOrder::Uncertainty);
  EXPECT_FALSE(parse_label_order("random"));
}

TEST(LabelSession, EveryLabelIsOnDiskAtOnceAndUndoRedoRewriteIt) {
  const auto f = fresh_file("labels.csv");
  LabelSessionOptions o;
  o.labeler = "alice";
  auto s = LabelSession::open(f, "ping360.bin", candidates(20), o);
  ASSERT_TRUE(s);
  ASSERT_TRUE(s->accept_suggestion(1.0));
  ASSERT_EQ(on_disk(f).size(), 1U);
  EXPECT_NEAR(*on_disk(f)[0].range_m, 0.2, 1e-9);
  EXPECT_EQ(on_disk(f)[0].labeler, "alice");
  ASSERT_TRUE(s->set_range(0.31, 2.0));
  ASSERT_TRUE(s->set_no_wall(3.0));
  ASSERT_TRUE(s->set_unsure(4.0));
  const auto rows = on_disk(f);
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_NEAR(*rows[1].range_m, 0.31, 1e-9);
  EXPECT_FALSE(rows[2].range_m);
  EXPECT_EQ(on_disk(LabelSession::unsure_file(f)).size(), 1U);
  EXPECT_EQ(s->done(), 4U);
  EXPECT_EQ(s->current()->ping_index, 4U);
  ASSERT_TRUE(s->undo());  // the unsure mark
  ASSERT_TRUE(s->undo());  // the no-wall label
  EXPECT_EQ(on_disk(f).size(), 2U);
  EXPECT_TRUE(on_disk(LabelSession::unsure_file(f)).empty());
  EXPECT_EQ(s->current()->ping_index, 2U);
  ASSERT_TRUE(s->redo());
  EXPECT_EQ(on_disk(f).size(), 3U);
  EXPECT_EQ(s->current()->ping_index, 3U);
  s->back();
  s->back();
  EXPECT_EQ(s->current()->ping_index, 1U);
  ASSERT_TRUE(s->set_range(0.29, 5.0));  // relabel
  EXPECT_NEAR(*on_disk(f)[1].range_m, 0.29, 1e-9);
  EXPECT_EQ(s->current()->ping_index, 3U);  // on past the done ones
}

TEST(LabelSession, ReopeningResumesAndKeepsOtherLogsRows) {
  const auto f = fresh_file("resume.csv");
  ASSERT_TRUE(io::write_range_labels(f, {io::RangeLabel{"other.bin", 3, 0.3, 21.0, 0.25, "bob"}}));
  ASSERT_TRUE(io::write_range_labels(LabelSession::unsure_file(f),
                                     {io::RangeLabel{"other.bin", 7, 0.7, 49.0, std::nullopt, "bob"}}));
  LabelSessionOptions o;
  {
    auto s = LabelSession::open(f, "ping360.bin", candidates(10), o);
    ASSERT_TRUE(s);
    for (int i = 0; i < 4; ++i) ASSERT_TRUE(s->accept_suggestion(i));
  }
  auto s = LabelSession::open(f, "ping360.bin", candidates(10), o);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->done(), 4U);
  EXPECT_EQ(s->current()->ping_index, 4U);
  ASSERT_TRUE(s->accept_suggestion(5));  // ping 4 has no suggestion: no wall
  const auto rows = on_disk(f);
  ASSERT_EQ(rows.size(), 6U);
  EXPECT_EQ(rows[0].log, "other.bin");
  EXPECT_FALSE(rows.back().range_m);
  ASSERT_TRUE(s->set_unsure(6));
  const auto unsure = on_disk(LabelSession::unsure_file(f));
  ASSERT_EQ(unsure.size(), 2U);  // the other log's mark is kept beside ours
  EXPECT_EQ(unsure[0].log, "other.bin");
}

// Labels of another recording that happens to have the same file name (every session's ping360.bin)
// are not resumed on this one: their pings' times and head angles are not this log's.
TEST(LabelSession, LabelsOfAnotherLogOfTheSameNameAreKeptNotResumed) {
  const auto f = fresh_file("same_name.csv");
  // Pings 0..3 of another ping360.bin: 2 s later and a different head angle than ours.
  std::vector<io::RangeLabel> theirs;
  for (std::size_t i = 0; i < 4; ++i)
    theirs.push_back({"ping360.bin", i, 2.0 + 0.1 * static_cast<double>(i), 123.0, 0.25, "bob"});
  ASSERT_TRUE(io::write_range_labels(f, theirs));
  auto s = LabelSession::open(f, "ping360.bin", candidates(10), {});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->not_this_log(), 4U);
  EXPECT_EQ(s->done(), 0U);
  EXPECT_EQ(s->current()->ping_index, 0U);
  EXPECT_FALSE(s->label_of(0));
  ASSERT_TRUE(s->accept_suggestion(1.0));
  EXPECT_EQ(on_disk(f).size(), 5U);  // theirs kept beside ours
  // Ours resume: the same name, times and angles.
  auto again = LabelSession::open(f, "ping360.bin", candidates(10), {});
  ASSERT_TRUE(again);
  EXPECT_EQ(again->done(), 1U);
  EXPECT_EQ(again->not_this_log(), 4U);
}

TEST(LabelSession, RateAndEtaFollowTheCallersClock) {
  const auto f = fresh_file("rate.csv");
  auto s = LabelSession::open(f, "ping360.bin", candidates(100), {});
  ASSERT_TRUE(s);
  for (int i = 0; i <= 10; ++i) ASSERT_TRUE(s->accept_suggestion(2.0 * i));  // one each 2 s
  EXPECT_NEAR(s->rate_per_minute(), 30.0, 1e-9);
  ASSERT_TRUE(s->eta_s());
  EXPECT_NEAR(*s->eta_s(), 89 * 2.0, 1e-6);
}

TEST(LabelSession, InvalidOptionsAndUnreadableFilesAreErrors) {
  LabelSessionOptions o;
  o.labeler.clear();
  EXPECT_FALSE(LabelSession::open(fresh_file("x.csv"), "a.bin", candidates(3), {o}));
  const auto f = fresh_file("broken.csv");
  ASSERT_TRUE(io::write_file(f, "not,a,labels,file\n1,2\n"));
  EXPECT_FALSE(LabelSession::open(f, "a.bin", candidates(3), {}));
}

}  // namespace
}  // namespace pipescan::pipeline
