// The live supervisor: each watchdog sends a running loop to neutral with its reason until the cause has
// cleared or the operator resumes, the limits and a lost vehicle stop the run, a stop is neutral then one
// disarm, a second stop disarms at once.
#include "pipescan/core/control/live_supervisor.h"

#include <gtest/gtest.h>

namespace pipescan::core {
namespace {

LiveReadings healthy(double t) {
  LiveReadings r;
  r.t_s = t;
  r.last_ping360_s = r.last_wall_range_s = r.last_ping1d_s = r.last_telemetry_s = r.last_heartbeat_s = t;
  r.confidence = 0.9;
  r.wall_clearance_m = 0.02;
  r.depth_m = 2.0;
  return r;
}

TEST(LiveSupervisor, DrivesOnlyOnceStartedAndWhileHealthy) {
  LiveSupervisor s;
  EXPECT_FALSE(s.update(healthy(0.0)).drive);
  s.start(0.0);
  EXPECT_TRUE(s.update(healthy(0.1)).drive);
}

TEST(LiveSupervisor, EachWatchdogHoldsNeutralWithItsReasonUntilTheOperatorResumes) {
  struct Case {
    LiveReason reason;
    void (*spoil)(LiveReadings&);
  };
  const Case cases[] = {
      {LiveReason::Ping360Silent, [](LiveReadings& r) { r.last_ping360_s = r.t_s - 1.05; }},
      {LiveReason::Ping1dSilent, [](LiveReadings& r) { r.last_ping1d_s = r.t_s - 1.05; }},
      {LiveReason::NoWallRange, [](LiveReadings& r) { r.last_wall_range_s = r.t_s - 1.55; }},
      {LiveReason::TelemetrySilent, [](LiveReadings& r) { r.last_telemetry_s = r.t_s - 0.55; }},
      {LiveReason::WallClose, [](LiveReadings& r) { r.wall_clearance_m = 0.001; }},
      {LiveReason::DepthExcursion, [](LiveReadings& r) { r.depth_m = 2.6; }},
  };
  for (const Case& c : cases) {
    LiveSupervisor s;
    s.start(0.0);
    s.update(healthy(0.5));
    LiveReadings bad = healthy(5.0);
    c.spoil(bad);
    const LiveDecision d = s.update(bad);
    EXPECT_FALSE(d.drive) << to_string(c.reason);
    EXPECT_EQ(d.state, LiveState::Holding);
    EXPECT_EQ(d.reason, c.reason) << to_string(d.reason);
    EXPECT_FALSE(s.update(healthy(6.0)).drive) << "resumed by itself";
    s.resume(6.1);
    EXPECT_TRUE(s.update(healthy(6.2)).drive);
  }
}

// A watchdog hold ends by itself once its cause has been clear for auto_resume_s, naming meanwhile
// the cause that holds now; an operator's pause never ends by itself; 0 leaves it to the operator.
TEST(LiveSupervisor, AWatchdogHoldResumesOnceItsCauseHasCleared) {
  LiveSupervisor s;  // auto_resume_s 1 s
  s.start(0.0);
  LiveReadings blind = healthy(5.0);
  blind.last_wall_range_s = 3.0;
  EXPECT_EQ(s.update(blind).reason, LiveReason::NoWallRange);
  LiveReadings silent = healthy(5.5);
  silent.last_ping1d_s = 4.0;  // another cause while held: the status names it
  EXPECT_EQ(s.update(silent).reason, LiveReason::Ping1dSilent);
  EXPECT_FALSE(s.update(healthy(6.0)).drive);
  EXPECT_FALSE(s.update(healthy(6.9)).drive);
  const LiveDecision back = s.update(healthy(7.05));
  EXPECT_TRUE(back.drive);
  EXPECT_EQ(back.reason, LiveReason::None);
  s.pause(8.0);
  EXPECT_FALSE(s.update(healthy(20.0)).drive) << "an operator's pause resumed by itself";
  LiveSupervisorOptions manual;
  manual.auto_resume_s = 0.0;
  LiveSupervisor m(manual);
  m.start(0.0);
  m.update(blind);
  m.update(healthy(30.0));
  EXPECT_FALSE(m.update(healthy(40.0)).drive);
}

// Not clear while the estimate is under the floor, even within its grace; a pause during a hold is
// the operator's: it never ends by itself.
TEST(LiveSupervisor, AHoldStaysWhileTheEstimateIsUnderTheFloorOrTheOperatorPaused) {
  LiveSupervisor s;
  s.start(0.0);
  LiveReadings blind = healthy(5.0);
  blind.last_wall_range_s = 3.0;
  s.update(blind);
  for (double t = 6.0; t < 9.0; t += 0.25) {
    LiveReadings doubtful = healthy(t);
    doubtful.confidence = 0.1;
    EXPECT_FALSE(s.update(doubtful).drive) << t;
  }
  EXPECT_FALSE(s.update(healthy(9.5)).drive);
  EXPECT_TRUE(s.update(healthy(10.6)).drive);
  LiveReadings later = healthy(15.0);
  later.last_wall_range_s = 13.0;
  EXPECT_EQ(s.update(later).state, LiveState::Holding);
  s.pause(15.1);
  s.update(healthy(16.0));
  EXPECT_EQ(s.update(healthy(30.0)).state, LiveState::Paused);
}

// A limit and a lost vehicle in one cycle: one stop, its neutral first, then the disarm.
TEST(LiveSupervisor, TwoStopsInOneCycleStillGiveTheNeutralFirst) {
  LiveSupervisorOptions o;
  o.max_run_s = 10.0;
  LiveSupervisor s(o);
  s.start(0.0);
  LiveReadings late = healthy(10.5);
  late.last_heartbeat_s = 4.0;
  const LiveDecision d = s.update(late);
  EXPECT_EQ(d.state, LiveState::Stopping);
  EXPECT_FALSE(d.disarm);
  EXPECT_TRUE(s.update(healthy(10.7)).disarm);
}

// The vehicle gone (no heartbeat for vehicle_lost_s): the run stops, neutral then the disarm.
TEST(LiveSupervisor, ALostVehicleStopsTheRun) {
  LiveSupervisor s;
  s.start(0.0);
  LiveReadings gone = healthy(10.0);
  gone.last_heartbeat_s = 4.9;
  const LiveDecision d = s.update(gone);
  EXPECT_FALSE(d.drive);
  EXPECT_EQ(d.reason, LiveReason::VehicleLost);
  EXPECT_TRUE(s.update(healthy(10.2)).disarm);
  EXPECT_EQ(s.state(), LiveState::Stopped);
}

// Held for a close wall: back off while the clearance is within the margin past the watchdog's, for
// back_off_s at most, then neutral; only that watchdog backs off; the push points from wall to hull.
TEST(LiveSupervisor, AWallTooCloseBacksOffUntilTheMarginThenHolds) {
  LiveSupervisor s;  // clearance 5 mm, margin 10 mm
  s.start(0.0);
  s.update(healthy(0.5));
  LiveReadings close = healthy(1.0);
  close.wall_clearance_m = 0.002;
  LiveDecision d = s.update(close);
  EXPECT_EQ(d.reason, LiveReason::WallClose);
  EXPECT_FALSE(d.drive);
  EXPECT_TRUE(d.back_off);
  close.wall_clearance_m = 0.012;  // past the watchdog, within the margin
  close.t_s = 1.2;
  EXPECT_TRUE(s.update(close).back_off);
  close.wall_clearance_m = 0.016;
  d = s.update(close);
  EXPECT_FALSE(d.back_off);
  EXPECT_EQ(d.state, LiveState::Holding);
  close.wall_clearance_m = 0.002;
  close.t_s = 1.6;  // back_off_s (0.5 s) after the trip: neutral however close
  EXPECT_FALSE(s.update(close).back_off);
  LiveSupervisor other;
  other.start(0.0);
  LiveReadings silent = healthy(5.0);
  silent.last_ping1d_s = 3.0;
  silent.wall_clearance_m = 0.001;
  EXPECT_FALSE(other.update(silent).back_off) << "a silent Ping1D holds neutral";
  const CentringCommand c = back_off_command(0.2, 0.0, 0.15);  // wall to starboard
  EXPECT_DOUBLE_EQ(c.sway, -0.15);
  EXPECT_DOUBLE_EQ(c.heave, 0.0);
  EXPECT_DOUBLE_EQ(c.surge, 0.0);
  const CentringCommand below = back_off_command(0.0, -0.2, 0.15);  // wall below: up
  EXPECT_DOUBLE_EQ(below.heave, 0.15);
}

TEST(LiveSupervisor, LowConfidenceTripsAfterItsGrace) {
  LiveSupervisor s;
  s.start(0.0);
  auto unsure = [](double t) {
    LiveReadings r = healthy(t);
    r.confidence = 0.05;
    return r;
  };
  EXPECT_TRUE(s.update(unsure(1.0)).drive);
  EXPECT_TRUE(s.update(unsure(1.9)).drive);
  EXPECT_EQ(s.update(unsure(2.1)).reason, LiveReason::LowConfidence);
}

TEST(LiveSupervisor, NoEstimateYetIsNotALowConfidence) {
  LiveSupervisor s;
  s.start(0.0);
  for (double t = 0.5; t < 5.0; t += 0.5) {
    LiveReadings r = healthy(t);
    r.confidence.reset();  // a slow first turn: the estimate does not exist yet
    EXPECT_TRUE(s.update(r).drive) << t;
  }
}

TEST(LiveSupervisor, AStopIsNeutralThenOneDisarmAndASecondStopDisarmsAtOnce) {
  LiveSupervisor s;
  s.start(0.0);
  s.update(healthy(1.0));
  s.stop(1.0);
  LiveDecision d = s.update(healthy(1.02));
  EXPECT_FALSE(d.drive);
  EXPECT_FALSE(d.disarm);
  d = s.update(healthy(1.11));
  EXPECT_TRUE(d.disarm);
  EXPECT_EQ(d.state, LiveState::Stopped);
  EXPECT_FALSE(s.update(healthy(1.2)).disarm);  // once

  LiveSupervisor twice;
  twice.start(0.0);
  twice.stop(1.0);
  twice.stop(1.01);
  d = twice.update(healthy(1.02));
  EXPECT_TRUE(d.disarm);
  EXPECT_EQ(d.reason, LiveReason::SecondStop);
}

TEST(LiveSupervisor, TheRunTimeAndDistanceLimitsEndTheRun) {
  LiveSupervisorOptions o;
  o.max_run_s = 10.0;
  o.max_distance_m = 5.0;
  LiveSupervisor timed(o);
  timed.start(0.0);
  EXPECT_EQ(timed.update(healthy(10.5)).state, LiveState::Stopping);
  EXPECT_EQ(timed.reason(), LiveReason::RunTime);
  LiveSupervisor far(o);
  far.start(0.0);
  LiveReadings r = healthy(3.0);
  r.distance_m = 5.5;
  EXPECT_EQ(far.update(r).reason, LiveReason::Distance);
}

TEST(LiveSupervisor, RejectsImpossibleOptions) {
  LiveSupervisorOptions o;
  o.telemetry_timeout_s = 0.0;
  EXPECT_FALSE(validate(o).empty());
  EXPECT_THROW(LiveSupervisor{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::core
