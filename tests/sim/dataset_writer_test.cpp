// Tests of the dataset writer: the logs round-trip through io::pingviewer::LogReader, the truth
// files line up with them, and the same options give byte-identical files.
#include "pipescan/sim/dataset_writer.h"

#include <gtest/gtest.h>

#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <variant>

#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::sim {
namespace {

namespace fs = std::filesystem;

SimulationOptions short_run() {
  SimulationOptions o;
  o.duration_s = 3.0;
  o.pipe.dent.push_back(
      {.station_m = 1.3, .depth_m = 0.04, .axial_width_m = 0.4, .angular_width_rad = 1.0, .clock_h = 3.0});
  return o;
}

fs::path fresh_dir(const std::string& name) {
  const fs::path dir = fs::path(testing::TempDir()) / ("pipescan_sim_" + name);
  fs::remove_all(dir);
  return dir;
}

std::string slurp(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::size_t lines(const fs::path& file) {
  const std::string text = slurp(file);
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

TEST(DatasetWriter, Ping360LogRoundTripsThroughTheLogReader) {
  const fs::path dir = fresh_dir("roundtrip360");
  const SimulationOptions options = short_run();
  const auto summary = write_dataset(options, dir);
  ASSERT_TRUE(summary) << io::to_string(summary.error());
  EXPECT_EQ(summary->ping360_pings, 46u);  // 15 Hz over 3 s, both ends

  auto reader = io::pingviewer::LogReader::open(dir / "ping360.bin");
  ASSERT_TRUE(reader) << io::to_string(reader.error());
  EXPECT_EQ((*reader)->header().sensor_type, io::pingviewer::SensorType::Ping360);
  std::size_t pings = 0, infos = 0;
  double last_t = -1.0;
  Simulation sim(options);
  while (auto item = (*reader)->next()) {
    ASSERT_TRUE(*item) << io::to_string(item->error());
    const io::pingviewer::LogMessage& m = **item;
    EXPECT_EQ(m.frame.src_device_id, 2);
    if (const auto* info = std::get_if<io::ping::DeviceInformation>(&m.message)) {
      EXPECT_EQ(pings, 0u);  // before every ping
      EXPECT_EQ(info->device_type, 2);
      EXPECT_EQ(info->device_revision, 67);
      EXPECT_EQ(info->firmware_version_major, 3);
      ++infos;
      continue;
    }
    const auto* d = std::get_if<io::ping::Ping360DeviceData>(&m.message);
    ASSERT_NE(d, nullptr);
    EXPECT_GT(m.t_s, last_t);
    last_t = m.t_s;
    EXPECT_EQ(d->angle, (pings * 10) % 400);  // as commanded: 10 grad steps, wrapping at 400
    EXPECT_EQ(d->number_of_samples, 666);
    EXPECT_EQ(d->sample_period, 80);
    // The bytes are the simulator's own profile.
    std::optional<SimEvent> e;
    while ((e = sim.next()) && !std::holds_alternative<Ping360Event>(*e)) {
    }
    ASSERT_TRUE(e);
    const auto& p = std::get<Ping360Event>(*e);
    EXPECT_NEAR(m.t_s, p.t_s, 1e-3);  // Ping Viewer's record times have 1 ms resolution
    EXPECT_TRUE(std::equal(d->data.begin(), d->data.end(), p.device.data.begin(), p.device.data.end()));
    ++pings;
  }
  EXPECT_EQ(infos, 1u);
  EXPECT_EQ(pings, summary->ping360_pings);
  EXPECT_EQ((*reader)->stats().problems, 0u);
  EXPECT_EQ(lines(dir / "truth_pings.csv"), pings + 1);
}

TEST(DatasetWriter, Ping1dLogHasProfilesAndSpeedOfSound) {
  const fs::path dir = fresh_dir("roundtrip1d");
  const auto summary = write_dataset(short_run(), dir);
  ASSERT_TRUE(summary) << io::to_string(summary.error());
  auto reader = io::pingviewer::LogReader::open(dir / "ping1d.bin");
  ASSERT_TRUE(reader) << io::to_string(reader.error());
  EXPECT_EQ((*reader)->header().sensor_type, io::pingviewer::SensorType::Ping1D);
  std::size_t profiles = 0, speeds = 0;
  while (auto item = (*reader)->next()) {
    ASSERT_TRUE(*item) << io::to_string(item->error());
    if (const auto* p = std::get_if<io::ping::Ping1dProfile>(&(*item)->message)) {
      EXPECT_EQ(p->profile_data.size(), 200u);
      EXPECT_EQ(p->distance.scan_length, 1000u);
      EXPECT_EQ(p->distance.ping_number, profiles);
      ++profiles;
    }
    if (const auto* s = std::get_if<io::ping::Ping1dSpeedOfSound>(&(*item)->message)) {
      EXPECT_EQ(s->speed_of_sound, 1500000u);
      ++speeds;
    }
  }
  EXPECT_EQ(profiles, summary->ping1d_readings);
  EXPECT_EQ(speeds, 4u);  // at 0, 1, 2 and 3 s
  EXPECT_EQ(lines(dir / "truth_ping1d.csv"), profiles + 1);
  EXPECT_EQ(lines(dir / "truth_nav.csv"), summary->nav_samples + 1);
}

TEST(DatasetWriter, SameOptionsGiveByteIdenticalFiles) {
  const fs::path a = fresh_dir("same_a"), b = fresh_dir("same_b");
  const auto sa = write_dataset(short_run(), a);
  const auto sb = write_dataset(short_run(), b);
  ASSERT_TRUE(sa && sb);
  ASSERT_EQ(sa->files.size(), 10u);  // the logs, the truth tables, scenario.json and session.toml
  for (const fs::path& file : sa->files) {
    const std::string name = file.filename().string();
    EXPECT_EQ(slurp(a / name), slurp(b / name)) << name;
    EXPECT_GT(fs::file_size(a / name), 0u) << name;
  }
}

TEST(DatasetWriter, TruthFilesListTheDefectsAndTheColumns) {
  const fs::path dir = fresh_dir("truth");
  ASSERT_TRUE(write_dataset(short_run(), dir));
  EXPECT_EQ(slurp(dir / "defects.csv"),
            "type,start_m,end_m,magnitude,clock_h\ndent,1.100000,1.500000,0.040000,3.000000\n");
  const std::string pings = slurp(dir / "truth_pings.csv");
  EXPECT_EQ(pings.substr(0, pings.find('\n')),
            "index,time_s,angle_grad,wall_range_m,x_m,y_m,z_m,roll_rad,pitch_rad,yaw_rad,e_x_m,e_z_m,"
            "beam_clock_rad,incidence_rad,dropout,interference");
  const std::string scenario = slurp(dir / "scenario.json");
  EXPECT_NE(scenario.find("\"radius_m\": 0.23"), std::string::npos);
  EXPECT_NE(scenario.find("\"dent\": ["), std::string::npos);
  EXPECT_NE(slurp(dir / "defects.json").find("\"type\": \"dent\""), std::string::npos);
}

TEST(DatasetWriter, UnwritableFolderIsAnIoError) {
  const fs::path dir = fresh_dir("blocked");
  { std::ofstream(dir.string()) << "a file where the folder should be"; }
  const auto result = write_dataset(short_run(), dir);
  ASSERT_FALSE(result);
  EXPECT_EQ(result.error().file, dir);
  fs::remove(dir);
}

}  // namespace
}  // namespace pipescan::sim
