// Hostile inputs, as a user meets them, against the real executable: endless devices and pipes,
// signals during a copy, a planted lock link, trees with loops and strays, two logs for one role,
// inspections that measured nothing, clocks that go back and impossible head angles. Each run is
// bounded (small spool limits, short idle times).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "batch_index.h"
#include "pipescan/io/mavlink/tlog_reader.h"
#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/pingviewer/log_writer.h"
#include "pipescan_process.h"

namespace {

namespace fs = std::filesystem;
using pipescan::test::index_rows;
using pipescan::test::Process;
using pipescan::test::quote;
using pipescan::test::read_whole;
using pipescan::test::run_pipescan;
using pipescan::test::run_script;

const fs::path kSession = fs::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim" / "straight_clean";

fs::path fresh(const std::string& name) {
  auto dir = pipescan::test::fresh_dir("pipescan_hostile_" + name);
  fs::create_directories(dir);
  return dir;
}

// Spool folders left in a private TMPDIR.
std::vector<std::string> spools_in(const fs::path& tmp) {
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(tmp))
    if (e.path().filename().string().rfind("pipescan-input-", 0) == 0) left.push_back(e.path());
  return left;
}

// A Ping360 log of `pings` profiles (1 m, 200 samples), angle k * step, every `bad_every`-th at 65535;
// silent: every sample 0 (a receiver that hears nothing).
void write_log(const fs::path& file, int pings, int step, int bad_every = 0, std::uint16_t period = 80,
               bool silent = false) {
  auto writer = pipescan::io::pingviewer::LogWriter::create(file, {});
  ASSERT_TRUE(writer);
  std::vector<std::uint8_t> samples(200, silent ? 0 : 10);
  for (std::size_t k = 60; k < 70 && !silent; ++k) samples[k] = 200;  // a wall at 0.3 m
  for (int k = 0; k < pings; ++k) {
    pipescan::io::ping::Ping360DeviceData d;
    d.angle = bad_every && k % bad_every == 0 ? 65535 : static_cast<std::uint16_t>((k * step) % 400);
    d.transmit_duration = 10, d.sample_period = period, d.transmit_frequency = 750;
    d.number_of_samples = 200, d.data = samples;
    ASSERT_TRUE(writer->write_record(0.05 * k, pipescan::io::ping::encode(d)));
  }
  ASSERT_TRUE(writer->close());
}

TEST(HostileInput, AnEndlessDeviceFailsAtTheSpoolLimitAndLeavesNoCopy) {
  const auto tmp = fresh("endless");
  const Process r =
      run_script("TMPDIR=" + quote(tmp) + " timeout 20 $PIPESCAN info /dev/zero --spool-max-mb 5");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("more than 5 MB (--spool-max-mb)"), std::string::npos) << r.err;
  EXPECT_TRUE(spools_in(tmp).empty());
  // A full disk (here a file size limit) fails the copy at once, naming why, rather than hanging.
  const Process full =
      run_script("ulimit -f 2048; TMPDIR=" + quote(tmp) + " timeout 20 $PIPESCAN info /dev/zero");
  EXPECT_EQ(full.status, 1) << full.err;
  EXPECT_NE(full.err.find("File too large"), std::string::npos) << full.err;
  EXPECT_TRUE(spools_in(tmp).empty());
}

TEST(HostileInput, AFifoWithNoWriterFailsAfterItsIdleTime) {
  const auto dir = fresh("fifo");
  ASSERT_EQ(::mkfifo((dir / "dive.bin").c_str(), 0600), 0);
  const Process r = run_script("TMPDIR=" + quote(dir) + " timeout 20 $PIPESCAN info " +
                               quote((dir / "dive.bin").string()) + " --spool-idle-s 0.5");
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("no data from a FIFO for 0.5 s"), std::string::npos) << r.err;
}

// `pipescan info -` fed by a pipe that stays open (the copy under way), with TMPDIR set: its pid.
pid_t start_copy(const fs::path& tmp, int& feed) {
  int fds[2];
  if (::pipe(fds) != 0) return -1;
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::dup2(fds[0], STDIN_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, STDOUT_FILENO), ::dup2(null, STDERR_FILENO);
    ::close(fds[1]);
    ::setenv("TMPDIR", tmp.c_str(), 1);
    ::execl(PIPESCAN_EXE, "pipescan", "info", "-", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(fds[0]);
  feed = fds[1];
  const std::vector<char> zeros(200000, 0);
  if (::write(feed, zeros.data(), zeros.size()) < 0) return -1;  // taken as it comes, into the copy
  for (int k = 0; k < 100 && spools_in(tmp).empty(); ++k) ::usleep(50000);
  return pid;
}

// A signal ends the copy: the process dies of it, as it would have, and what it had copied goes.
// SIGKILL cannot be caught: that copy goes at the next run's first spool (its pid is dead).
TEST(HostileInput, ASignalDuringACopyLeavesNothingAndAKilledCopyIsSweptNextTime) {
  const auto tmp = fresh("signal");
  for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGKILL}) {
    int feed = -1;
    const pid_t pid = start_copy(tmp, feed);
    ASSERT_GT(pid, 0);
    EXPECT_EQ(spools_in(tmp).size(), 1u) << "a copy under way, signal " << sig;
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ::close(feed);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << "signal " << sig << ", status " << status;
    EXPECT_EQ(spools_in(tmp).size(), sig == SIGKILL ? 1u : 0u) << "signal " << sig;
  }
  const Process next = run_script("TMPDIR=" + quote(tmp) + " $PIPESCAN info - < " +
                                  quote((kSession / "ping360.bin").string()));
  EXPECT_EQ(next.status, 0) << next.err;
  EXPECT_TRUE(spools_in(tmp).empty()) << "the next spool sweeps a dead run's copy";
}

TEST(HostileInput, ALockLinkIsRefusedNeverFollowedAndALockIsSharedLikeItsFolder) {
  const auto dir = fresh("lock");
  const auto out = dir / "out";
  fs::create_directories(out);
  fs::create_symlink(dir / "victim", out / ".pipescan-lock");
  const Process r = run_pipescan("report " + quote(kSession.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("is a symbolic link"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "victim")) << "nothing written through the link";
  // A hard link to another file is refused too: the pid would overwrite that file.
  fs::remove(out / ".pipescan-lock");
  std::ofstream(dir / "precious") << "keep me";
  fs::create_hard_link(dir / "precious", out / ".pipescan-lock");
  const Process hard = run_pipescan("inspect " + quote(kSession.string()) + " --out " + quote(out.string()));
  EXPECT_EQ(hard.status, 1) << hard.err;
  EXPECT_NE(hard.err.find("a hard link"), std::string::npos) << hard.err;
  EXPECT_EQ(read_whole(dir / "precious"), "keep me");
  // A group-writable folder gets a group-writable lock, whatever the umask.
  const auto shared = dir / "shared";
  fs::create_directories(shared);
  ::chmod(shared.c_str(), 02775);
  const Process s = run_script("umask 022; $PIPESCAN inspect " + quote(kSession.string()) + " --out " +
                               quote(shared.string()));
  ASSERT_EQ(s.status, 0) << s.err;
  struct stat st {};
  ASSERT_EQ(::stat((shared / ".pipescan-lock").c_str(), &st), 0);
  EXPECT_TRUE(st.st_mode & S_IWGRP);
  // index takes the lock too: while another holds it, index fails at once.
  const Process held = run_script("flock " + quote((shared / ".pipescan-lock").string()) +
                                  " sleep 3 & sleep 0.5; "
                                  "$PIPESCAN index " +
                                  quote(shared.string()) + " " + quote(shared.string()));
  EXPECT_EQ(held.status, 1) << held.err;
  EXPECT_NE(held.err.find("in use"), std::string::npos) << held.err;
}

// A loop, a repeat and a stray log are rows with their reason; the rest of the batch goes on.
TEST(HostileInput, BatchDiscoveryAccountsEveryEntryAndGoesOn) {
  const auto dir = fresh("tree");
  const auto tree = dir / "t";
  fs::create_directories(tree / "x");
  fs::create_symlink("self", tree / "x" / "self");
  fs::create_directory_symlink("..", tree / "x" / "up");
  fs::create_directories(tree / "a");
  fs::copy_file(kSession / "ping360.bin", tree / "a" / "ping360.bin");
  fs::copy_file(kSession / "ping1d.bin", tree / "x" / "lonely_ping1d.bin");
  const Process r = run_pipescan("report " + quote(tree.string()) + " --out " + quote((dir / "o").string()));
  EXPECT_EQ(r.status, 0) << r.err;
  std::map<std::string, std::string> status;
  for (const auto& row : index_rows(dir / "o")) status[row.at(0)] = row.at(2) + ": " + row.at(3);
  EXPECT_EQ(status["a"].rfind("ok", 0), 0u) << status["a"];
  EXPECT_NE(status["x_self"].find("cannot follow"), std::string::npos) << status["x_self"];
  EXPECT_NE(status["x_up"].find("already searched"), std::string::npos) << status["x_up"];
  EXPECT_NE(status["x_lonely_ping1d"].find("a Ping1D log outside a session folder"), std::string::npos)
      << status["x_lonely_ping1d"];
  // A loose log beside session folders is an inspection of its own, not the folder's only one.
  const auto mix = dir / "mix";
  for (const char* s : {"s1", "s2"}) {
    fs::create_directories(mix / s);
    fs::copy_file(kSession / "ping360.bin", mix / s / "ping360.bin");
  }
  fs::copy_file(kSession / "ping360.bin", mix / "loose.bin");
  const Process m = run_pipescan("report " + quote(mix.string()) + " --out " + quote((dir / "m").string()));
  EXPECT_EQ(m.status, 0) << m.err;
  EXPECT_EQ(index_rows(dir / "m").size(), 3u);
  // A session keeps its Ping1D log and tlog when a subfolder holds another Ping360 log.
  const auto survey = dir / "survey";
  for (const char* f : {"ping360.bin", "ping1d.bin", "telemetry.tlog"}) {
    fs::create_directories(survey / "dive1" / "backup");
    fs::copy_file(kSession / f, survey / "dive1" / f);
  }
  fs::copy_file(kSession / "ping360.bin", survey / "dive1" / "backup" / "ping360.bin");
  const Process sv =
      run_pipescan("report " + quote(survey.string()) + " --out " + quote((dir / "sv").string()));
  EXPECT_EQ(sv.status, 0) << sv.err;
  std::map<std::string, std::string> rows;
  for (const auto& row : index_rows(dir / "sv")) rows[row.at(0)] = row.at(2);
  EXPECT_EQ(rows, (std::map<std::string, std::string>{{"dive1", "ok"}, {"dive1_backup", "ok"}}));
  // Nothing to inspect is a failure, though every entry is in the index.
  fs::create_directories(dir / "only1d");
  for (const char* f : {"ping1d.bin", "telemetry.tlog"}) fs::copy_file(kSession / f, dir / "only1d" / f);
  const Process none =
      run_pipescan("report " + quote((dir / "only1d").string()) + " --out " + quote((dir / "n").string()));
  EXPECT_EQ(none.status, 1) << none.err;
  EXPECT_NE(none.err.find("no inspection found"), std::string::npos) << none.err;
  // --out the folder of bare logs would write among them.
  const Process into =
      run_pipescan("report " + quote((mix / "loose.bin").string()) + " --out " + quote(mix.string()));
  EXPECT_EQ(into.status, 2) << into.err;
  // A trailing slash names the inspection by its folder.
  const Process slash =
      run_pipescan("report " + quote(kSession.string() + "/") + " --out " + quote((dir / "s").string()));
  EXPECT_EQ(slash.status, 0) << slash.err;
  EXPECT_TRUE(fs::exists(dir / "s" / "straight_clean" / "report.pdf"));
}

// Two pipes of one name each keep their name (Ping Viewer's names carry the start time).
TEST(HostileInput, TwoInputsOfOneNameAreBothCopied) {
  const auto dir = fresh("names");
  for (const char* s : {"a", "b"}) {
    fs::create_directories(dir / s);
    ASSERT_EQ(::mkfifo((dir / s / "x.bin").c_str(), 0600), 0);
  }
  const std::string log = quote((kSession / "ping360.bin").string());
  const Process r = run_script(
      "TMPDIR=" + quote(dir) + "; export TMPDIR; cat " + log + " > " + quote((dir / "a" / "x.bin").string()) +
      " & cat " + log + " > " + quote((dir / "b" / "x.bin").string()) + " & $PIPESCAN info --json " +
      quote((dir / "a" / "x.bin").string()) + " " + quote((dir / "b" / "x.bin").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["ping360"]["profiles"], j[1]["ping360"]["profiles"]);
}

TEST(HostileInput, TwoLogsForOneRoleAreAnErrorNeverAChoice) {
  const auto dir = fresh("two");
  for (const char* s : {"A", "B"}) {
    fs::create_directories(dir / s);
    fs::copy_file(kSession / "ping360.bin", dir / s / "ping360.bin");
  }
  const Process r =
      run_pipescan("inspect " + quote((dir / "A" / "ping360.bin").string()) + " " +
                   quote((dir / "B" / "ping360.bin").string()) + " --out " + quote((dir / "o").string()));
  EXPECT_EQ(r.status, 1) << r.err;
  EXPECT_NE(r.err.find("two Ping360 logs"), std::string::npos) << r.err;
  // A role session.toml names is the user's choice: nothing to contest.
  for (const char* f : {"ping1d.bin", "telemetry.tlog"}) fs::copy_file(kSession / f, dir / "B" / f);
  std::ofstream(dir / "B" / "session.toml") << "[session]\nformat_version = 1\n[session.files]\n"
                                               "telemetry = \"telemetry.tlog\"\n";
  const Process named = run_pipescan("info " + quote((dir / "B").string()));
  EXPECT_EQ(named.status, 0) << named.err;
  fs::copy_file(kSession / "ping360.bin", dir / "A" / "second.bin");
  const Process f =
      run_pipescan("inspect " + quote((dir / "A").string()) + " --out " + quote((dir / "o").string()));
  EXPECT_EQ(f.status, 1) << f.err;
  EXPECT_NE(f.err.find("two Ping360 logs, ping360.bin and second.bin"), std::string::npos) << f.err;
  // info describes such a folder all the same: each of its recordings.
  const Process info = run_pipescan("info --json " + quote((dir / "A").string()));
  EXPECT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out).size(), 2u);
  EXPECT_NE(info.err.find("two Ping360 logs"), std::string::npos) << info.err;
}

TEST(HostileInput, AnInspectionThatMeasuredNothingHasFailed) {
  const auto dir = fresh("nothing");
  write_log(dir / "one.bin", 1, 10);
  write_log(dir / "seven.bin", 7, 10);
  write_log(dir / "period0.bin", 800, 10, 0, 0);
  write_log(dir / "zeros.bin", 800, 10, 0, 80, true);
  for (const char* log : {"one", "seven", "period0", "zeros"}) {
    const Process r = run_pipescan("inspect " + quote((dir / (std::string(log) + ".bin")).string()) +
                                   " --out " + quote((dir / log).string()));
    EXPECT_EQ(r.status, 1) << log << ": " << r.err;
    EXPECT_NE(r.err.find("failed: no "), std::string::npos) << log << ": " << r.err;
  }
  const Process b =
      run_pipescan("report " + quote((dir / "seven.bin").string()) + " --out " + quote((dir / "b").string()));
  EXPECT_EQ(b.status, 1) << b.err;
  ASSERT_EQ(index_rows(dir / "b").size(), 1u);
  EXPECT_EQ(index_rows(dir / "b")[0].at(2), "failed");
  const Process ranges = run_pipescan("ranges " + quote((dir / "period0.bin").string()) + " --csv /dev/null");
  EXPECT_EQ(ranges.status, 1);
  EXPECT_NE(ranges.err.find("(0 usable, 800 bad)"), std::string::npos) << ranges.err;
}

// A clock that goes back is damage: counted, named, and the times after it continue.
TEST(HostileInput, TimeThatGoesBackIsReportedAsDamage) {
  const auto dir = fresh("clock");
  // A tlog whose second half is stamped 100 s earlier.
  std::string bytes = read_whole(kSession / "telemetry.tlog");
  auto reader = pipescan::io::mavlink::TlogReader::open(kSession / "telemetry.tlog");
  ASSERT_TRUE(reader);
  std::vector<std::uint64_t> offsets;
  while (auto item = (*reader)->next())
    if (*item) offsets.push_back((**item).file_offset);
  for (std::size_t k = offsets.size() / 2; k < offsets.size(); ++k) {
    std::uint64_t t = 0;
    for (int b = 0; b < 8; ++b) t = t << 8 | static_cast<unsigned char>(bytes[offsets[k] + b]);
    t -= 100'000'000;
    for (int b = 7; b >= 0; --b, t >>= 8) bytes[offsets[k] + b] = static_cast<char>(t & 0xff);
  }
  std::ofstream(dir / "shifted.tlog", std::ios::binary) << bytes;
  const Process tlog = run_pipescan("info " + quote((dir / "shifted.tlog").string()));
  EXPECT_NE(tlog.out.find("tlog.record.timestamp: goes back 100.000 s"), std::string::npos) << tlog.out;
  EXPECT_EQ(tlog.out.find("problems    0"), std::string::npos) << tlog.out;
  // A Ping360 log joined to itself three times: two clock resets, and three times the duration.
  const std::string log = read_whole(kSession / "ping360.bin");
  std::ofstream(dir / "joined.bin", std::ios::binary) << log << log << log;
  const Process once = run_pipescan("info --json " + quote((kSession / "ping360.bin").string()));
  const Process joined = run_pipescan("info --json " + quote((dir / "joined.bin").string()));
  ASSERT_EQ(joined.status, 0) << joined.err;
  const auto j1 = nlohmann::json::parse(once.out), j3 = nlohmann::json::parse(joined.out);
  EXPECT_NEAR(j3[0]["duration_s"].get<double>(), 3 * j1[0]["duration_s"].get<double>(), 1.0);
  EXPECT_NE(joined.out.find("time goes back"), std::string::npos);
  // Head angles of 65535 in a fifth of the frames are bad profiles, each named.
  write_log(dir / "angles.bin", 400, 10, 5);
  const Process angles = run_pipescan("info --json " + quote((dir / "angles.bin").string()));
  const auto ja = nlohmann::json::parse(angles.out);
  EXPECT_EQ(ja[0]["ping360"]["bad_profiles"].get<int>(), 80) << angles.out;
  const Process inspect = run_pipescan("inspect " + quote((dir / "angles.bin").string()) + " --out " +
                                       quote((dir / "a").string()));
  EXPECT_NE(inspect.err.find("angle 65535 is not a head angle"), std::string::npos) << inspect.err;
}

}  // namespace
