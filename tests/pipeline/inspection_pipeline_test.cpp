// The pipeline on a bundled simulated session, event by event: a snapshot restored and replayed gives
// bit-identical outputs to the run from the start, forward into a fresh pipeline and backward (a seek
// into the past) in the same one, for each estimator.
#include "pipescan/pipeline/inspection_pipeline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "pipescan/pipeline/timeline_setup.h"

namespace pipescan::pipeline {
namespace {

const std::filesystem::path kSim = std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";

// A timeline event that owns its profile's samples.
struct StoredEvent {
  io::timeline::TimelineEvent event;
  std::vector<std::uint8_t> samples;
};

InspectionOptions session_options(const std::string& name, core::CentreMethod estimator) {
  const auto dir = kSim / name;
  InspectionOptions o;
  o.radius_m = 0.23;
  o.estimator = estimator;
  o.timeline.logs = {dir / "ping360.bin", dir / "ping1d.bin"};
  o.timeline.telemetry = dir / "telemetry.tlog";
  return o;
}

std::vector<StoredEvent> read_events(const InspectionOptions& o, bool& depth_known) {
  auto setup = set_up_timeline(o.timeline);
  EXPECT_TRUE(setup) << io::to_string(setup.error());
  depth_known = setup->telemetry.has_value();
  auto timeline = io::timeline::Timeline::open(setup->sonar, setup->telemetry, {});
  EXPECT_TRUE(timeline) << io::to_string(timeline.error());
  std::vector<StoredEvent> events;
  while (auto item = (*timeline)->next()) {
    if (!*item) continue;
    StoredEvent& s = events.emplace_back();
    s.event = **item;
    s.samples.assign(s.event.profile.intensity.begin(), s.event.profile.intensity.end());
  }
  for (auto& s : events) s.event.profile.intensity = s.samples;
  return events;
}

// Every number a front end reads from one event's output, as raw bits.
std::vector<double> digest(const PingOutput* out) {
  std::vector<double> d;
  if (!out) return d;
  const auto& est = out->track.output.estimate;
  d = {out->t_s,
       out->range.detection.range_m.value_or(-1.0),
       out->range.detection.confidence,
       out->range.filtered_range_m.value_or(-1.0),
       est.initialised ? 1.0 : 0.0,
       est.centre_body_m.x(),
       est.centre_body_m.y(),
       est.covariance_m2(0, 0),
       est.covariance_m2(0, 1),
       est.covariance_m2(1, 1),
       out->track.weights.x(),
       out->track.weights.y(),
       static_cast<double>(out->track.flags),
       static_cast<double>(out->track.warnings.size()),
       out->wall_pipe_m ? out->wall_pipe_m->x() : -9.0,
       out->wall_pipe_m ? out->wall_pipe_m->y() : -9.0,
       out->station.station_m,
       static_cast<double>(out->closed_defects.size())};
  for (const auto& section : out->sections) {
    const core::SectionFit& f = section.fit;
    for (double v :
         {static_cast<double>(f.index), static_cast<double>(f.flags), static_cast<double>(f.points),
          f.d_mean_m, f.d_min_m, f.d_max_m, f.circle_rms_m, f.taper})
      d.push_back(v);
    d.insert(d.end(), f.radius_m.begin(), f.radius_m.end());
    d.insert(d.end(), f.deviation_m.begin(), f.deviation_m.end());
  }
  for (const auto& defect : out->closed_defects) {
    d.push_back(defect.start_m);
    d.push_back(defect.end_m);
    d.push_back(defect.max_value);
  }
  return d;
}

// memcmp of two empty vectors would pass it null pointers (undefined): an empty digest is a Ping1D event.
bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  return a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

void check_replay(const InspectionOptions& o) {
  bool depth_known = false;
  const auto events = read_events(o, depth_known);
  ASSERT_GT(events.size(), 400u);

  auto reference = InspectionPipeline::create(o, depth_known);
  ASSERT_TRUE(reference) << io::to_string(reference.error());
  // Snapshots after a few events, mid-way, and late; taken as the run goes.
  const std::vector<std::size_t> at = {3, events.size() / 3, events.size() / 2 + 7, events.size() - 20};
  std::vector<PipelineSnapshot> snapshots;
  std::vector<std::vector<double>> outputs;
  std::size_t sections = 0;
  for (std::size_t k = 0; k < events.size(); ++k) {
    const PingOutput* out = reference->add(events[k].event);
    outputs.push_back(digest(out));
    sections += out ? out->sections.size() : 0;
    if (std::find(at.begin(), at.end(), k) != at.end()) snapshots.push_back(reference->snapshot());
  }
  ASSERT_GT(sections, 5u);
  const PipelineTotals totals = reference->finish();

  for (std::size_t s = 0; s < at.size(); ++s) {
    auto fresh = InspectionPipeline::create(o, depth_known);
    ASSERT_TRUE(fresh);
    fresh->restore(snapshots[s]);
    for (std::size_t k = at[s] + 1; k < events.size(); ++k)
      ASSERT_TRUE(same_bits(digest(fresh->add(events[k].event)), outputs[k]))
          << "snapshot " << s << ", event " << k;
    const PipelineTotals replayed = fresh->finish();
    EXPECT_EQ(replayed.closed_defects.size(), totals.closed_defects.size());
    EXPECT_EQ(replayed.warnings, totals.warnings);
    EXPECT_EQ(replayed.ping360, totals.ping360);
  }
  // A seek back in the pipeline that ran to the end.
  reference->restore(snapshots[1]);
  for (std::size_t k = at[1] + 1; k < events.size(); ++k)
    ASSERT_TRUE(same_bits(digest(reference->add(events[k].event)), outputs[k])) << "seek back, event " << k;
}

class SnapshotReplay : public testing::TestWithParam<core::CentreMethod> {};

TEST_P(SnapshotReplay, RestoredSnapshotReplaysBitIdentically) {
  check_replay(session_options("dent_and_constriction", GetParam()));
}

// With the sections on the causal centre (the live module's), the replay holds without the smoother.
TEST(InspectionPipeline, RestoredSnapshotReplaysBitIdenticallyOnTheCausalCentre) {
  InspectionOptions o = session_options("dent_and_constriction", core::CentreMethod::SweepCircleFit);
  o.centre_smoothing.lag_rad = 0.0;
  check_replay(o);
}

INSTANTIATE_TEST_SUITE_P(BothEstimators, SnapshotReplay,
                         testing::Values(core::CentreMethod::SweepCircleFit,
                                         core::CentreMethod::TwoPointFilter));

// Without a snapshot the restored pipeline would not match: the test can fail.
TEST(InspectionPipeline, AFreshPipelineDiffersFromTheRunItDidNotSee) {
  const InspectionOptions o = session_options("dent_and_constriction", core::CentreMethod::SweepCircleFit);
  bool depth_known = false;
  const auto events = read_events(o, depth_known);
  auto a = InspectionPipeline::create(o, depth_known);
  auto b = InspectionPipeline::create(o, depth_known);
  ASSERT_TRUE(a && b);
  const std::size_t half = events.size() / 2;
  for (std::size_t k = 0; k <= half; ++k) a->add(events[k].event);
  std::size_t differing = 0;
  for (std::size_t k = half + 1; k < events.size(); ++k)
    differing += !same_bits(digest(a->add(events[k].event)), digest(b->add(events[k].event)));
  EXPECT_GT(differing, 10u);
}

TEST(InspectionPipeline, TrackOnlyMakesNoSections) {
  InspectionOptions o = session_options("straight_clean", core::CentreMethod::SweepCircleFit);
  o.track_only = true;
  bool depth_known = false;
  const auto events = read_events(o, depth_known);
  auto p = InspectionPipeline::create(o, depth_known);
  ASSERT_TRUE(p);
  std::size_t pings = 0, centred = 0;
  for (const auto& e : events) {
    const PingOutput* out = p->add(e.event);
    if (!out) continue;
    ++pings;
    EXPECT_TRUE(out->sections.empty());
    centred += out->track.output.estimate.initialised;
  }
  EXPECT_GT(pings, 400u);
  EXPECT_GT(centred, pings * 9 / 10);
  EXPECT_EQ(p->finish().sections_closed, 0u);
}

TEST(InspectionPipeline, ABadStationTableIsAnErrorNamingTheLine) {
  const auto dir = std::filesystem::temp_directory_path() / "pipescan_pipeline_station";
  std::filesystem::create_directories(dir);
  const auto table = dir / "odometer.csv";
  std::ofstream(table) << "t_s,distance_m\r\n0,0\r\n1,abc\r\n";
  InspectionOptions o = session_options("straight_clean", core::CentreMethod::SweepCircleFit);
  o.station.kind = core::StationSourceKind::Odometer;
  o.station.table = table;
  auto p = InspectionPipeline::create(o, true);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().line, 3u);
  EXPECT_NE(io::to_string(p.error()).find("odometer.csv:3: station table: distance"), std::string::npos)
      << io::to_string(p.error());
  std::ofstream(table) << "t_s,distance_m\r\n0,0\r\n2,1\r\n1,2\r\n";
  p = InspectionPipeline::create(o, true);
  ASSERT_FALSE(p);
  EXPECT_EQ(p.error().line, 4u);
  std::ofstream(table) << "t_s,distance_m\r\n0,0\r\n2,1\r\n";  // CRLF is fine
  EXPECT_TRUE(InspectionPipeline::create(o, true));
  std::ofstream(table) << "t_s,distance_m\n";
  EXPECT_FALSE(InspectionPipeline::create(o, true));
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pipescan::pipeline
