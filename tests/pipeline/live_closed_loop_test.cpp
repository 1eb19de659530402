// pipescan-live's loop against the emulator over loopback UDP (or its ptys as serial ports), both on
// one simulated clock: centred traversals of the closed-loop world, each watchdog bringing the thrust
// to neutral within 200 ms of its fault, the operator's stop (neutral, then disarmed), a dry run that
// drives nothing, the sonars on serial lines, the Ping360 found by Ethernet discovery.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <thread>

#include "live_rig.h"
#include "pipescan/io/transport/serial_port.h"

namespace pipescan::pipeline {
namespace {

using test::connect;
using test::create_beside;
using test::Rig;
using test::world;

TEST(LiveClosedLoop, CentresThroughTheDeformedBentPipeInACurrent) {
  for (int seed : {1, 2, 3}) {
    // No operator is there to resume a held run: the wall watchdog is off, contacts are counted instead.
    Rig rig(world("deformed_bend_flow.toml", seed),
            [](LiveOptions& o) { o.supervisor.wall_clearance_m = 0.0; });
    rig.run_until([&] { return rig.distance() >= 20.0; }, 200.0);
    std::printf("seed %d: %.1f m in %.1f s, centring RMSE %.1f mm, max %.1f mm, %zu steps in contact\n", seed,
                rig.distance(), rig.t, 1000 * rig.rmse(), 1000 * rig.max_error, rig.contacts());
    EXPECT_GE(rig.distance(), 20.0) << "seed " << seed;
    EXPECT_LE(rig.rmse(), 0.02) << "seed " << seed;
  }
}

TEST(LiveClosedLoop, EachWatchdogBringsTheThrustToNeutralWithin200ms) {
  struct Case {
    const char* fault;
    double timeout_s;
    core::LiveReason reason;
  };
  for (const Case& c :
       {Case{"dropout:ping360,start=12", 1.0, core::LiveReason::Ping360Silent},
        Case{"dropout:ping1d,start=12", 1.0, core::LiveReason::Ping1dSilent},
        Case{"delay:mavlink,start=12,delay_ms=3000", 0.5, core::LiveReason::TelemetrySilent}}) {
    sim::EmulatorOptions w = world("straight.toml", 1);
    w.faults = {*sim::parse_fault(c.fault)};
    Rig rig(w, [](LiveOptions& o) { o.supervisor.wall_clearance_m = 0.0; });
    rig.run_until([&] { return rig.t > 12.0; }, 60.0);
    ASSERT_FALSE(rig.sticks_neutral()) << c.fault << ": not driving before the fault";
    rig.run_until([&] { return rig.sticks_neutral(); }, 25.0);
    ASSERT_TRUE(rig.sticks_neutral()) << c.fault;
    EXPECT_EQ(rig.live->status().decision.reason, c.reason) << c.fault;
    // The fault began at 12 s: the last reading came just before; the timeout ran out after it.
    const double late_s = rig.t - (12.0 + c.timeout_s);
    std::printf("%-40s neutral %.0f ms after the timeout\n", c.fault, 1000 * late_s);
    EXPECT_LE(late_s, 0.2) << c.fault;
    EXPECT_GE(late_s, -0.15) << c.fault << ": tripped before its timeout";
  }
}

// A hold that the operator did not ask for ends by itself once its cause has cleared for 1 s: a 2 s
// Ping360 dropout holds from its 1 s timeout and drives again by itself, the hold under 3 s.
TEST(LiveClosedLoop, AWatchdogHoldEndsByItselfOnceItsCauseClears) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.faults = {*sim::parse_fault("dropout:ping360,start=12,duration=2")};
  Rig rig(w, [](LiveOptions& o) { o.supervisor.wall_clearance_m = 0.0; });
  rig.run_until([&] { return rig.t > 12.0; }, 60.0);
  rig.run_until([&] { return rig.live->status().decision.state == core::LiveState::Holding; }, 20.0);
  EXPECT_EQ(rig.live->status().decision.reason, core::LiveReason::Ping360Silent);
  const double held = rig.t;
  rig.run_until([&] { return rig.live->status().decision.state == core::LiveState::Running; }, 30.0);
  std::printf("dropout 12-14 s: held at %.2f s, driving again at %.2f s\n", held, rig.t);
  EXPECT_EQ(rig.live->status().decision.state, core::LiveState::Running);
  EXPECT_LT(rig.t - held, 3.0) << "a hold nobody asked for lasted 3 s or more";
  rig.run_until([&] { return !rig.sticks_neutral(); }, 30.0);
  EXPECT_FALSE(rig.sticks_neutral());
}

// The vehicle gone (no MAVLink from 12 s): the links say DOWN, and 5 s after the last heartbeat the
// run stops by itself, not at its time limit.
TEST(LiveClosedLoop, ALostVehicleShowsDownAndEndsTheRun) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.faults = {*sim::parse_fault("loss:mavlink,start=12,probability=1")};
  Rig rig(w, [](LiveOptions& o) { o.supervisor.wall_clearance_m = 0.0; });
  rig.run_until([&] { return rig.live->finished(); }, 30.0);
  std::printf("vehicle silent from 12 s: run ended at %.2f s\n", rig.t);
  EXPECT_TRUE(rig.live->finished());
  EXPECT_EQ(rig.live->status().decision.reason, core::LiveReason::VehicleLost);
  EXPECT_FALSE(rig.live->status().mavlink_up);
  EXPECT_LT(rig.t, 12.0 + 5.0 + 1.5);
}

// Out of the pipe's open end no beam finds a wall: the run stops by itself, not at its time limit.
// It is late: in open water the detector still finds a "wall" in some noise profiles (0.4-0.7 m), so
// the 5 s without one come 4 m past the end (measured: past the end at 16.7 s, stopped at 43 s).
TEST(LiveClosedLoop, StopsByItselfOutOfThePipesEnd) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.pipe.length_m = 8.0;
  w.pipe.open_far_end = true;
  Rig rig(w, [](LiveOptions& o) { o.supervisor.wall_clearance_m = 0.0; });
  double end_s = -1.0;
  rig.run_until(
      [&] {
        if (end_s < 0.0 && rig.emu->world().station_m() > 8.0) end_s = rig.t;
        return rig.live->finished();
      },
      120.0);
  const double station = rig.emu->world().station_m();
  std::printf("an 8 m pipe with an open end: past it at %.1f s, stopped at %.1f s at station %.2f m\n", end_s,
              rig.t, station);
  EXPECT_TRUE(rig.live->finished());
  EXPECT_EQ(rig.live->status().decision.reason, core::LiveReason::NoWallAnywhere);
  EXPECT_GT(station, 8.0);
  EXPECT_LT(station, 8.0 + 6.0) << "drove on long past the end";
  EXPECT_LT(rig.t, 60.0);
}

// A blind Ping360 still answers: its profiles have no wall, and 1.5 s after the last range the
// vehicle is neutral (the first_return track coasts on noise in its gate for a second or so first).
TEST(LiveClosedLoop, ABlindSonarGoesToNeutralWithin200msOfItsLastWallRange) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.faults = {*sim::parse_fault("blind:ping360,start=12")};
  Rig rig(w, [](LiveOptions& o) { o.supervisor.wall_clearance_m = 0.0; });
  rig.run_until([&] { return rig.t > 12.0; }, 60.0);
  ASSERT_FALSE(rig.sticks_neutral());
  rig.run_until([&] { return rig.sticks_neutral(); }, 20.0);
  ASSERT_TRUE(rig.sticks_neutral());
  const LiveStatus& s = rig.live->status();
  EXPECT_EQ(s.decision.reason, core::LiveReason::NoWallRange);
  ASSERT_TRUE(s.inputs.last_wall_range_s);
  const double late_s = rig.t - (*s.inputs.last_wall_range_s + 1.5);
  std::printf("blind from 12 s: last wall range at %.2f s, neutral at %.2f s (%.0f ms after the timeout)\n",
              *s.inputs.last_wall_range_s, rig.t, 1000 * late_s);
  EXPECT_LE(late_s, 0.2);
  EXPECT_GE(late_s, -0.05);
  EXPECT_LT(rig.t, 12.0 + 4.0);
}

// A blind Ping360 with the wall-range watchdog out of the way: the estimate's lateral variance grows
// (the Ping1D sees only the floor) until its confidence is below the floor for the grace: neutral.
TEST(LiveClosedLoop, AnEstimateBelowTheConfidenceFloorGoesToNeutralAfterItsGrace) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.faults = {*sim::parse_fault("blind:ping360,start=12")};
  Rig rig(w, [](LiveOptions& o) {
    o.supervisor.wall_clearance_m = 0.0;
    o.supervisor.wall_range_timeout_s = 1000.0;
    o.supervisor.no_wall_stop_s = 2000.0;
  });
  rig.run_until([&] { return rig.t > 12.0; }, 60.0);
  ASSERT_FALSE(rig.sticks_neutral());
  std::optional<double> below_s;
  const double floor = LiveOptions{}.supervisor.confidence_floor,
               grace_s = LiveOptions{}.supervisor.confidence_grace_s;
  rig.run_until(
      [&] {
        const auto c = rig.live->status().inputs.confidence;
        if (!below_s && c && *c < floor) below_s = rig.t;
        return rig.sticks_neutral();
      },
      60.0);
  ASSERT_TRUE(below_s) << "the confidence never fell below the floor";
  ASSERT_TRUE(rig.sticks_neutral());
  EXPECT_EQ(rig.live->status().decision.reason, core::LiveReason::LowConfidence);
  const double late_s = rig.t - (*below_s + grace_s);
  std::printf("blind from 12 s: confidence below %.1f at %.1f s, neutral %.0f ms after the grace\n", floor,
              *below_s, 1000 * late_s);
  EXPECT_LE(late_s, 0.2);
  EXPECT_GE(late_s, -0.05);
}

TEST(LiveClosedLoop, AnOperatorStopIsNeutralThenDisarmedWithin200ms) {
  Rig rig(world("straight.toml", 1), [](LiveOptions& o) { o.supervisor.wall_clearance_m = 0.0; });
  rig.run_until([&] { return rig.t > 8.0; }, 60.0);
  ASSERT_TRUE(rig.emu->autopilot().armed());
  const double stop_s = rig.t;
  rig.live->stop(stop_s);
  rig.run_until([&] { return !rig.emu->autopilot().armed(); }, stop_s + 2.0);
  EXPECT_LE(rig.t - stop_s, 0.2);
  EXPECT_TRUE(rig.live->finished());
}

TEST(LiveClosedLoop, ADryRunComputesEverythingAndSendsNothing) {
  Rig rig(world("straight.toml", 1), [](LiveOptions& o) { o.dry_run = true; });
  rig.run_until([] { return false; }, 6.0);
  EXPECT_FALSE(rig.emu->autopilot().armed());
  EXPECT_TRUE(rig.sticks_neutral());
  EXPECT_GT(rig.live->status().profiles, 30U);  // the sonars were read and the estimate made
  EXPECT_TRUE(rig.live->status().estimate && rig.live->status().estimate->track.output.estimate.initialised);
}

TEST(LiveClosedLoop, RefusesAVehicleWhoseSysidMygcsIsNotOurs) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.autopilot.sysid_mygcs = 254;  // another station drives this vehicle
  Rig rig(w);
  rig.run_until([&] { return rig.live->finished(); }, 10.0);
  EXPECT_TRUE(rig.live->finished());
  EXPECT_EQ(rig.live->status().decision.reason, core::LiveReason::NotOurGcs);
  EXPECT_FALSE(rig.emu->autopilot().armed());
  EXPECT_LT(rig.t, 1.0);  // answered at once: no waiting for a timeout
}

TEST(LiveClosedLoop, StopsWhenNoAutopilotAnswers) {
  auto silent = io::UdpSocket::bind(*io::parse_udp_endpoint("127.0.0.1", 0));  // bound, never answers
  Rig rig(world("straight.toml", 1),
          [&](LiveOptions& o) { o.mavlink = "udpout:" + io::to_string(silent->local()); });
  rig.run_until([&] { return rig.live->finished(); }, 10.0);
  EXPECT_TRUE(rig.live->finished());
  EXPECT_EQ(rig.live->status().decision.reason, core::LiveReason::NoVehicle);
  EXPECT_LT(rig.t, 4.0);  // 0.5 s of neutral sticks, then 3 s of asking for SYSID_MYGCS
}

TEST(LiveClosedLoop, NeverArmsWithoutBeingAsked) {
  Rig rig(world("straight.toml", 1), [](LiveOptions& o) { o.arm = false; });
  rig.run_until([] { return false; }, 4.0);
  EXPECT_FALSE(rig.emu->autopilot().armed());
}

}  // namespace
}  // namespace pipescan::pipeline

namespace pipescan::pipeline {
namespace {

// A wall too close: the vehicle is pushed away from it, towards the true centre, for at most
// back_off_s, then holds neutral. A touchy clearance (15 mm) trips while it swims, without a fault.
TEST(LiveClosedLoop, AWallTooCloseBacksAwayThenHoldsNeutral) {
  Rig rig(world("straight.toml", 1), [](LiveOptions& o) { o.supervisor.wall_clearance_m = 0.015; });
  rig.run_until([&] { return rig.live->status().decision.back_off; }, 60.0);
  ASSERT_EQ(rig.live->status().decision.reason, core::LiveReason::WallClose);
  ASSERT_TRUE(rig.live->status().decision.back_off);
  const double trip_s = rig.t;
  rig.run_until([&] { return rig.live->status().backing_off; }, trip_s + 0.2);  // the next command cycle
  ASSERT_TRUE(rig.live->status().backing_off);
  const auto& c = rig.live->status().command;
  const Eigen::Vector2d push(c.sway, c.heave);
  // The true pipe centre seen from the vehicle (body section): where the push should point.
  const Eigen::Vector2d centre = sim::centre_offset_body_m(rig.emu->pipe(), rig.emu->world().pose());
  std::printf(
      "wall close at %.1f s, %.1f mm off the axis: push (%.2f, %.2f), %.0f deg from the centre's "
      "direction\n",
      trip_s, 1000 * centre.norm(), push.x(), push.y(),
      std::acos(push.normalized().dot(centre.normalized())) * 180 / M_PI);
  EXPECT_NEAR(push.norm(), 0.15, 1e-9);
  // Within 90 degrees of the centre: the step shortens the distance to the axis (a push straight
  // away from a corner-near wall point need not aim at the axis itself).
  EXPECT_GT(push.normalized().dot(centre.normalized()), 0.0) << "pushed towards the wall";
  rig.run_until([&] { return !rig.live->status().decision.back_off; }, trip_s + 2.0);
  EXPECT_LE(rig.t - trip_s, 0.5 + 0.06);
  rig.run_until([&] { return rig.sticks_neutral(); }, rig.t + 0.2);
  EXPECT_TRUE(rig.sticks_neutral());
  EXPECT_EQ(rig.live->status().decision.state, core::LiveState::Holding);
}

TEST(LiveClosedLoop, CentresWithBothSonarsOnSerialLines) {
  sim::EmulatorOptions w = world("deformed_bend_flow.toml", 3);
  w.ports.ping360_pty = w.ports.ping1d_pty = true;
  w.ports.serial_baud = 115200;  // a Ping360 profile of 690 bytes takes 60 ms on the line
  Rig rig(w);
  EXPECT_EQ(rig.live->status().ping360_link, "serial:" + *rig.emu->ping360_serial_path() + ":115200");
  rig.run_until([&] { return rig.distance() >= 6.0; }, 60.0);
  EXPECT_GE(rig.distance(), 6.0) << "at " << rig.t << " s";
  EXPECT_LE(rig.rmse(), 0.02);
  const LiveStatus& s = rig.live->status();
  std::printf("serial at 115200: %zu profiles, %zu readings in %.1f s; RMSE %.1f mm\n", s.profiles,
              s.readings, rig.t, 1000 * rig.rmse());
  EXPECT_GT(static_cast<double>(s.profiles), 8.0 * rig.t);  // auto-transmit's ~10.6 a second fit the line
  EXPECT_GT(static_cast<double>(s.readings), 10.0 * rig.t);
}

// The Ping360's USB adapter pulled for 2 s and plugged back as another pty, behind the same udev-style
// link: the watchdog holds neutral, the port opens the link again, the sweep restarts.
TEST(LiveClosedLoop, ASerialSonarUnpluggedComesBackBehindItsLink) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.ports.ping360_pty = true;
  w.faults = {*sim::parse_fault("unplug:ping360,start=12,duration=2")};
  auto emu = std::move(*sim::Emulator::create(w));
  const auto dir = std::filesystem::temp_directory_path() / ("pipescan_unplug_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto link = dir / "ttyPING360";
  // udev's part: the link goes with the device and comes back pointing at its new node.
  auto point_link = [&](const sim::Emulator& e) {
    const auto path = e.ping360_serial_path();
    std::error_code ec;
    if (path && std::filesystem::is_symlink(link, ec) && std::filesystem::read_symlink(link, ec) == *path)
      return;
    std::filesystem::remove(link, ec);
    if (path) std::filesystem::create_symlink(*path, link);
  };
  point_link(*emu);
  const std::optional<std::string> test_path = emu->ping360_serial_path();
  Rig rig(std::move(emu), [&](LiveOptions& o) {
    o.ping360 = "serial:" + link.string();
    o.supervisor.wall_clearance_m = 0.0;
  });
  rig.run_until([&] { return rig.t > 12.0; }, 60.0);
  ASSERT_FALSE(rig.sticks_neutral());
  const std::size_t before = rig.live->status().profiles;
  rig.run_until(
      [&] {
        point_link(*rig.emu);
        return rig.sticks_neutral();
      },
      14.0);
  EXPECT_TRUE(rig.sticks_neutral());
  EXPECT_EQ(rig.live->status().decision.reason, core::LiveReason::Ping360Silent);
  EXPECT_FALSE(rig.live->status().ping360_up) << "the hang-up is seen (the fault lasts to 14 s)";
  EXPECT_TRUE(rig.live->status().ping1d_up);
  const std::string old_path = *test_path;
  auto squatter = io::PtyMaster::open();  // takes the freed pty: the sonar comes back at another path
  ASSERT_TRUE(squatter);
  EXPECT_LE(rig.t, 12.0 + 1.0 + 0.2) << "neutral within 200 ms of the watchdog's 1 s";
  while (rig.t < 20.0) {
    point_link(*rig.emu);  // udev's part: the link follows the device
    rig.step();
  }
  const std::size_t after = rig.live->status().profiles;
  std::printf("unplugged at 12 s for 2 s: %zu profiles before, %zu by 20 s\n", before, after);
  EXPECT_GT(after, before + 40) << "the sweep restarted on the new pty";
  EXPECT_NE(*rig.emu->ping360_serial_path(), old_path) << "the link was moved to another pty";
  EXPECT_TRUE(rig.live->status().ping360_up);
  std::filesystem::remove_all(dir);
}

TEST(LiveClosedLoop, FindsAnEthernetPing360ByDiscovery) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.ports.ping360_discovery = true;
  w.ports.discovery = 0;
  Rig rig(w);
  EXPECT_EQ(rig.live->status().ping360_link, "udpout:" + io::to_string(rig.emu->ping360_endpoint()));
  rig.run_until([&] { return rig.live->status().profiles >= 40; }, 20.0);
  EXPECT_GE(rig.live->status().profiles, 40U);
}

// Bound to every interface, the emulated sonar answers with the address the asker reaches it by.
TEST(LiveClosedLoop, ADiscoveryAnsweredOnEveryInterfaceNamesAReachableAddress) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.ports.bind_address = "0.0.0.0";
  w.ports.ping360_discovery = true;
  w.ports.discovery = 0;
  auto emu = std::move(*sim::Emulator::create(w));
  io::Ping360DiscoveryOptions d;
  d.broadcast = "127.0.0.1:" + std::to_string(emu->discovery_endpoint()->port);
  d.sonar_port = emu->ping360_endpoint().port;
  auto found = test::beside(*emu, [&] { return io::discover_ping360(d); });
  ASSERT_TRUE(found) << found.error().what;
  EXPECT_EQ(io::to_string(found->endpoint), "127.0.0.1:" + std::to_string(d.sonar_port));
}

TEST(LiveClosedLoop, ADiscoveryNobodyAnswersNamesWhereItAsked) {
  sim::EmulatorOptions w = world("straight.toml", 1);
  w.ports.ping360_discovery = true;
  w.ports.discovery = 0;
  w.faults = {*sim::parse_fault("dropout:ping360,start=0")};  // a dead sonar answers nothing
  auto emu = std::move(*sim::Emulator::create(w));
  LiveOptions o;
  connect(*emu, o);
  o.ping360_discovery.timeout_s = 0.5;
  auto live = create_beside(*emu, o);
  ASSERT_FALSE(live);
  EXPECT_NE(live.error().what.find("no Ping360 answered"), std::string::npos) << live.error().what;
  EXPECT_NE(live.error().what.find(o.ping360_discovery.broadcast), std::string::npos) << live.error().what;
}

}  // namespace
}  // namespace pipescan::pipeline
