// `pipescan info`, run as a process: JSON output on a real recording (counts and problems with
// offsets, against scripts/independent_log_count.py), exit status 0 for readable logs and non-zero
// with a one-line reason for a file that is not a log, and --help.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "pipescan_process.h"

namespace {

using pipescan::test::Process;
using pipescan::test::quote;

const std::filesystem::path kData = std::filesystem::path(PIPESCAN_SHARED_DIR) / "datasets" / "public";

Process run(const std::string& args) { return pipescan::test::run_pipescan(args); }

TEST(InfoCommand, JsonOnARealRecordingWithChecksumFailures) {
  const auto log = kData / "robosub-ros" / "10meterdata.bin";
  ASSERT_TRUE(std::filesystem::is_regular_file(log))
      << log << " is missing: the real recordings are required";
  const Process r = run("info --json " + quote(log.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto all = nlohmann::json::parse(r.out);
  ASSERT_TRUE(all.is_array());
  ASSERT_EQ(all.size(), 1u);
  const auto& j = all[0];
  EXPECT_EQ(j["counts"], (nlohmann::json{{"4", 22}, {"2300", 1153}}));
  EXPECT_EQ(j["message_names"]["2300"], "ping360.device_data");
  EXPECT_EQ(j["checksum_failures"], 4);
  EXPECT_EQ(j["file_size"], std::filesystem::file_size(log));
  EXPECT_EQ(j["header"]["build_hash"], "36168c2");
  EXPECT_EQ(j["header"]["sensor_type"], "Ping360");
  EXPECT_EQ(j["ping360"]["angle_steps_grad"], (nlohmann::json{{"0", 4}, {"1", 1148}}));
  EXPECT_EQ(j["ping360"]["samples"], (nlohmann::json{{"1200", 1153}}));
  ASSERT_EQ(j["problems"].size(), 4u);
  EXPECT_EQ(j["problems_total"], 4);
  // Each problem names a file offset where the damaged frame starts: 'B' 'R', id 2300 (0x08fc).
  std::ifstream in(log, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const auto& p : j["problems"]) {
    EXPECT_EQ(p["field"], "ping.frame.checksum");
    EXPECT_TRUE(p.contains("record"));
    EXPECT_NE(p["what"].template get<std::string>().find("checksum"), std::string::npos);
    const auto offset = p["offset"].template get<std::size_t>();
    ASSERT_LT(offset + 6, bytes.size());
    EXPECT_EQ(bytes.substr(offset, 2), "BR");
    EXPECT_EQ(static_cast<unsigned char>(bytes[offset + 4]), 0xfc);
    EXPECT_EQ(static_cast<unsigned char>(bytes[offset + 5]), 0x08);
  }
}

TEST(InfoCommand, JsonOnARecordingWithAPersianNameAndATruncatedLastRecord) {
  const auto log = kData / "Ping-Reader" / "۲۰۲۴۰۸۱۴-۱۰۳۷۰۷۷۵۵.bin";
  ASSERT_TRUE(std::filesystem::is_regular_file(log))
      << log << " is missing: the real recordings are required";
  const Process r = run("info --json " + quote(log.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out).at(0);
  EXPECT_EQ(j["counts"], (nlohmann::json{{"4", 22}, {"2300", 378}}));
  EXPECT_EQ(j["start_time_local"], "2024-08-14T10:37:07.755");
  EXPECT_EQ(j["ping360"]["samples"], (nlohmann::json{{"666", 3}, {"1200", 375}}));
  bool truncated = false;
  for (const auto& p : j["problems"]) {
    if (p["field"] == "pingviewer.record.data") {
      truncated = true;
      EXPECT_EQ(p["offset"], std::filesystem::file_size(log) - 32);  // the last record's 32-byte head
    }
  }
  EXPECT_TRUE(truncated);
}

TEST(InfoCommand, TextOutputForSeveralFiles) {
  const auto a = kData / "Ping-Reader" / "۲۰۲۴۰۸۱۴-۰۹۴۲۵۳۱۶۲.bin";
  const auto b = kData / "robosub-ros" / "SampleTylerData.bin";
  const Process r = run("info " + quote(a.string()) + " " + quote(b.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find("ping360.device_data [2300]: 145;"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ping360.device_data [2300]: 505;"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("checksum failures 3"), std::string::npos) << r.out;
}

TEST(InfoCommand, NonLogFileFailsWithAOneLineReason) {
  const auto path =
      std::filesystem::temp_directory_path() / ("pipescan_info_not_a_log_" + std::to_string(::getpid()));
  std::ofstream(path) << "this is not a sonar log\n";
  const Process r = run("info " + quote(path.string()));
  EXPECT_NE(r.status, 0);
  ASSERT_FALSE(r.err.empty());
  EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  EXPECT_NE(r.err.find(path.filename().string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("not a Ping Viewer log"), std::string::npos) << r.err;

  // With --json the failure is also an entry of the array, and the status still non-zero.
  const Process j = run("info --json " + quote(path.string()));
  EXPECT_NE(j.status, 0);
  const auto all = nlohmann::json::parse(j.out);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_TRUE(all[0].contains("error"));
  std::filesystem::remove(path);
}

TEST(InfoCommand, MissingFileIsAUsageError) {
  const Process r = run("info /nonexistent/pipescan/none.bin");
  EXPECT_EQ(r.status, 2);  // CLI11's own code was 105
  EXPECT_FALSE(r.err.empty());
}

// Every usage error exits 2, as the help documents (CLI11 returns 104, 105, 106, 109 ...).
TEST(InfoCommand, UsageErrorsExitTwo) {
  for (const char* args :
       {"", "no_such_command", "info --no-such-flag x.bin", "inspect", "track --radius x y"}) {
    const Process r = run(args);
    EXPECT_EQ(r.status, 2) << args << ": " << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  EXPECT_EQ(run("--version").status, 0);
}

TEST(InfoCommand, HelpWorks) {
  const Process top = run("--help");
  EXPECT_EQ(top.status, 0);
  EXPECT_NE(top.out.find("info"), std::string::npos) << top.out;
  const Process info = run("info --help");
  EXPECT_EQ(info.status, 0);
  EXPECT_NE(info.out.find("--json"), std::string::npos) << info.out;
}

}  // namespace
