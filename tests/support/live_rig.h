#pragma once
// pipescan-live's loop and the emulator on one simulated clock over real loopback links (UDP, the
// emulator's ptys, its Ethernet discovery): a world from datasets/worlds/, the live loop connected
// to whatever the emulator offers, and the true centring error counted after a settling time.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <thread>

#include "pipescan/pipeline/live_loop.h"
#include "pipescan/sim/emulator/emulator.h"
#include "pipescan/sim/emulator/world_config.h"
#include "pipescan/sim/simulation.h"

namespace pipescan::test {

using pipeline::LiveLoop;
using pipeline::LiveOptions;

inline constexpr double kTick_s = 0.005;
inline constexpr int kSerialWait_ms = 20;  // at most, for a pty's bytes to reach the reader

inline sim::EmulatorOptions world(const char* name, int seed) {
  auto o =
      sim::load_emulator_options(std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "worlds" / name);
  EXPECT_TRUE(o) << io::to_string(o.error());
  o->seed = seed;
  o->ports.mavlink = o->ports.ping360 = o->ports.ping1d = 0;
  return *o;
}

// The live loop's links to whatever the emulator offers: UDP ports, ptys, Ethernet discovery.
inline void connect(const sim::Emulator& emu, LiveOptions& o) {
  o.mavlink = "udpout:" + io::to_string(emu.mavlink_endpoint());
  const auto path360 = emu.ping360_serial_path(), path1d = emu.ping1d_serial_path();
  o.ping360 = path360 ? "serial:" + *path360 : "udpout:" + io::to_string(emu.ping360_endpoint());
  o.ping1d = path1d ? "serial:" + *path1d : "udpout:" + io::to_string(emu.ping1d_endpoint());
  if (const auto d = emu.discovery_endpoint()) {
    o.ping360 = std::string(pipeline::kDiscover);
    o.ping360_discovery.broadcast = io::to_string(*d);
    o.ping360_discovery.sonar_port = emu.ping360_endpoint().port;
  }
}

// What `blocking` returns, with the emulator answering meanwhile (discovery waits for its reply).
template <class F>
auto beside(sim::Emulator& emu, F blocking) {
  std::atomic<bool> done{false};
  std::thread answer([&] {
    while (!done.load()) {
      io::wait_readable(emu.fds(), std::chrono::milliseconds(5));
      emu.receive(0.0);
    }
  });
  auto result = blocking();
  done.store(true);
  answer.join();
  return result;
}

inline io::Result<std::unique_ptr<LiveLoop>> create_beside(sim::Emulator& emu, const LiveOptions& o) {
  return beside(emu, [&] { return LiveLoop::create(o); });
}

// The emulator and the live loop, stepped together; the error is the true centring error.
struct Rig {
  std::unique_ptr<sim::Emulator> emu;
  std::unique_ptr<LiveLoop> live;
  double t = 0.0, start_station = 0.0, sum_sq = 0.0, sum_sq_x = 0.0, sum_sq_z = 0.0, max_error = 0.0;
  Eigen::Vector2d offset = Eigen::Vector2d::Zero();  // the true centre offset at the last step
  std::size_t samples = 0, contacts_at_start = 0;

  // The live loop armed, connected to the emulator of world w, then tweaked.
  explicit Rig(const sim::EmulatorOptions& w, const std::function<void(LiveOptions&)>& tweak = {})
      : Rig(std::move(*sim::Emulator::create(w)), tweak) {}
  Rig(std::unique_ptr<sim::Emulator> e, const std::function<void(LiveOptions&)>& tweak) : emu(std::move(e)) {
    LiveOptions o;
    connect(*emu, o);
    o.arm = true;
    o.estimator.radius_m = emu->options().pipe.radius_m;
    if (tweak) tweak(o);
    auto l = create_beside(*emu, o);
    if (!l) throw std::runtime_error(io::to_string(l.error()));
    live = std::move(*l);
    start_station = emu->world().station_m();
    live->start(t);
  }
  // One tick of both; false while settling (the error counts after settle_s).
  bool step(double settle_s = 10.0) {
    emu->receive(t);
    live->poll(t);
    t += kTick_s;
    const std::uint64_t written = emu->stats().serial_writes;
    emu->advance_to(t);
    if (emu->stats().serial_writes != written) await_serial();
    if (t < settle_s) {
      contacts_at_start = emu->world().contacts().size();
      return false;
    }
    offset = sim::centre_offset_body_m(emu->pipe(), emu->world().pose());
    const double e = offset.norm();
    sum_sq += e * e;
    sum_sq_x += offset.x() * offset.x();
    sum_sq_z += offset.y() * offset.y();
    max_error = std::max(max_error, e);
    ++samples;
    return true;
  }
  void run_until(const std::function<bool()>& done, double limit_s) {
    while (!done() && t < limit_s) step();
  }
  double distance() const { return emu->world().station_m() - start_station; }
  double rmse() const { return root_mean(sum_sq); }
  double rmse_x() const { return root_mean(sum_sq_x); }
  double rmse_z() const { return root_mean(sum_sq_z); }
  double root_mean(double sum) const { return samples ? std::sqrt(sum / static_cast<double>(samples)) : 0.0; }
  std::size_t contacts() const { return emu->world().contacts().size() - contacts_at_start; }
  // A pty hands its bytes to the reader a moment later (a kernel worker): wait for them, as a real
  // clock would, before the next tick takes what arrived.
  void await_serial() {
    const auto fds = live->fds();
    const std::array<int, 2> serial{live->status().ping360_link.starts_with("serial:") ? fds[1] : -1,
                                    live->status().ping1d_link.starts_with("serial:") ? fds[2] : -1};
    io::wait_readable(serial, std::chrono::milliseconds(kSerialWait_ms));
  }
  // ArduSub's channels at neutral: nothing drives the thrusters but its own hold loops.
  bool sticks_neutral() const {
    const auto& rc = emu->autopilot().rc_us();
    return rc[2] == 1500 && rc[4] == 1500 && rc[5] == 1500;
  }
};

}  // namespace pipescan::test
