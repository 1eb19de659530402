// Tests of the scenario runner: event order and counts, determinism, buffer reuse, truth.
#include "pipescan/sim/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <variant>

namespace pipescan::sim {
namespace {

SimulationOptions short_run() {
  SimulationOptions o;
  o.duration_s = 4.0;
  return o;
}

double time_of(const SimEvent& e) {
  return std::visit([](const auto& ev) { return ev.t_s; }, e);
}

TEST(Simulation, EventsComeInTimeOrderWithTheConfiguredRates) {
  Simulation sim(short_run());
  std::size_t n360 = 0, n1d = 0, nnav = 0;
  double last = -1.0;
  while (auto e = sim.next()) {
    EXPECT_GE(time_of(*e), last);
    last = time_of(*e);
    if (std::holds_alternative<Ping360Event>(*e)) ++n360;
    if (std::holds_alternative<Ping1dEvent>(*e)) ++n1d;
    if (std::holds_alternative<NavEvent>(*e)) ++nnav;
  }
  EXPECT_EQ(n360, 61u);  // 15 Hz over 4 s, both ends included
  EXPECT_EQ(n1d, 121u);
  EXPECT_EQ(nnav, 121u);
  EXPECT_EQ(n360, sim.ping360_count());
  EXPECT_FALSE(sim.next());
}

TEST(Simulation, Ping360EventsCarryDeviceFieldsAndReuseOneBuffer) {
  Simulation sim(short_run());
  const std::uint8_t* buffer = nullptr;
  int pings = 0;
  while (auto e = sim.next()) {
    const auto* p = std::get_if<Ping360Event>(&*e);
    if (!p) continue;
    EXPECT_EQ(p->device.number_of_samples, 666);
    EXPECT_EQ(p->device.sample_period, 80);
    EXPECT_EQ(p->device.transmit_duration, 5);
    EXPECT_EQ(p->device.transmit_frequency, 750);
    EXPECT_EQ(p->device.data.size(), 666u);
    EXPECT_EQ(p->device.angle, (p->index * 10) % 400);
    EXPECT_EQ(p->profile.intensity.data(), p->device.data.data());
    EXPECT_NEAR(p->profile.range_step_m(), 0.0015, 1e-12);
    if (!buffer) buffer = p->device.data.data();
    EXPECT_EQ(p->device.data.data(), buffer) << "ping " << p->index;
    ASSERT_TRUE(p->truth.wall_range_m);
    // Inside a 0.23 m pipe with the vehicle within 8 cm of the axis.
    EXPECT_GT(*p->truth.wall_range_m, 0.23 - 0.08 - 0.02);
    EXPECT_LT(*p->truth.wall_range_m, 0.23 + 0.08 + 0.02);
    EXPECT_LE(p->centre_body_m.norm(), 0.081);
    ++pings;
  }
  EXPECT_EQ(pings, 61);
}

TEST(Simulation, SameOptionsGiveIdenticalEventsAndResetReplaysThem) {
  Simulation a(short_run()), b(short_run());
  std::vector<std::vector<std::uint8_t>> first;
  while (true) {
    auto ea = a.next();
    auto eb = b.next();
    ASSERT_EQ(ea.has_value(), eb.has_value());
    if (!ea) break;
    ASSERT_EQ(ea->index(), eb->index());
    if (const auto* pa = std::get_if<Ping360Event>(&*ea)) {
      const auto& pb = std::get<Ping360Event>(*eb);
      const std::vector<std::uint8_t> va(pa->device.data.begin(), pa->device.data.end());
      EXPECT_EQ(va, std::vector<std::uint8_t>(pb.device.data.begin(), pb.device.data.end()));
      first.push_back(va);
    }
    if (const auto* na = std::get_if<NavEvent>(&*ea)) {
      EXPECT_EQ(na->sample.depth_m, std::get<NavEvent>(*eb).sample.depth_m);
    }
  }
  a.reset();
  std::size_t k = 0;
  while (auto e = a.next()) {
    if (const auto* p = std::get_if<Ping360Event>(&*e)) {
      ASSERT_LT(k, first.size());
      EXPECT_EQ(std::vector<std::uint8_t>(p->device.data.begin(), p->device.data.end()), first[k++]);
    }
  }
  EXPECT_EQ(k, first.size());
}

TEST(Simulation, DifferentSeedsGiveDifferentRuns) {
  SimulationOptions o = short_run();
  Simulation a(o);
  o.seed = 2;
  Simulation b(o);
  auto ea = a.next(), eb = b.next();
  ASSERT_TRUE(ea && eb);
  const auto& pa = std::get<Ping360Event>(*ea);
  const auto& pb = std::get<Ping360Event>(*eb);
  EXPECT_NE(pa.pose.position_world_m.x(), pb.pose.position_world_m.x());
}

TEST(Simulation, Ping1dMeasuresTheBottomAndNavTheDepth) {
  SimulationOptions o = short_run();
  o.ping1d.zero_confidence_rate = 0.0;
  Simulation sim(o);
  int readings = 0, navs = 0;
  while (auto e = sim.next()) {
    if (const auto* r = std::get_if<Ping1dEvent>(&*e)) {
      ASSERT_TRUE(r->truth.range_m);
      EXPECT_NEAR(r->device.distance.distance * 1e-3, *r->truth.range_m, 0.02);
      EXPECT_GE(r->device.distance.confidence, 90);
      EXPECT_EQ(r->device.profile_data.size(), 200u);
      EXPECT_EQ(r->device.distance.ping_number, r->index);
      ++readings;
    }
    if (const auto* n = std::get_if<NavEvent>(&*e)) {
      EXPECT_NEAR(n->sample.depth_m, 2.0 - n->pose.position_world_m.z(), 0.02);
      EXPECT_NEAR(n->sample.pressure_pa, 101325.0 + 997.0 * 9.80665 * n->sample.depth_m, 1e-6);
      ++navs;
    }
  }
  EXPECT_EQ(readings, 121);
  EXPECT_EQ(navs, 121);
}

TEST(Simulation, InvalidOptionsThrowNamingTheField) {
  SimulationOptions o;
  o.ping360.step_grad = 0;
  const auto errors = validate(o);
  ASSERT_FALSE(errors.empty());
  EXPECT_EQ(errors[0], "Ping360Options::step_grad = 0: must be in [1, 200]");
  EXPECT_THROW(Simulation{o}, std::invalid_argument);
}

}  // namespace
}  // namespace pipescan::sim
