// Every command that reads Ping360 profiles takes auto_device_data (2301, auto-transmit firmware) as
// it takes device_data (2300): the same pings, the same numbers.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "auto_transmit_log.h"
#include "pipescan_process.h"

namespace {

using pipescan::test::quote;
using pipescan::test::run_pipescan;

const std::filesystem::path kSession =
    std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim" / "straight_clean";

class AutoTransmit : public testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() / ("pipescan_2301_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    auto_log_ = dir_ / "ping360_auto.bin";
    ASSERT_GT(pipescan::test::write_auto_transmit_copy(kSession / "ping360.bin", auto_log_), 400u);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string read(const std::filesystem::path& f) {
    std::ifstream in(f);
    std::stringstream s;
    s << in.rdbuf();
    return s.str();
  }
  std::filesystem::path dir_, auto_log_;
};

TEST_F(AutoTransmit, FanDrawsTheProfiles) {
  const auto r =
      run_pipescan("fan " + quote(auto_log_.string()) + " --out " + quote((dir_ / "fan.png").string()));
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("(400 profiles"), std::string::npos) << r.out;
}

TEST_F(AutoTransmit, InfoCountsTheProfiles) {
  const auto r = run_pipescan("info --json " + quote(auto_log_.string()));
  EXPECT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  const auto& file = j.is_array() ? j.at(0) : j;
  EXPECT_GT(file.at("ping360").at("profiles").get<int>(), 400) << r.out.substr(0, 2000);
}

TEST_F(AutoTransmit, RangesAndTrackMatchTheDeviceDataLog) {
  for (const std::string command : {"ranges", "track --radius 0.23"}) {
    const auto a = run_pipescan(command + " " + quote((kSession / "ping360.bin").string()) + " --csv " +
                                quote((dir_ / "a.csv").string()));
    const auto b = run_pipescan(command + " " + quote(auto_log_.string()) + " --csv " +
                                quote((dir_ / "b.csv").string()));
    ASSERT_EQ(a.status, 0) << a.err;
    ASSERT_EQ(b.status, 0) << b.err;
    const std::string csv = read(dir_ / "a.csv");
    EXPECT_GT(std::count(csv.begin(), csv.end(), '\n'), 400) << command;
    EXPECT_EQ(csv, read(dir_ / "b.csv")) << command;
  }
}

TEST_F(AutoTransmit, InspectFindsTheSameSections) {
  const auto a = run_pipescan("inspect " + quote((kSession / "ping360.bin").string()) + " --out " +
                              quote((dir_ / "a").string()));
  const auto b =
      run_pipescan("inspect " + quote(auto_log_.string()) + " --out " + quote((dir_ / "b").string()));
  ASSERT_EQ(a.status, 0) << a.err;
  ASSERT_EQ(b.status, 0) << b.err;
  // The same rows; only the first comment line names the log.
  auto rows = [&](const std::filesystem::path& f) {
    const std::string text = read(f);
    return text.substr(text.find('\n'));
  };
  const std::string sections = rows(dir_ / "b" / "sections.csv");
  EXPECT_GT(sections.size(), 1000u);
  EXPECT_TRUE(rows(dir_ / "a" / "sections.csv") == sections) << "the sections differ";
}

}  // namespace
