// Faults injected into whole pipescan runs, as a user meets them: a full disk (a per-file size limit,
// ulimit -f with SIGXFSZ ignored, so write(2) fails with EFBIG), SIGKILL during a report, two reports
// into one folder, write errors on standard output and devices, outputs aimed at the inputs, and
// inputs in the wrong role. Each run is bounded by the session's size (about a second).
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "batch_index.h"
#include "pipescan_process.h"

namespace {

namespace fs = std::filesystem;
using pipescan::test::index_rows;
using pipescan::test::Process;
using pipescan::test::quote;
using pipescan::test::run_pipescan;
using pipescan::test::run_script;

const fs::path kSession = fs::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim" / "straight_clean";
const fs::path kPing360 = kSession / "ping360.bin";
const fs::path kPing1d = kSession / "ping1d.bin";
// Every run of these tests writes a reproducible PDF (SOURCE_DATE_EPOCH), so reruns are byte-equal.
const std::string kReproducible = "SOURCE_DATE_EPOCH=1766000000 ";

fs::path fresh(const std::string& name) { return pipescan::test::fresh_dir("pipescan_fault_" + name); }
using pipescan::test::read_whole;

// Every output file under dir by relative name, with its size and a hash of its bytes (the lock
// file and temporaries left).
std::map<std::string, std::string> files_of(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string name = fs::relative(e.path(), dir).string();
    if (!e.is_regular_file() || name == ".pipescan-lock" || name.find(".pipescan-tmp-") != std::string::npos)
      continue;
    const std::string bytes = read_whole(e.path());
    files[name] =
        std::to_string(bytes.size()) + " bytes, hash " + std::to_string(std::hash<std::string>{}(bytes));
  }
  return files;
}

// The temporaries of unfinished writes under dir.
std::vector<std::string> temporaries(const fs::path& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".pipescan-tmp-") != std::string::npos) found.push_back(e.path());
  return found;
}

fs::path copy_session(const std::string& name) {
  const auto dir = fresh(name);
  fs::create_directories(dir);
  for (const char* f : {"ping360.bin", "ping1d.bin", "telemetry.tlog", "defects.csv", "defects.json"})
    fs::copy_file(kSession / f, dir / f);
  return dir;
}

std::string report(const fs::path& out, const std::string& extra = "") {
  return kReproducible + "$PIPESCAN report " + quote(kSession.string()) + " --out " + quote(out.string()) +
         " " + extra;
}

// A report.pdf that does not fit the disk: an error naming the file and the reason, exit 1, no
// stamp (the next run redoes it) and no partial file left behind.
TEST(FaultInjection, AFullDiskFailsTheReportWithoutAStampOrAPartialFile) {
  const auto out = fresh("disk_full");
  // 1200 blocks of 512 bytes: the CSV, JSON and PLY files fit, the 1.2 MB PDF does not.
  const Process r = run_script("ulimit -f 1200; trap '' XFSZ; " + report(out));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("report.pdf"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  const auto dir = out / "straight_clean";
  EXPECT_FALSE(fs::exists(dir / ".pipescan-stamp"));
  EXPECT_FALSE(fs::exists(dir / "report.pdf"));
  EXPECT_TRUE(temporaries(out).empty());
  const auto rows = index_rows(out);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0][2], "failed");
  // With room, the next plain run does the work again instead of skipping it.
  const Process again = run_script(report(out));
  EXPECT_EQ(again.status, 0) << again.err;
  EXPECT_NE(again.err.find(" ok"), std::string::npos) << again.err;
  EXPECT_EQ(read_whole(dir / "report.pdf").substr(0, 5), "%PDF-");
  EXPECT_NE(read_whole(dir / "report.pdf").find("%%EOF"), std::string::npos);
}

// SIGKILL at many points of a --force redo over a complete report, then a plain rerun: every file is
// always a complete one (the same inputs give the same bytes, so each must equal the reference), the
// rerun never skips a broken folder, and no temporary survives it.
TEST(FaultInjection, KilledAtAnyPointAReportIsRedoneAndNoFileIsEverPartial) {
  const auto out = fresh("killed");
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run_script(report(out)).status, 0);
  const double run_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const auto reference = files_of(out / "straight_clean");
  ASSERT_GT(reference.size(), 10u);
  constexpr int kKills = 10;  // spread over the run: before the first write, among the files, at the stamp
  for (int k = 0; k < kKills; ++k) {
    const double kill_s = run_s * (0.1 + 0.9 * k / kKills);
    SCOPED_TRACE("killed after " + std::to_string(kill_s) + " s");
    run_script("timeout -s KILL " + std::to_string(kill_s) + " sh -c " + quote(report(out, "--force")));
    const auto now = files_of(out / "straight_clean");
    for (const auto& [name, bytes] : now) {
      ASSERT_TRUE(reference.count(name)) << name;
      EXPECT_EQ(bytes, reference.at(name)) << name << " is not the complete file";
    }
    const Process rerun = run_script(report(out));
    ASSERT_EQ(rerun.status, 0) << rerun.err;
    EXPECT_EQ(files_of(out / "straight_clean"), reference);
    EXPECT_TRUE(temporaries(out).empty());
  }
}

// Two reports into one folder: the second is refused with a message naming the holder, never mixed.
TEST(FaultInjection, ASecondReportIntoAFolderInUseIsRefused) {
  const auto out = fresh("concurrent");
  const auto lock = (out / ".pipescan-lock").string();
  const Process r = run_script("(" + report(out) + " >/dev/null 2>&1) & " + "while [ ! -e " + quote(lock) +
                               " ]; do sleep 0.01; done; " + report(out) + "; status=$?; wait; exit $status");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("in use by pipescan pid"), std::string::npos) << r.err;
  // The first run finished alone: its report is whole and up to date.
  const Process after = run_script(report(out));
  EXPECT_EQ(after.status, 0) << after.err;
  EXPECT_NE(after.err.find("skipped (up to date)"), std::string::npos) << after.err;
}

// What a command prints must arrive: a full standard output or device is a failure naming the reason,
// and a device is written in place, never replaced by a file.
TEST(FaultInjection, WriteErrorsOnStandardOutputAndDevicesAreFailures) {
  for (const std::string& args : std::vector<std::string>{
           "info " + quote(kPing360.string()) + " --json", "ranges " + quote(kPing360.string()) + " --csv -",
           "track " + quote(kPing360.string()) + " --radius 0.23"}) {
    const Process r = run_script("$PIPESCAN " + args + " >/dev/full");
    EXPECT_EQ(r.status, 1) << args << ": " << r.err;
    EXPECT_NE(r.err.find("No space left on device"), std::string::npos) << args << ": " << r.err;
  }
  const Process csv = run_pipescan("ranges " + quote(kPing360.string()) + " --csv /dev/full");
  EXPECT_EQ(csv.status, 1) << csv.err;
  EXPECT_NE(csv.err.find("/dev/full: output: write failed: No space left on device"), std::string::npos)
      << csv.err;
  EXPECT_TRUE(fs::is_character_file("/dev/full"));
  const Process piped = run_pipescan("ranges " + quote(kPing360.string()) + " --csv /dev/stdout");
  EXPECT_EQ(piped.status, 0) << piped.err;
  EXPECT_NE(piped.out.find("ping_index,message_index"), std::string::npos);
}

// A CSV that does not fit is an error, and no file cut mid-row is left under its name.
TEST(FaultInjection, ACsvIntoAFullDiskLeavesNoPartialFile) {
  const auto dir = fresh("csv_full");
  fs::create_directories(dir);
  for (const std::string& command : std::vector<std::string>{"ranges", "track"}) {
    const auto csv = dir / (command + ".csv");
    const Process r =
        run_script("ulimit -f 8; trap '' XFSZ; $PIPESCAN " + command + " " + quote(kPing360.string()) +
                   (command == "track" ? " --radius 0.23" : "") + " --csv " + quote(csv.string()));
    EXPECT_EQ(r.status, 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find(csv.string() + ": output: write failed: File too large"), std::string::npos)
        << r.err;
    EXPECT_FALSE(fs::exists(csv)) << command;
  }
  // The simulator's logs and truth: the one that does not fit is named, none is left cut short.
  const auto sim = dir / "sim";
  const Process r = run_script("ulimit -f 8; trap '' XFSZ; $PIPESCAN simulate " +
                               quote((kSession.parent_path() / "straight_clean.toml").string()) + " --out " +
                               quote(sim.string()));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  for (const char* name : {"ping360.bin", "ping1d.bin", "telemetry.tlog"})
    EXPECT_FALSE(fs::exists(sim / name)) << name;
  EXPECT_TRUE(temporaries(dir).empty());
}

// Outputs never overwrite inputs: the simulator's truth in a session folder stays as it was.
TEST(FaultInjection, AnInspectionNeverWritesIntoItsInputsFolder) {
  const auto session = copy_session("own_folder");
  const std::string truth = read_whole(session / "defects.csv");
  const Process r = run_pipescan("inspect " + quote(session.string()) + " --out " + quote(session.string()));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("holds an input"), std::string::npos) << r.err;
  EXPECT_EQ(read_whole(session / "defects.csv"), truth);
  std::ofstream(session / "session.toml") << "[session]\nformat_version = 1\n";
  const Process into = run_pipescan("inspect " + quote((session / "ping360.bin").string()) + " --out " +
                                    quote(session.string()));
  EXPECT_EQ(into.status, 1) << into.err;
  EXPECT_NE(into.err.find("is a session folder"), std::string::npos) << into.err;
  EXPECT_EQ(read_whole(session / "defects.csv"), truth);
}

// A plain rerun keeps the summary columns of the rows it skips, read from the kept summary.json.
TEST(FaultInjection, ARerunKeepsTheSummaryOfSkippedRows) {
  const auto out = fresh("rerun");
  ASSERT_EQ(run_script(report(out)).status, 0);
  const auto first = index_rows(out);
  ASSERT_EQ(run_script(report(out)).status, 0);
  const auto second = index_rows(out);
  ASSERT_EQ(first.size(), 1u);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0][2], "skipped (up to date)");
  EXPECT_FALSE(second[0][4].empty());
  EXPECT_EQ(second[0][4], first[0][4]);  // length_m
  EXPECT_EQ(second[0][5], first[0][5]);  // worst_defect
}

// Every input found is in the index: a session whose session.toml cannot be read is a failed row with
// its reason, the good one beside it is done, and the exit status says something failed.
TEST(FaultInjection, ABatchListsTheSessionsItCannotRead) {
  const auto root = fresh("batch_inputs");
  const auto good = copy_session("batch_inputs/good");
  const auto bad = copy_session("batch_inputs/bad");
  std::ofstream(bad / "session.toml") << "[session]\nformat_version = 2\n";
  const auto out = fresh("batch_out");
  const Process batch =
      run_pipescan("report " + quote(root.string()) + " " + quote((root / "missing.bin").string()) +
                   " --out " + quote(out.string()));
  EXPECT_EQ(batch.status, 1) << batch.err;
  std::map<std::string, std::vector<std::string>> by_id;
  for (auto& row : index_rows(out)) by_id[row[0]] = row;
  ASSERT_EQ(by_id.size(), 3u);
  EXPECT_EQ(by_id["good"][2], "ok");
  EXPECT_EQ(by_id["bad"][2], "failed");
  EXPECT_NE(by_id["bad"][3].find("format_version"), std::string::npos) << by_id["bad"][3];
  EXPECT_EQ(by_id["missing"][2], "failed");
  EXPECT_NE(by_id["missing"][3].find("no such file or folder"), std::string::npos) << by_id["missing"][3];
}

// The documented order, key by key: defaults < session.toml < command line.
TEST(FaultInjection, TheCommandLineBeatsTheSessionKeyByKey) {
  const auto session = copy_session("precedence");
  std::ofstream(session / "session.toml") << "[session]\nformat_version = 1\nnominal_diameter_m = 0.5\n"
                                             "[session.sonar]\nspeed_of_sound_m_s = 1450\n";
  auto settings = [&](const std::string& extra) {
    const auto out = fresh("precedence_out");
    const Process r =
        run_pipescan("inspect " + quote(session.string()) + " --out " + quote(out.string()) + extra);
    EXPECT_EQ(r.status, 0) << r.err;
    return nlohmann::json::parse(read_whole(out / "summary.json"))["settings"];
  };
  const auto from_session = settings("");
  EXPECT_DOUBLE_EQ(from_session["speed_of_sound_m_s"].get<double>(), 1450.0);
  EXPECT_DOUBLE_EQ(from_session["radius_m"].get<double>(), 0.25);
  const auto given = settings(" --speed-of-sound 1500 --radius 0.23");
  EXPECT_DOUBLE_EQ(given["speed_of_sound_m_s"].get<double>(), 1500.0);
  EXPECT_DOUBLE_EQ(given["radius_m"].get<double>(), 0.23);
}

// Values no pipe or water can have: usage errors on the command line, errors naming the key in a session.
TEST(FaultInjection, ImpossibleValuesAreRefused) {
  const auto out = fresh("values_out");
  for (const std::string& option :
       std::vector<std::string>{"--speed 0", "--speed -1", "--speed 1e308", "--speed nan", "--radius nan",
                                "--speed-of-sound nan", "--speed-of-sound 0", "--telemetry-offset inf"}) {
    const Process r =
        run_pipescan("inspect " + quote(kPing360.string()) + " --out " + quote(out.string()) + " " + option);
    EXPECT_EQ(r.status, 2) << option << ": " << r.err;
  }
  for (const std::string& line :
       std::vector<std::string>{"nominal_diameter_m = -1", "nominal_diameter_m = nan",
                                "nominal_diameter_m = 1e308", "nominal_diameter_m = 0"}) {
    const auto session = copy_session("values");
    std::ofstream(session / "session.toml") << "[session]\nformat_version = 1\n" << line << "\n";
    const Process r = run_pipescan("inspect " + quote(session.string()) + " --out " + quote(out.string()));
    EXPECT_EQ(r.status, 1) << line;
    EXPECT_NE(r.err.find("nominal_diameter_m"), std::string::npos) << line << ": " << r.err;
  }
  const auto session = copy_session("values_sound");
  std::ofstream(session / "session.toml")
      << "[session]\nformat_version = 1\n[session.sonar]\nspeed_of_sound_m_s = 0\n";
  const Process r = run_pipescan("inspect " + quote(session.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("speed_of_sound_m_s = 0: must lie in [1000, 2000]"), std::string::npos) << r.err;
}

// Each file is checked for the role it is given.
TEST(FaultInjection, AFileInTheWrongRoleIsRefused) {
  const auto out = fresh("roles_out");
  const Process as_ping1d = run_pipescan("inspect " + quote(kPing360.string()) + " --ping1d " +
                                         quote(kPing360.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(as_ping1d.status, 1) << as_ping1d.err;
  EXPECT_NE(as_ping1d.err.find("--ping1d: not a Ping1D log"), std::string::npos) << as_ping1d.err;
  const Process paper =
      run_pipescan("inspect " + quote(kPing360.string()) + " --estimator paper --out " + quote(out.string()));
  EXPECT_EQ(paper.status, 1) << paper.err;
  EXPECT_NE(paper.err.find("needs a Ping1D log"), std::string::npos) << paper.err;
  for (const std::string& command : std::vector<std::string>{"ranges", "evaluate"}) {
    const Process r = run_pipescan(
        command + " " + quote(kPing1d.string()) + (command == "ranges" ? " --csv -" : "") +
        (command == "evaluate" ? " --labels " + quote((kSession / "truth_pings.csv").string()) : ""));
    EXPECT_EQ(r.status, 1) << command << ": " << r.err;
    EXPECT_NE(r.err.find("Ping360"), std::string::npos) << command << ": " << r.err;
  }
}

// A valid header followed by garbage is a log with nothing usable: the inspection fails, and info
// accounts for every byte.
TEST(FaultInjection, AHeaderFollowedByGarbageIsNotAnInspection) {
  const auto dir = fresh("garbage");
  fs::create_directories(dir);
  const std::string real = read_whole(kPing360);
  const Process clean = run_pipescan("info " + quote(kPing360.string()) + " --json");
  ASSERT_EQ(clean.status, 0) << clean.err;
  const auto header_bytes = nlohmann::json::parse(clean.out)[0]["bytes"]["header"].get<std::size_t>();
  ASSERT_GT(header_bytes, 0u);
  std::string bytes = real.substr(0, header_bytes);
  std::mt19937 rng(7);
  for (int k = 0; k < 2'000'000; ++k) bytes.push_back(static_cast<char>(rng()));
  std::ofstream(dir / "garbage.bin", std::ios::binary) << bytes;
  const Process inspect = run_pipescan("inspect " + quote((dir / "garbage.bin").string()) + " --out " +
                                       quote((dir / "out").string()));
  EXPECT_EQ(inspect.status, 1) << inspect.err;
  EXPECT_NE(inspect.err.find("no usable Ping360 ping"), std::string::npos) << inspect.err;
  const Process info = run_pipescan("info " + quote((dir / "garbage.bin").string()) + " --json");
  EXPECT_EQ(info.status, 1) << info.err;
  EXPECT_NE(info.err.find("no intact message"), std::string::npos) << info.err;
  const auto j = nlohmann::json::parse(info.out)[0];
  EXPECT_EQ(j["bytes"]["header"].get<std::uint64_t>(), header_bytes) << j.dump(2);
  EXPECT_EQ(j["bytes"]["unread"].get<std::uint64_t>() + j["bytes"]["header"].get<std::uint64_t>() +
                j["bytes"]["framing"].get<std::uint64_t>() + j["bytes"]["stream"].get<std::uint64_t>(),
            bytes.size());
  EXPECT_GT(j["bytes"]["unread"].get<std::uint64_t>(), bytes.size() / 2);
}

// Logs from a pipe: standard input and a FIFO are read like files.
TEST(FaultInjection, LogsAreReadFromStandardInputAndAFifo) {
  const Process piped = run_script("cat " + quote(kPing360.string()) + " | $PIPESCAN info - --json");
  ASSERT_EQ(piped.status, 0) << piped.err;
  EXPECT_EQ(nlohmann::json::parse(piped.out)[0]["ping360"]["profiles"].get<int>(), 451) << piped.out;
  const auto fifo = fresh("fifo") / "ping360.bin";
  fs::create_directories(fifo.parent_path());
  // The writer is bounded and detached from the captured output, so a failing reader cannot hang it.
  const Process r =
      run_script("mkfifo " + quote(fifo.string()) + " && (timeout 60 cat " + quote(kPing360.string()) +
                 " > " + quote(fifo.string()) + " 2>/dev/null &) && timeout 60 $PIPESCAN ranges " +
                 quote(fifo.string()) + " --csv -");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.err.find("451 Ping360 profiles"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("ping_index,message_index"), std::string::npos);
}

// A redo draws fewer fan figures than an earlier run did: the extra ones do not stay behind.
TEST(FaultInjection, ARedoLeavesNoFigureOfTheEarlierRun) {
  const auto out = fresh("stale");
  ASSERT_EQ(run_script(report(out)).status, 0);
  const auto dir = out / "straight_clean";
  std::ofstream(dir / "fan_99.png") << "an earlier run's figure";
  ASSERT_EQ(run_script(report(out, "--force")).status, 0);
  EXPECT_FALSE(fs::exists(dir / "fan_99.png"));
  EXPECT_TRUE(fs::exists(dir / "fan_1.png"));
}

}  // namespace
