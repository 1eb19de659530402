// The one loop over files: the observer sees the set-up first, every Ping360 ping once, the totals
// last; an auto-transmit log (auto_device_data 2301) gives the same pings as the device_data log.
#include "pipescan/pipeline/inspection_run.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <vector>

#include "auto_transmit_log.h"

namespace pipescan::pipeline {
namespace {

const std::filesystem::path kSim = std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";

struct Recorder final : PipelineObserver {
  std::vector<std::string> calls;
  std::vector<double> ranges;
  std::size_t sections = 0;
  void on_start(const TimelineSetup&, const InspectionPipeline&) override { calls.push_back("start"); }
  void on_problem(const io::IoError&) override { calls.push_back("problem"); }
  void on_ping(PingOutput& p, const InspectionPipeline&) override {
    if (calls.back() != "ping") calls.push_back("ping");
    ranges.push_back(p.range.filtered_range_m.value_or(-1.0));
    sections += p.sections.size();
  }
  void on_finish(PipelineTotals& totals, const io::timeline::TimelineStats&) override {
    calls.push_back("finish");
    EXPECT_EQ(totals.sections_closed, sections + totals.sections.size());
    EXPECT_EQ(totals.ping360, ranges.size());
  }
};

InspectionOptions options_for(const std::filesystem::path& ping360) {
  InspectionOptions o;
  o.timeline.logs = {ping360};
  return o;
}

TEST(InspectionRun, ObserverSeesStartEveryPingAndFinishInOrder) {
  Recorder r;
  ASSERT_TRUE(run_inspection(options_for(kSim / "straight_clean" / "ping360.bin"), r));
  EXPECT_EQ(r.calls, (std::vector<std::string>{"start", "ping", "finish"}));
  EXPECT_GT(r.ranges.size(), 400u);
  EXPECT_GT(r.sections, 5u);
}

TEST(InspectionRun, AutoTransmitLogGivesTheSamePings) {
  const auto dir = std::filesystem::temp_directory_path() / "pipescan_run_2301";
  std::filesystem::create_directories(dir);
  const auto log = dir / "ping360_auto.bin";
  const auto original = kSim / "straight_clean" / "ping360.bin";
  ASSERT_GT(test::write_auto_transmit_copy(original, log), 400u);
  Recorder a, b;
  ASSERT_TRUE(run_inspection(options_for(original), a));
  ASSERT_TRUE(run_inspection(options_for(log), b));
  EXPECT_EQ(a.ranges, b.ranges);
  EXPECT_EQ(a.sections, b.sections);
  std::filesystem::remove_all(dir);
}

TEST(InspectionRun, AMissingLogIsAnError) {
  Recorder r;
  const auto ok = run_inspection(options_for(kSim / "no_such_session" / "ping360.bin"), r);
  ASSERT_FALSE(ok);
  EXPECT_TRUE(r.calls.empty());
}

}  // namespace
}  // namespace pipescan::pipeline
