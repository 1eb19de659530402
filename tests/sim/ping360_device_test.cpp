// The Ping360 as a device: per-ping timing against the public recordings (a 400-grad sweep at each
// recording's own settings, asked for one ping at a time as Ping Viewer does), auto_transmit's
// sweep orders (a full turn one way, a narrow sector back and forth), requests and nacks.
#include "pipescan/sim/devices/ping360_device.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::sim {
namespace {

namespace ping = io::ping;
const std::filesystem::path kData = std::filesystem::path(PIPESCAN_SHARED_DIR) / "datasets" / "public";

struct Settings {
  std::uint16_t period = 0, samples = 0, duration = 0;
  auto operator<=>(const Settings&) const = default;
};

// A recording's most used settings and its mean interval between one-grad steps with them.
struct MeasuredSweep {
  Settings settings;
  std::size_t steps = 0;
  double mean_interval_s = 0.0;
};

MeasuredSweep measure(const std::filesystem::path& file) {
  auto reader = io::pingviewer::LogReader::open(file);
  EXPECT_TRUE(reader) << file;
  std::map<Settings, std::pair<std::size_t, double>> sums;
  std::optional<std::pair<double, ping::Ping360DeviceData>> last;
  while (auto m = (*reader)->next()) {
    if (!*m) continue;
    const auto* d = std::get_if<ping::Ping360DeviceData>(&(*m)->message);
    if (!d) continue;
    if (last) {
      const auto& [t0, p] = *last;
      const int step = (d->angle - p.angle + 400) % 400;
      const double dt = (*m)->t_s - t0;
      if ((step == 1 || step == 399) && dt > 0.0 && dt < 1.0 && p.sample_period == d->sample_period &&
          p.number_of_samples == d->number_of_samples) {
        auto& [n, total] = sums[{d->sample_period, d->number_of_samples, d->transmit_duration}];
        ++n;
        total += dt;
      }
    }
    last.emplace((*m)->t_s, *d);
    last->second.data = {};
  }
  MeasuredSweep best;
  for (const auto& [s, sum] : sums)
    if (sum.first > best.steps) best = {s, sum.first, sum.second / sum.first};
  return best;
}

// 400 pings one grad apart, each asked for when the last arrived; the time they take.
double emulated_sweep_s(const Settings& s) {
  Ping360Device device({}, 1500.0, 1);
  const PipeModel pipe({});
  VehiclePose pose;
  pose.position_world_m = {0.0, 5.0, 0.0};
  std::vector<DeviceReply> out;
  std::vector<Ping360Ping> pings;
  double t = 0.0, first = 0.0;
  for (int i = 0; i <= 400; ++i) {
    ping::Ping360Transducer request;
    request.angle = static_cast<std::uint16_t>(i % 400);
    request.sample_period = s.period;
    request.number_of_samples = s.samples;
    request.transmit_duration = s.duration;
    request.transmit_frequency = 750;
    device.receive(request, t);
    out.clear();
    device.advance(device.next_event_s(), pipe, pose, out, pings);
    EXPECT_EQ(out.size(), 1U);
    t = out.back().t_s;
    if (i == 0) first = t;
  }
  return t - first;
}

TEST(Ping360Device, A400GradSweepTakesTheTimeThePublicRecordingsShow) {
  std::vector<double> errors;
  double measured_total = 0.0, emulated_total = 0.0;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(kData)) {
    if (entry.path().extension() != ".bin") continue;
    const MeasuredSweep m = measure(entry.path());
    if (m.steps < 100) continue;
    const double measured = 400.0 * m.mean_interval_s, emulated = emulated_sweep_s(m.settings);
    errors.push_back(emulated / measured - 1.0);
    measured_total += measured;
    emulated_total += emulated;
    std::printf("%-34s period %5d x %4d samples: recorded %6.2f s, emulated %6.2f s (%+.0f %%)\n",
                entry.path().filename().string().c_str(), m.settings.period, m.settings.samples, measured,
                emulated, 100.0 * errors.back());
  }
  ASSERT_GE(errors.size(), 8U) << "the public recordings are missing";
  std::vector<double> magnitudes;
  for (double e : errors) magnitudes.push_back(std::abs(e));
  std::sort(magnitudes.begin(), magnitudes.end());
  EXPECT_LE(std::abs(emulated_total / measured_total - 1.0), 0.10);  // all sweeps together
  EXPECT_LE(magnitudes[magnitudes.size() / 2], 0.10);                // the typical recording
  EXPECT_LE(magnitudes.back(), 0.20);  // the hosts behind the logs differ by that much themselves
}

std::vector<int> auto_angles(int start, int stop, int steps, int pings) {
  Ping360Device device({}, 1500.0, 1);
  const PipeModel pipe({});
  VehiclePose pose;
  ping::Ping360AutoTransmit a;
  a.start_angle = static_cast<std::uint16_t>(start);
  a.stop_angle = static_cast<std::uint16_t>(stop);
  a.num_steps = static_cast<std::uint8_t>(steps);
  a.sample_period = 80;
  a.number_of_samples = 200;
  device.receive(a, 0.0);
  std::vector<DeviceReply> out;
  std::vector<Ping360Ping> done;
  while (static_cast<int>(done.size()) < pings) device.advance(device.next_event_s(), pipe, pose, out, done);
  std::vector<int> angles;
  for (const auto& p : done) angles.push_back(p.angle_grad);
  return angles;
}

TEST(Ping360Device, AutoTransmitGoesRoundAFullTurnAndSweepsANarrowSectorBackAndForth) {
  const auto turn = auto_angles(0, 399, 10, 45);
  for (int i = 0; i < 45; ++i) EXPECT_EQ(turn[i], (10 * i) % 400);
  const auto sector = auto_angles(100, 140, 10, 10);
  EXPECT_EQ(sector, (std::vector<int>{100, 110, 120, 130, 140, 130, 120, 110, 100, 110}));
  // 150 gradians is still under half a turn: back and forth (it used to go round from a quarter turn).
  const auto wider = auto_angles(100, 250, 10, 18);
  EXPECT_EQ(wider[15], 250);
  EXPECT_EQ(wider[16], 240);
  // Over half a turn: one way, wrapping to the sector's start.
  const auto most = auto_angles(0, 299, 10, 32);
  EXPECT_EQ(most[30], 0);
}

TEST(Ping360Device, AnswersRequestsItKnowsAndNacksTheRest) {
  Ping360Device device({}, 1500.0, 1);
  const PipeModel pipe({});
  VehiclePose pose;
  device.receive(ping::GeneralRequest{ping::id::kDeviceInformation}, 0.0);
  device.receive(ping::GeneralRequest{ping::id::kProtocolVersion}, 0.0);
  device.receive(ping::GeneralRequest{ping::id::kPing1dDistance}, 0.0);
  device.receive(ping::Ping1dSetRange{0, 1000}, 0.0);
  device.receive(ping::GeneralRequest{ping::id::kPing360DeviceData}, 0.0);  // before any ping
  std::vector<DeviceReply> out;
  std::vector<Ping360Ping> pings;
  device.advance(0.01, pipe, pose, out, pings);
  ASSERT_EQ(out.size(), 5U);
  std::vector<std::uint16_t> ids;
  for (const auto& r : out) ids.push_back(static_cast<std::uint16_t>(r.frame[4] | r.frame[5] << 8));
  EXPECT_EQ(ids,
            (std::vector<std::uint16_t>{ping::id::kDeviceInformation, ping::id::kProtocolVersion,
                                        ping::id::kNack, ping::id::kNack, ping::id::kPing360DeviceData}));
  EXPECT_EQ(out[0].frame[8], 2);   // device_type: Ping360
  EXPECT_EQ(out[0].frame[9], 67);  // device_revision, as real Ping360s report it
  EXPECT_GE(out[0].frame[10], 3);  // firmware >= 3.3: auto_transmit is there
  // The settings in force, no samples: what brping's initialize() learns them from.
  const ping::FrameView view{
      ping::id::kPing360DeviceData, 2, 0,
      std::span(out[4].frame).subspan(ping::kHeaderSize, out[4].frame.size() - ping::kFrameOverhead)};
  const auto settings = ping::decode(view);
  ASSERT_TRUE(settings);
  const auto& d = std::get<ping::Ping360DeviceData>(*settings);
  EXPECT_GT(d.number_of_samples, 0);
  EXPECT_TRUE(d.data.empty());
}

TEST(Ping360Device, AFrozenDeviceRepeatsItsLastProfileAtEveryAngle) {
  Ping360Device device({}, 1500.0, 1);
  const PipeModel pipe({});
  VehiclePose pose;
  pose.position_world_m = {0.05, 5.0, 0.0};  // off centre: each angle sees another range
  std::vector<DeviceReply> out;
  std::vector<Ping360Ping> pings;
  auto ping_at = [&](std::uint16_t angle) {
    ping::Ping360Transducer t;
    t.angle = angle;
    t.number_of_samples = 600;
    t.sample_period = 80;
    device.receive(t, device.next_event_s() < 1e9 ? device.next_event_s() : 0.0);
    out.clear();
    while (out.empty()) device.advance(device.next_event_s(), pipe, pose, out, pings);
    return out.back().frame;
  };
  const auto a = ping_at(100);
  device.set_frozen(true);
  const auto b = ping_at(300);
  EXPECT_TRUE(std::equal(a.begin() + 24, a.end() - 2, b.begin() + 24));  // same samples
  device.set_frozen(false);
  const auto c = ping_at(300);
  EXPECT_FALSE(std::equal(a.begin() + 24, a.end() - 2, c.begin() + 24));
}

}  // namespace
}  // namespace pipescan::sim
