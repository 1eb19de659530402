// Every number and every key checked at the edge, one exit status for one kind of error, and the
// batch index that a spreadsheet, a browser and a partial rerun can trust: the real executable
// against typos, impossible values and odd names.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "batch_index.h"
#include "pipescan_process.h"

namespace {

namespace fs = std::filesystem;
using pipescan::test::index_rows;
using pipescan::test::Process;
using pipescan::test::quote;
using pipescan::test::read_whole;
using pipescan::test::run_pipescan;
using pipescan::test::run_script;

const fs::path kSim = fs::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";
const fs::path kSession = kSim / "straight_clean";
const std::string kLog = quote((kSession / "ping360.bin").string());

fs::path fresh(const std::string& name) {
  auto dir = pipescan::test::fresh_dir("pipescan_checks_" + name);
  fs::create_directories(dir);
  return dir;
}

fs::path copy_session(const fs::path& to) {
  fs::create_directories(to);
  for (const char* f : {"ping360.bin", "ping1d.bin", "telemetry.tlog"}) fs::copy_file(kSession / f, to / f);
  return to;
}

TEST(InputChecks, UnknownTablesInASessionFileAreRefusedWithTheirLine) {
  const auto dir = fresh("session");
  const auto s = copy_session(dir / "s");
  std::ofstream(s / "session.toml")
      << "[session]\nformat_version = 1\n\n[Session]\nnominal_diameter_m = 0.3\n";
  const Process r = run_pipescan("inspect " + quote(s.string()) + " --out " + quote((dir / "o").string()));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("session.toml:5: [Session]: unknown table"), std::string::npos) << r.err;
  std::ofstream(s / "session.toml") << "nominal_diameter_m = 0.3\n";  // the [session] header lost
  const Process top = run_pipescan("inspect " + quote(s.string()) + " --out " + quote((dir / "o").string()));
  EXPECT_EQ(top.status, 1) << top.err;
  EXPECT_NE(top.err.find("[top level]: unknown table"), std::string::npos) << top.err;
}

TEST(InputChecks, ImpossibleNumbersAreUsageErrorsInEveryCommand) {
  const auto dir = fresh("numbers");
  const std::string out = " --out " + quote((dir / "o.png").string());
  for (const std::string& args :
       {"fan " + kLog + out + " --speed-of-sound 0", "fan " + kLog + out + " --speed-of-sound nan",
        "fan " + kLog + out + " --speed-of-sound -1500", "fan " + kLog + out + " --zero-hour 99",
        "fan " + kLog + out + " --from nan", "fan " + kLog + out + " --size 0",
        "inspect " + kLog + " --out " + quote((dir / "i").string()) + " --ping1d-offset 1e308,0,0",
        "inspect " + kLog + " --out " + quote((dir / "i").string()) + " --ping360-offset 1e308,0,0",
        "report " + kLog + " --out " + quote((dir / "r").string()) + " --shard ' 1/2'",
        "info " + kLog + " --spool-max-mb 0"}) {
    const Process r = run_pipescan(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
  }
  std::ofstream(dir / "labels.csv")
      << "log,ping_index,time_s,angle_grad,range_m,labeler\nping360.bin,0,0.0,0,1e300,me\n";
  const Process labels =
      run_pipescan("evaluate " + kLog + " --labels " + quote((dir / "labels.csv").string()));
  EXPECT_EQ(labels.status, 1) << labels.err;
  EXPECT_NE(labels.err.find("labels.csv:2: labels: range_m: \"1e300\" is not a range"), std::string::npos)
      << labels.err;
}

TEST(InputChecks, StationTablesTakeEveryDocumentedColumnAndRefuseImpossibleRows) {
  const auto dir = fresh("stations");
  auto inspect = [&](const std::string& table) {
    std::ofstream(dir / "t.csv") << table;
    return run_pipescan("inspect " + quote(kSession.string()) + " --out " + quote((dir / "o").string()) +
                        " --station odometer --station-table " + quote((dir / "t.csv").string()));
  };
  for (const char* column : {"distance_m", "payout_m", "y_m", "station_m"}) {
    const Process r = inspect(std::string("t_s,") + column + "\n0,0\n100,10\n");
    EXPECT_EQ(r.status, 0) << column << ": " << r.err;
  }
  const Process bom = inspect("\xEF\xBB\xBFt_s,distance_m\n0,0\n100,10\n");
  EXPECT_EQ(bom.status, 0) << bom.err;
  const Process one = inspect("t_s,distance_m\n0,0\n");
  EXPECT_EQ(one.status, 1) << one.err;
  EXPECT_NE(one.err.find("needs two rows"), std::string::npos) << one.err;
  const Process huge = inspect("t_s,distance_m\n0,0\n100,1e308\n");
  EXPECT_EQ(huge.status, 1) << huge.err;
  EXPECT_NE(huge.err.find("t.csv:3: station table: distance: '1e308' is not a station"), std::string::npos)
      << huge.err;
}

// A config error is a usage error (2) in every command that takes a config.
TEST(InputChecks, OneExitStatusForAConfigError) {
  const auto dir = fresh("config");
  std::ofstream(dir / "bad.toml") << "[ranges.first_return]\ngated_treshold = 1\n";
  const std::string config = " --config " + quote((dir / "bad.toml").string());
  const std::string truth = quote((kSession / "truth_pings.csv").string());
  for (const std::string& args :
       {"ranges " + kLog + " --csv /dev/null" + config, "evaluate " + kLog + " --labels " + truth + config,
        "track " + kLog + " --radius 0.23 --csv /dev/null" + config,
        "inspect " + kLog + " --out " + quote((dir / "i").string()) + config,
        "report " + kLog + " --out " + quote((dir / "r").string()) + config}) {
    const Process r = run_pipescan(args);
    EXPECT_EQ(r.status, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("gated_treshold: unknown key"), std::string::npos) << args << "\n" << r.err;
  }
}

TEST(InputChecks, ReportInputsThatAreNoLogSayWhatTheyAre) {
  const auto dir = fresh("what");
  const Process null = run_pipescan("report /dev/null --out " + quote((dir / "o").string()));
  EXPECT_EQ(null.status, 1);
  ASSERT_EQ(index_rows(dir / "o").size(), 1u);
  EXPECT_NE(index_rows(dir / "o")[0].at(3).find("a character device"), std::string::npos);
  // An unreadable log (as a user without the right to read it) is "cannot read", not "not a log".
  fs::copy_file(kSession / "ping360.bin", dir / "secret.bin");
  ::chmod((dir / "secret.bin").c_str(), 0);
  ::chmod(dir.c_str(), 0777);
  // Root reads everything: run as nobody then, from a copy of the executable that nobody can reach.
  std::string as_user = "$PIPESCAN ";
  if (::geteuid() == 0) {
    fs::copy_file(PIPESCAN_EXE, dir / "pipescan");
    as_user =
        "setpriv --reuid=65534 --regid=65534 --clear-groups " + quote((dir / "pipescan").string()) + " ";
  }
  const Process r = run_script(as_user + "report " + quote((dir / "secret.bin").string()) + " --out " +
                               quote((dir / "u").string()));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("cannot read: Permission denied"), std::string::npos) << r.err;
  // An unreadable folder in a tree is a failed row; the rest goes on.
  const auto tree = dir / "tree";
  copy_session(tree / "good");
  fs::create_directories(tree / "locked");
  ::chmod((tree / "locked").c_str(), 0);
  ::chmod(tree.c_str(), 0777);
  const Process t =
      run_script(as_user + "report " + quote(tree.string()) + " --out " + quote((dir / "t").string()));
  EXPECT_EQ(t.status, 1) << t.err;
  EXPECT_NE(t.err.find("locked: input: cannot read the folder: Permission denied"), std::string::npos)
      << t.err;
  EXPECT_NE(t.out.find("1 of 2 inspections"), std::string::npos) << t.out;
}

TEST(InputChecks, TheBatchIndexIsSafeInASpreadsheetABrowserAndAPartialRerun) {
  const auto dir = fresh("index");
  const auto tree = dir / "t";
  for (const char* name : {"=1+1", "line\nbreak", "plain"}) copy_session(tree / name);
  const Process r = run_pipescan("report " + quote(tree.string()) + " --out " + quote((dir / "o").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const std::string csv = read_whole(dir / "o" / "index.csv");
  EXPECT_NE(csv.find("\n'=1+1,"), std::string::npos) << csv;
  EXPECT_NE(read_whole(dir / "o" / "index.html").find("href=\"line%0Abreak/report.pdf\""), std::string::npos);
  // A rerun of one inspection keeps the other rows, and the formula guard reads back.
  const Process again = run_pipescan("report " + quote((tree / "plain").string()) + " --out " +
                                     quote((dir / "o").string()) + " --force");
  ASSERT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.out.find("2 kept from earlier runs"), std::string::npos) << again.out;
  EXPECT_EQ(index_rows(dir / "o").size(), 3u);
  EXPECT_NE(read_whole(dir / "o" / "index.csv").find("\n'=1+1,"), std::string::npos);
  // --out the session itself would write the index among its recordings.
  const Process into = run_pipescan("report " + quote((tree / "plain").string()) + " --out " +
                                    quote((tree / "plain").string()));
  EXPECT_EQ(into.status, 2) << into.err;
  EXPECT_FALSE(fs::exists(tree / "plain" / "index.csv"));
}

}  // namespace
