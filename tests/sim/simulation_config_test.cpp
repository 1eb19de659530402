// Tests of loading simulator options from TOML: every section, arrays of tables, error reports.
#include "pipescan/sim/simulation_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "pipescan/sim/emulator/world_config.h"

namespace pipescan::sim {
namespace {

io::ConfigFile parse(const std::string& text) {
  auto config = io::ConfigFile::parse(text, "scenario.toml");
  EXPECT_TRUE(config) << io::to_string(config.error());
  return *config;
}

TEST(SimulationConfig, ReadsEverySectionAndTheDeformationArrays) {
  const io::ConfigFile config = parse(R"(
[sim]
seed = 7
duration_s = 12.5
[sim.pipe]
radius_m = 0.25
[[sim.pipe.dent]]
station_m = 4.0
depth_m = 0.03
clock_h = 9
[[sim.pipe.dent]]
station_m = 6.0
[[sim.pipe.constriction]]
start_m = 8.0
end_m = 9.0
ramp_m = 0.2
radius_loss_fraction = 0.1
[[sim.pipe.bend]]
start_m = 2.0
end_m = 12.0
lateral_offset_m = 0.2
[sim.trajectory]
forward_speed_m_s = 0.3
align_with_axis = false
[sim.ping360]
gain_setting = 1
step_grad = 5
[sim.ping1d]
distance_noise_m = 0.01
[sim.nav]
rate_hz = 50
)");
  SimulationOptions o;
  const auto errors = read_simulation_options(config, o);
  EXPECT_TRUE(errors.empty()) << errors.front();
  EXPECT_EQ(o.seed, 7);
  EXPECT_DOUBLE_EQ(o.duration_s, 12.5);
  EXPECT_DOUBLE_EQ(o.pipe.radius_m, 0.25);
  ASSERT_EQ(o.pipe.dent.size(), 2u);
  EXPECT_DOUBLE_EQ(o.pipe.dent[0].clock_h, 9.0);
  EXPECT_DOUBLE_EQ(o.pipe.dent[1].station_m, 6.0);
  EXPECT_DOUBLE_EQ(o.pipe.dent[1].depth_m, DentOptions{}.depth_m);  // defaults fill the rest
  ASSERT_EQ(o.pipe.constriction.size(), 1u);
  EXPECT_DOUBLE_EQ(o.pipe.constriction[0].radius_loss_fraction, 0.1);
  ASSERT_EQ(o.pipe.bend.size(), 1u);
  EXPECT_TRUE(o.pipe.ellipse.empty());
  EXPECT_DOUBLE_EQ(o.trajectory.forward_speed_m_s, 0.3);
  EXPECT_FALSE(o.trajectory.align_with_axis);
  EXPECT_EQ(o.ping360.gain_setting, 1);
  EXPECT_EQ(o.ping360.step_grad, 5);
  EXPECT_DOUBLE_EQ(o.ping1d.distance_noise_m, 0.01);
  EXPECT_DOUBLE_EQ(o.nav.rate_hz, 50.0);
}

TEST(SimulationConfig, ReportsTypoWrongTypeAndBrokenRuleWithFileAndLine) {
  const io::ConfigFile config = parse(R"([sim.pipe]
radius_mm = 0.2
[[sim.pipe.dent]]
depth_m = "deep"
[sim.ping360]
gain_setting = 5
[sim.piep]
radius_m = 0.3
)");
  SimulationOptions o;
  const auto errors = read_simulation_options(config, o);
  auto has = [&](const std::string& needle) {
    return std::any_of(errors.begin(), errors.end(),
                       [&](const std::string& e) { return e.find(needle) != std::string::npos; });
  };
  EXPECT_TRUE(has("scenario.toml:2: sim.pipe.radius_mm: unknown key"));
  EXPECT_TRUE(has("scenario.toml:4: sim.pipe.dent[0].depth_m: expected a number"));
  EXPECT_TRUE(has("Ping360Options::gain_setting = 5: must be 0, 1 or 2"));
  EXPECT_FALSE(has("sim.pipe.dent: unknown key"));
  EXPECT_TRUE(has("scenario.toml:8: [sim.piep]: unknown table"));  // read as absent, it would keep the defaults
  // A world's [emulator...] tables are known to the world's reader only.
  const io::ConfigFile world = parse("[sim]\nseed = 1\n[emulator.vehicle]\nmass_kg = 11\n");
  SimulationOptions w;
  EXPECT_FALSE(read_simulation_options(world, w).empty());
  const auto world_errors = read_simulation_options(world, w, emulator_tables());
  EXPECT_TRUE(world_errors.empty()) << world_errors.front();
}

TEST(SimulationConfig, LoadsAFileAndJsonHasTheSameKeys) {
  const auto file = std::filesystem::path(testing::TempDir()) / "pipescan_sim_config.toml";
  std::ofstream(file) << "[sim]\nseed = 3\n[[sim.pipe.ellipse]]\naspect_ratio = 1.3\n";
  const auto options = load_simulation_options(file);
  ASSERT_TRUE(options) << io::to_string(options.error());
  EXPECT_EQ(options->seed, 3);
  ASSERT_EQ(options->pipe.ellipse.size(), 1u);
  const std::string json = to_json(*options);
  EXPECT_NE(json.find("\"seed\": 3"), std::string::npos);
  EXPECT_NE(json.find("\"aspect_ratio\": 1.3"), std::string::npos);
  EXPECT_NE(json.find("\"ping360_number_of_samples\": 666"), std::string::npos);
  EXPECT_EQ(json, to_json(*options));
}

TEST(SimulationConfig, BundledScenariosLoadAndValidate) {
  const std::filesystem::path dir = std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".toml") continue;
    const auto options = load_simulation_options(entry.path());
    EXPECT_TRUE(options) << (options ? "" : io::to_string(options.error()));
    ++count;
  }
  EXPECT_GE(count, 5);
}

}  // namespace
}  // namespace pipescan::sim
