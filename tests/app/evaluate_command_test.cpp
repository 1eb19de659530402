// `pipescan evaluate`, run as a process: the regression guard of issue 3's accuracy goal (RMSE <=
// 10 mm, detection >= 98 % for the default detector: met on straight_clean, dent_and_constriction
// and oval_and_bend; the two hard cases held at today's measured levels, docs/range-extraction.md),
// the same numbers from a labels CSV as from the simulator's truth, every detector listed, and
// labels that disagree with the log reported.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "pipescan/io/labels/range_labels.h"
#include "pipescan_process.h"

namespace {

using pipescan::test::Process;
using pipescan::test::quote;

namespace fs = std::filesystem;
using nlohmann::json;
const fs::path kSim = fs::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";

fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("pipescan_evaluate_test_" + std::to_string(::getpid()) + "_" + name);
}

Process run(const std::string& args) { return pipescan::test::run_pipescan(args); }

json evaluate(const std::string& name, const fs::path& labels, std::string* err = nullptr) {
  const Process r = run("evaluate " + quote((kSim / name / "ping360.bin").string()) + " --labels " +
                        quote(labels.string()) + " --json");
  EXPECT_EQ(r.status, 0) << r.err;
  if (err) *err = r.err;
  return json::parse(r.out);
}

const json& entry(const json& result, const std::string& prefix) {
  for (const auto& d : result["detectors"]) {
    if (d["name"].get<std::string>().rfind(prefix, 0) == 0) return d;
  }
  static const json none;
  ADD_FAILURE() << "no detector " << prefix;
  return none;
}

TEST(EvaluateCommand, DefaultDetectorMeetsTheGoalOnStraightClean) {
  const json r = evaluate("straight_clean", kSim / "straight_clean" / "truth_pings.csv");
  EXPECT_EQ(r["labels_kind"], "simulator truth");
  EXPECT_EQ(r["log_pings"], 451);
  EXPECT_EQ(r["labelled_pings"], 451);
  EXPECT_EQ(r["time_mismatches"], 0);
  EXPECT_EQ(r["angle_mismatches"], 0);
  EXPECT_EQ(r["default_detector"], "first_return");
  const json& d = entry(r, "default")["raw"];
  EXPECT_LE(d["rmse_m"].get<double>(), 0.010);
  EXPECT_GE(d["detection_rate"].get<double>(), 0.98);
  EXPECT_EQ(d["false_detections"], 0);
  // Every detector is scored; the published mapping's bias is positive (past the edge).
  for (const char* name :
       {"paper (published", "paper (edge_centre", "cwt", "threshold", "strongest", "first_return"}) {
    EXPECT_EQ(entry(r, name)["raw"]["pings"], 451) << name;
  }
  EXPECT_GT(entry(r, "paper (published")["raw"]["mean_error_m"].get<double>(), 0.003);
  EXPECT_TRUE(entry(r, "paper (published")["filter_enabled"].get<bool>());
}

TEST(EvaluateCommand, OtherCleanCasesMeetTheGoal) {
  // Measured: dent_and_constriction 99.3 % / 2.3 mm, oval_and_bend 99.6 % / 3.6 mm.
  for (const char* name : {"dent_and_constriction", "oval_and_bend"}) {
    const json r = evaluate(name, kSim / name / "truth_pings.csv");
    const json& d = entry(r, "default")["raw"];
    EXPECT_LE(d["rmse_m"].get<double>(), 0.005) << name;
    EXPECT_GE(d["detection_rate"].get<double>(), 0.98) << name;
    EXPECT_EQ(d["false_detections"], 0) << name;
  }
}

TEST(EvaluateCommand, HardCasesHoldTheirMeasuredLevels) {
  // Below the detection goal today (docs/range-extraction.md), held a little under what is
  // measured: specular_close 96.7 % / 4.3 mm, low_snr_interference 97.0 % / 9.1 mm (both meet the
  // RMSE goal).
  {
    const json r = evaluate("specular_close", kSim / "specular_close" / "truth_pings.csv");
    const json& d = entry(r, "default")["raw"];
    EXPECT_LE(d["rmse_m"].get<double>(), 0.006);
    EXPECT_GE(d["detection_rate"].get<double>(), 0.96);
    EXPECT_EQ(d["false_detections"], 0);
  }
  {
    const json r = evaluate("low_snr_interference", kSim / "low_snr_interference" / "truth_pings.csv");
    const json& d = entry(r, "default")["raw"];
    EXPECT_LE(d["rmse_m"].get<double>(), 0.010);
    EXPECT_GE(d["detection_rate"].get<double>(), 0.965);
  }
}

TEST(EvaluateCommand, ALabelsFileGivesTheSameNumbersAsTheTruth) {
  // The labels a labeler would write for straight_clean: the truth's range for every ping.
  std::ifstream in(kSim / "straight_clean" / "truth_pings.csv");
  std::string line;
  std::getline(in, line);
  std::vector<pipescan::io::RangeLabel> labels;
  while (std::getline(in, line)) {
    std::vector<std::string> c;
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) c.push_back(cell);
    pipescan::io::RangeLabel l;
    l.log = "ping360.bin";
    l.ping_index = std::stoul(c[0]);
    l.time_s = std::stod(c[1]);
    l.angle_grad = std::stod(c[2]);
    if (!c[3].empty() && c[14] != "1") l.range_m = std::stod(c[3]);
    l.labeler = "test";
    labels.push_back(l);
  }
  const fs::path file = temp("labels.csv");
  ASSERT_TRUE(pipescan::io::write_range_labels(file, labels));
  const json from_labels = evaluate("straight_clean", file);
  const json from_truth = evaluate("straight_clean", kSim / "straight_clean" / "truth_pings.csv");
  EXPECT_EQ(from_labels["labels_kind"], "labels");
  EXPECT_EQ(from_labels["detectors"], from_truth["detectors"]);

  // Labels for other pings than they say: the disagreement is reported.
  for (auto& l : labels) l.angle_grad = static_cast<double>((static_cast<int>(l.angle_grad) + 5) % 400);
  ASSERT_TRUE(pipescan::io::write_range_labels(file, labels));
  std::string err;
  const json shifted = evaluate("straight_clean", file, &err);
  EXPECT_EQ(shifted["angle_mismatches"], 451);
  EXPECT_NE(err.find("disagree"), std::string::npos) << err;
  fs::remove(file);
}

// Two labelers: the second moves ten walls by 5 mm and calls five walls none; the agreement is reported
// beside the detectors' scores (on the first file), in JSON and in the text.
TEST(EvaluateCommand, TwoLabelersFilesGiveTheirAgreement) {
  std::vector<pipescan::io::RangeLabel> a, b;
  for (std::size_t i = 0; i < 100; ++i) {
    pipescan::io::RangeLabel l{"ping360.bin", i, 0.1 * static_cast<double>(i), 0.0, 0.2, "alice"};
    a.push_back(l);
    l.labeler = "bob";
    if (i < 10) *l.range_m += 0.005;
    if (i >= 90 && i < 95) l.range_m.reset();
    b.push_back(l);
  }
  const fs::path fa = temp("alice.csv"), fb = temp("bob.csv");
  ASSERT_TRUE(pipescan::io::write_range_labels(fa, a));
  ASSERT_TRUE(pipescan::io::write_range_labels(fb, b));
  const std::string log = quote((kSim / "straight_clean" / "ping360.bin").string());
  const Process r = run("evaluate " + log + " --labels " + quote(fa.string()) + " --labels " +
                        quote(fb.string()) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["agreement"].size(), 1U);
  const json& g = j["agreement"][0];
  EXPECT_EQ(g["common"], 100);
  EXPECT_EQ(g["a_wall_only"], 5);
  EXPECT_NEAR(g["rmse_m"].get<double>(), 0.005 * std::sqrt(10.0 / 95.0), 1e-9);
  EXPECT_EQ(g["differences"].size(), 100U);
  EXPECT_FALSE(j["detectors"].empty());
  const Process text =
      run("evaluate " + log + " --labels " + quote(fa.string()) + " --labels " + quote(fb.string()));
  EXPECT_NE(text.out.find("Cohen's kappa"), std::string::npos) << text.out;
}

TEST(EvaluateCommand, TextTableListsEveryDetector) {
  const Process r = run("evaluate " + quote((kSim / "straight_clean" / "ping360.bin").string()) +
                        " --labels " + quote((kSim / "straight_clean" / "truth_pings.csv").string()));
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* name :
       {"paper (published mapping)", "cwt", "threshold", "strongest", "first_return", "default"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << r.out;
  }
}

}  // namespace
