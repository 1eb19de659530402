// pipescan-live's config file: every [live...] table beside the estimator's, read into the options;
// a misspelt table, a bad link spec and a bad discovery option refused with file, line or key.
#include "pipescan/pipeline/live_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace pipescan::pipeline {
namespace {

std::filesystem::path write(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / ("pipescan_live_config_" + name + ".toml");
  std::ofstream(path) << text;
  return path;
}

constexpr const char* kVehicle = R"([live]
radius_m = 0.3
back_off_effort = 0.2

[live.links]
mavlink = "udpin:0.0.0.0:14550"
ping360 = "serial:/dev/ttyUSB0:2000000"
ping1d = "udpout:192.168.2.2:9090"

[live.control]
kp_x_per_m = 1.5
ki_x_per_m_s = 0.1
max_command_rate_per_s = 3

[live.sticks]
pilot_gain = 0.6

[live.watchdog]
wall_clearance_m = 0.01

[live.ping360]
auto_transmit = false
step_grad = 5

[live.ping1d]
request_rate_hz = 10

[live.ping360_discovery]
broadcast = "192.168.2.255:30303"
sonar_port = 12346
timeout_s = 5

[track]
gap_s = 2.0
)";

TEST(LiveConfig, ReadsEveryLiveTableBesideTheEstimators) {
  auto o = load_live_options(write("vehicle", kVehicle));
  ASSERT_TRUE(o) << io::to_string(o.error());
  EXPECT_EQ(o->mavlink, "udpin:0.0.0.0:14550");
  EXPECT_EQ(o->ping360, "serial:/dev/ttyUSB0:2000000");
  EXPECT_DOUBLE_EQ(o->estimator.radius_m, 0.3);
  EXPECT_DOUBLE_EQ(o->back_off_effort, 0.2);
  EXPECT_DOUBLE_EQ(o->control.kp_x_per_m, 1.5);
  EXPECT_DOUBLE_EQ(o->control.ki_x_per_m_s, 0.1);
  EXPECT_DOUBLE_EQ(o->control.max_command_rate_per_s, 3.0);
  EXPECT_DOUBLE_EQ(o->sticks.pilot_gain, 0.6);
  EXPECT_DOUBLE_EQ(o->supervisor.wall_clearance_m, 0.01);
  EXPECT_FALSE(o->ping360_link.auto_transmit);
  EXPECT_EQ(o->ping360_link.settings.num_steps, 5);
  EXPECT_DOUBLE_EQ(o->ping1d_link.request_rate_hz, 10.0);
  EXPECT_EQ(o->ping360_discovery.broadcast, "192.168.2.255:30303");
  EXPECT_EQ(o->ping360_discovery.sonar_port, 12346);
  EXPECT_DOUBLE_EQ(o->ping360_discovery.timeout_s, 5.0);
  EXPECT_DOUBLE_EQ(o->estimator.tracker.gap_s, 2.0);
}

TEST(LiveConfig, AMisspeltTableIsRefusedWithItsLine) {
  auto o =
      load_live_options(write("misspelt", "[live]\nradius_m = 0.23\n\n[live.watchdogs]\nmax_run_s = 60\n"));
  ASSERT_FALSE(o);
  EXPECT_NE(o.error().what.find("misspelt.toml:5: [live.watchdogs]: unknown table"), std::string::npos)
      << o.error().what;
  EXPECT_NE(o.error().what.find("live.ping360_discovery"), std::string::npos)
      << "the known tables are listed";
}

TEST(LiveConfig, BadLinksAndDiscoveryOptionsAreNamed) {
  auto o = load_live_options(
      write("links", "[live.links]\nping360 = \"discover\"\n[live.ping360_discovery]\ntimeout_s = 0\n"));
  ASSERT_FALSE(o);
  EXPECT_NE(o.error().what.find("timeout_s"), std::string::npos) << o.error().what;
  auto links = load_live_options(write("links2", "[live.links]\nping1d = \"serial:/dev/ttyUSB1:100000\"\n"));
  ASSERT_FALSE(links);
  EXPECT_NE(links.error().what.find("ping1d"), std::string::npos) << links.error().what;
  EXPECT_NE(links.error().what.find("baud '100000'"), std::string::npos) << links.error().what;
  auto ok = load_live_options(write("discover", "[live.links]\nping360 = \"discover\"\n"));
  EXPECT_TRUE(ok) << io::to_string(ok.error());
  auto bundled = load_live_options(std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "live" /
                                   "emulator_discovery.toml");
  ASSERT_TRUE(bundled) << io::to_string(bundled.error());
  EXPECT_EQ(bundled->ping360, "discover");
  EXPECT_EQ(bundled->ping360_discovery.sonar_port, 9092);
}

}  // namespace
}  // namespace pipescan::pipeline
