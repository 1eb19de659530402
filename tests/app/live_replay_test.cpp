// `pipescan track` on a pipescan-live recording reproduces the estimates the live loop acted on: the
// same pipeline, the telemetry taken causally ([track] causal = true), the logs' millisecond times.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pipescan/pipeline/live_loop.h"
#include "pipescan/pipeline/live_recorder.h"
#include "pipescan/sim/emulator/emulator.h"
#include "pipescan_process.h"

namespace pipescan::test {
namespace {

std::vector<std::vector<std::string>> read_csv(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::vector<std::vector<std::string>> rows;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::stringstream s(line);
    for (std::string cell; std::getline(s, cell, ',');) cells.push_back(cell);
    rows.push_back(cells);
  }
  return rows;
}

std::size_t column(const std::vector<std::string>& header, const std::string& name) {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return i;
  ADD_FAILURE() << "no column " << name;
  return 0;
}

TEST(LiveReplay, TrackOnTheRecordingGivesTheLiveEstimates) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("pipescan_live_replay_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  sim::EmulatorOptions w;
  w.ports.mavlink = w.ports.ping360 = w.ports.ping1d = 0;
  auto emu = std::move(*sim::Emulator::create(w));
  const double start_unix_s = 1.8e9;
  auto recorder = std::move(*pipeline::LiveRecorder::create({dir / "run", start_unix_s, 0.46, 1500.0}));
  pipeline::LiveOptions o;
  o.mavlink = "udpout:" + io::to_string(emu->mavlink_endpoint());
  o.ping360 = "udpout:" + io::to_string(emu->ping360_endpoint());
  o.ping1d = "udpout:" + io::to_string(emu->ping1d_endpoint());
  o.arm = true;
  auto live = std::move(*pipeline::LiveLoop::create(o, recorder.get()));
  double t = 0.0;
  live->start(t);
  while (t < 15.0) {
    emu->receive(t);
    live->poll(t);
    t += 0.005;
    emu->advance_to(t);
  }
  ASSERT_TRUE(recorder->close());
  std::ofstream(dir / "causal.toml") << "[track]\ncausal = true\n";
  const auto run = dir / "run";
  const auto r =
      run_pipescan("track " + quote((run / "ping360.bin").string()) + " --radius 0.23 --ping1d " +
                   quote((run / "ping1d.bin").string()) + " --telemetry " +
                   quote((run / "telemetry.tlog").string()) + " --start-time 1800000000 --config " +
                   quote((dir / "causal.toml").string()) + " --csv " + quote((dir / "track.csv").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto track = read_csv(dir / "track.csv"), live_rows = read_csv(run / "controller.csv");
  ASSERT_GT(track.size(), 100U);
  const std::size_t tt = column(track[0], "time_s"), tx = column(track[0], "e_x_m"),
                    tz = column(track[0], "e_z_m");
  const std::size_t lt = column(live_rows[0], "time_s"), lx = column(live_rows[0], "e_x_m"),
                    lz = column(live_rows[0], "e_z_m");
  // Each command cycle acted on the newest ping before it: the track row with the greatest time <= it.
  std::size_t compared = 0, k = 1;
  for (std::size_t i = 1; i < live_rows.size(); ++i) {
    if (live_rows[i][lx].empty()) continue;
    const double cycle_s = std::stod(live_rows[i][lt]);
    while (k + 1 < track.size() && std::stod(track[k + 1][tt]) <= cycle_s + 1e-9) ++k;
    // A ping with no estimate (no range yet) has an empty row; the loop holds the one before it.
    if (std::stod(track[k][tt]) > cycle_s || track[k][tx].empty()) continue;
    EXPECT_NEAR(std::stod(live_rows[i][lx]), std::stod(track[k][tx]), 1.5e-5) << "cycle at " << cycle_s;
    EXPECT_NEAR(std::stod(live_rows[i][lz]), std::stod(track[k][tz]), 1.5e-5) << "cycle at " << cycle_s;
    ++compared;
  }
  EXPECT_GT(compared, 200U);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace pipescan::test
