// `pipescan track`, run as a process on the bundled simulated logs: the CSV's header and one row per
// Ping360 ping; ours within the 2 cm RMSE goal against truth_pings.csv with and without the Ping1D;
// the paper's estimator on request; flags and timed warnings for missing telemetry, an injected gap and
// a zero-confidence Ping1D stretch, with recovery afterwards; automatic telemetry alignment.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/pingviewer/log_reader.h"
#include "pipescan/io/pingviewer/log_writer.h"
#include "pipescan_process.h"

namespace {

using pipescan::test::Process;
using pipescan::test::quote;

namespace fs = std::filesystem;
const fs::path kSim = fs::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";
constexpr double kWarmUp_s = 3.0;

fs::path temp(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("pipescan_track_test_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d / name;
}

Process run(const std::string& args) { return pipescan::test::run_pipescan(args); }

using Table = std::vector<std::map<std::string, std::string>>;

Table parse_csv(const std::string& text, std::vector<std::string>* header = nullptr) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> names;
  Table rows;
  auto split = [](const std::string& l) {
    std::vector<std::string> f;
    std::string cell;
    std::istringstream s(l);
    while (std::getline(s, cell, ',')) f.push_back(cell);
    if (!l.empty() && l.back() == ',') f.emplace_back();
    return f;
  };
  if (std::getline(in, line)) names = split(line);
  while (std::getline(in, line)) {
    const auto f = split(line);
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < names.size() && i < f.size(); ++i) row[names[i]] = f[i];
    rows.push_back(row);
  }
  if (header) *header = names;
  return rows;
}

Table read_csv(const fs::path& file) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  return parse_csv(s.str());
}

// RMSE (m) of the estimated centre against truth_pings.csv after the warm-up; rows without a centre fail.
double rmse(const Table& track, const fs::path& dataset) {
  const Table truth = read_csv(dataset / "truth_pings.csv");
  EXPECT_EQ(track.size(), truth.size());
  double se = 0.0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < std::min(track.size(), truth.size()); ++i) {
    if (std::stod(truth[i].at("time_s")) < kWarmUp_s) continue;
    EXPECT_FALSE(track[i].at("e_x_m").empty()) << "no centre at row " << i;
    if (track[i].at("e_x_m").empty()) continue;
    const double dx = std::stod(track[i].at("e_x_m")) - std::stod(truth[i].at("e_x_m"));
    const double dz = std::stod(track[i].at("e_z_m")) - std::stod(truth[i].at("e_z_m"));
    se += dx * dx + dz * dz;
    ++n;
  }
  return n > 0 ? std::sqrt(se / static_cast<double>(n)) : 1e9;
}

std::string track_args(const fs::path& d, bool ping1d, bool telemetry) {
  std::string a = "track " + quote((d / "ping360.bin").string()) + " --radius 0.23";
  if (ping1d) a += " --ping1d " + quote((d / "ping1d.bin").string());
  if (telemetry) a += " --telemetry " + quote((d / "telemetry.tlog").string());
  return a;
}

// Copies a Ping Viewer log message by message, letting edit() drop (false) or change a message.
template <class Edit>
fs::path rewrite_log(const fs::path& in, const fs::path& out, Edit edit) {
  auto reader = pipescan::io::pingviewer::LogReader::open(in);
  EXPECT_TRUE(reader);
  auto writer = pipescan::io::pingviewer::LogWriter::create(out, (*reader)->header());
  EXPECT_TRUE(writer);
  std::vector<std::uint8_t> frame;
  while (auto item = (*reader)->next()) {
    if (!*item) continue;
    pipescan::io::ping::Message m = (*item)->message;
    if (!edit((*item)->t_s, m)) continue;
    frame.clear();
    pipescan::io::ping::append_encoded(frame, m, (*item)->frame.src_device_id, (*item)->frame.dst_device_id);
    EXPECT_TRUE(writer->write_record((*item)->t_s, frame));
  }
  EXPECT_TRUE(writer->close());
  return out;
}

bool any_flag(const Table& rows, double from_s, double to_s, const std::string& flag) {
  for (const auto& r : rows) {
    const double t = std::stod(r.at("time_s"));
    if (t >= from_s && t <= to_s && r.at("flags").find(flag) != std::string::npos) return true;
  }
  return false;
}

TEST(TrackCommand, WritesTheDocumentedColumnsOneRowPerPing) {
  const fs::path d = kSim / "oval_and_bend";
  const Process r = run(track_args(d, true, true));
  ASSERT_EQ(r.status, 0) << r.err;
  std::vector<std::string> header;
  const Table rows = parse_csv(r.out, &header);
  for (const char* column : {"time_s", "e_x_m", "e_z_m", "var_x", "var_z", "w_x", "w_z", "estimator", "flags",
                             "depth_m", "roll_rad"})
    EXPECT_NE(std::find(header.begin(), header.end(), column), header.end()) << column;
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back().at("estimator"), "sweep_circle_fit");  // the default: the most accurate
  EXPECT_NE(r.err.find("alignment by depth"), std::string::npos) << r.err;
  EXPECT_FALSE(rows.back().at("depth_m").empty());
}

// A session folder, as inspect and report take it: the same rows as its logs given one by one, and a
// .tlog among the logs is the telemetry. The radius may come from session.toml; without one from
// anywhere: a usage error.
TEST(TrackCommand, TakesASessionFolderAsInspectDoes) {
  const fs::path bundled = kSim / "dent_and_constriction";
  const fs::path d = pipescan::test::fresh_dir("pipescan_track_bare_session");
  fs::create_directories(d);
  for (const char* f : {"ping360.bin", "ping1d.bin", "telemetry.tlog"}) fs::copy_file(bundled / f, d / f);
  const Process logs = run(track_args(d, true, true));
  ASSERT_EQ(logs.status, 0) << logs.err;
  const Process folder = run("track " + quote(d.string()) + " --radius 0.23");
  ASSERT_EQ(folder.status, 0) << folder.err;
  EXPECT_EQ(folder.out, logs.out);
  const Process listed =
      run("track " + quote((d / "ping360.bin").string()) + " " + quote((d / "ping1d.bin").string()) + " " +
          quote((d / "telemetry.tlog").string()) + " --radius 0.23");
  ASSERT_EQ(listed.status, 0) << listed.err;
  EXPECT_EQ(listed.out, logs.out);
  const Process no_radius = run("track " + quote(d.string()));
  EXPECT_EQ(no_radius.status, 2);
  EXPECT_NE(no_radius.err.find("--radius"), std::string::npos) << no_radius.err;
  // The simulator's session names its pipe's diameter.
  const Process described = run("track " + quote(bundled.string()));
  EXPECT_EQ(described.status, 0) << described.err;
  const Process two = run("track " + quote((d / "ping360.bin").string()) + " " +
                          quote((kSim / "straight_clean" / "ping360.bin").string()) + " --radius 0.23");
  EXPECT_EQ(two.status, 1);
  EXPECT_NE(two.err.find("two Ping360 logs"), std::string::npos) << two.err;
}

TEST(TrackCommand, OursMeetsTheTwoCentimetreGoalWithAndWithoutThePing1d) {
  // Every bundled case (docs/centre-estimation.md: dent_and_constriction without the Ping1D, 1.54 cm,
  // is the closest; straight_clean without it was 2.58 cm before each Ping360 point updated the filter).
  for (const char* name : {"straight_clean", "dent_and_constriction", "oval_and_bend", "low_snr_interference",
                           "specular_close"}) {
    const fs::path d = kSim / name;
    for (const bool ping1d : {true, false}) {
      const Process r = run(track_args(d, ping1d, true));
      ASSERT_EQ(r.status, 0) << r.err;
      EXPECT_LE(rmse(parse_csv(r.out), d), 0.02) << name << (ping1d ? " with" : " without") << " the Ping1D";
    }
  }
}

// A radius configured 8 % too large (0.2484 m for the 0.23 m pipe): the single points are fused
// against the window's measured radius instead (point_update_window_radius_fraction), 1.5 cm; with the
// nominal radius they were pushed off the centre, 2.4 cm.
TEST(TrackCommand, OursStaysWithinTwoCentimetresWithARadiusEightPercentTooLarge) {
  const fs::path d = kSim / "straight_clean";
  std::string args = track_args(d, true, true);
  args.replace(args.find("--radius 0.23"), std::string("--radius 0.23").size(), "--radius 0.2484");
  const Process r = run(args);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_LE(rmse(parse_csv(r.out), d), 0.02);
}

TEST(TrackCommand, PaperEstimatorOnRequest) {
  const fs::path d = kSim / "specular_close";
  const Process r = run(track_args(d, true, false) + " --estimator paper");
  ASSERT_EQ(r.status, 0) << r.err;
  const Table rows = parse_csv(r.out);
  ASSERT_FALSE(rows.empty());
  EXPECT_EQ(rows.back().at("estimator"), "two_point_filter");
  EXPECT_LE(rmse(rows, d), 0.03);
}

TEST(TrackCommand, MissingTelemetryIsFlaggedAndWarned) {
  const Process r = run(track_args(kSim / "specular_close", true, false));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("no telemetry"), std::string::npos) << r.err;
  const Table rows = parse_csv(r.out);
  ASSERT_FALSE(rows.empty());
  EXPECT_NE(rows.back().at("flags").find("no_telemetry"), std::string::npos);
}

TEST(TrackCommand, AnInjectedGapIsFlaggedWarnedAndRecovered) {
  const fs::path d = kSim / "oval_and_bend";
  const fs::path log = rewrite_log(d / "ping360.bin", temp("gap_ping360.bin"), [](double t, auto&) {
    return t < 10.0 || t > 13.0;  // 3 s without Ping360 pings
  });
  const Process r =
      run("track " + quote(log.string()) + " --radius 0.23 --ping1d " + quote((d / "ping1d.bin").string()) +
          " --telemetry " + quote((d / "telemetry.tlog").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const Table rows = parse_csv(r.out);
  EXPECT_TRUE(any_flag(rows, 13.0, 13.2, "gap"));
  EXPECT_NE(r.err.find("t = 13.0"), std::string::npos) << r.err;
  EXPECT_FALSE(any_flag(rows, 18.0, 40.0, "gap"));
  EXPECT_FALSE(any_flag(rows, 18.0, 40.0, "stale"));
}

TEST(TrackCommand, AZeroConfidencePing1dIsFlaggedAndWarned) {
  const fs::path d = kSim / "oval_and_bend";
  const fs::path log = rewrite_log(d / "ping1d.bin", temp("zero_ping1d.bin"), [](double t, auto& m) {
    if (auto* p = std::get_if<pipescan::io::ping::Ping1dProfile>(&m); p && t > 10.0 && t < 14.0)
      p->distance.confidence = 0;
    return true;
  });
  const Process r = run("track " + quote((d / "ping360.bin").string()) + " --radius 0.23 --ping1d " +
                        quote(log.string()) + " --telemetry " + quote((d / "telemetry.tlog").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const Table rows = parse_csv(r.out);
  EXPECT_TRUE(any_flag(rows, 10.1, 13.9, "ping1d_zero_confidence"));
  EXPECT_TRUE(any_flag(rows, 11.0, 13.9, "ping1d_stale"));
  EXPECT_NE(r.err.find("t = 10."), std::string::npos) << r.err;
  EXPECT_FALSE(any_flag(rows, 16.0, 17.0, "ping1d_stale"));
}

TEST(TrackCommand, AWrongRadiusIsFlagged) {
  const fs::path d = kSim / "specular_close";
  const Process r =
      run("track " + quote((d / "ping360.bin").string()) + " --radius 0.33 --ping1d " +
          quote((d / "ping1d.bin").string()) + " --telemetry " + quote((d / "telemetry.tlog").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(any_flag(parse_csv(r.out), 5.0, 100.0, "radius_contradicted"));
  EXPECT_NE(r.err.find("contradict the radius"), std::string::npos) << r.err;
}

}  // namespace
