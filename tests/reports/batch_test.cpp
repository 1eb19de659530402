#include "pipescan/reports/batch.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "pipescan/io/ping_protocol/messages.h"
#include "pipescan/io/pingviewer/log_writer.h"
#include "pipescan/reports/batch_runner.h"

namespace pipescan::reports {
namespace {

void write_ping360_log(const std::filesystem::path& file) {
  std::filesystem::create_directories(file.parent_path());
  auto writer = io::pingviewer::LogWriter::create(file, io::pingviewer::LogHeader{});
  ASSERT_TRUE(writer);
  ASSERT_TRUE(writer->write_record(0.0, io::ping::encode(io::ping::DeviceInformation{2, 67, 3, 1, 1, 0})));
  ASSERT_TRUE(writer->close());
}

// A tree of sessions under a folder of its own per test (ctest runs tests side by side).
std::filesystem::path tree(const std::string& name) {
  const auto root = std::filesystem::temp_directory_path() / ("pipescan_batch_tree_" + name);
  std::filesystem::remove_all(root);
  write_ping360_log(root / "2026" / "dive_a" / "sonar.bin");
  write_ping360_log(root / "2026" / "dive_b" / "ping360.bin");
  write_ping360_log(root / "2025" / "dive_a" / "x.bin");
  std::ofstream(root / "2026" / "readme.txt") << "not an inspection";
  return root;
}

TEST(Batch, DiscoversSessionsRecursivelyWithUniqueIds) {
  const auto root = tree("discover");
  const auto inputs = discover_inputs({root});
  ASSERT_EQ(inputs.size(), 3u);
  std::set<std::string> ids;
  for (const auto& i : inputs) {
    ids.insert(i.id);
    EXPECT_TRUE(i.session);
    EXPECT_FALSE(i.files.empty());
    EXPECT_EQ(i.problem, "");
  }
  EXPECT_EQ(ids, (std::set<std::string>{"2025_dive_a", "2026_dive_a", "2026_dive_b"}));
  // A single log file is an inspection too; a non-log file is an input with a problem naming it.
  const auto single = discover_inputs({root / "2026" / "dive_a" / "sonar.bin"});
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].id, "sonar");
  const auto text = discover_inputs({root / "2026" / "readme.txt"});
  ASSERT_EQ(text.size(), 1u);
  EXPECT_NE(text[0].problem.find("readme.txt"), std::string::npos) << text[0].problem;
  EXPECT_NE(text[0].problem.find("not a Ping360 log"), std::string::npos) << text[0].problem;
}

// A session folder whose session.toml cannot be read is listed with the reason, not dropped, and
// one bad explicit input does not hide the good ones beside it.
TEST(Batch, UnreadableSessionsAreInputsWithTheirProblem) {
  const auto root = tree("unreadable");
  std::ofstream(root / "2026" / "dive_b" / "session.toml") << "[session]\nformat_version = 2\n";
  std::filesystem::create_directories(root / "2026" / "dive_c");
  std::ofstream(root / "2026" / "dive_c" / "session.toml") << "[session\nbroken";
  const auto inputs = discover_inputs({root, root / "missing.bin"});
  ASSERT_EQ(inputs.size(), 5u);
  std::map<std::string, std::string> problem;
  for (const auto& i : inputs) problem[i.id] = i.problem;
  EXPECT_EQ(problem["2026_dive_a"], "");
  EXPECT_NE(problem["2026_dive_b"].find("format_version"), std::string::npos) << problem["2026_dive_b"];
  EXPECT_NE(problem["2026_dive_c"].find("session.toml"), std::string::npos) << problem["2026_dive_c"];
  EXPECT_NE(problem["missing"].find("no such file"), std::string::npos) << problem["missing"];
}

TEST(Batch, ShardsCoverEveryInspectionExactlyOnce) {
  std::vector<BatchInput> inputs;
  for (int k = 0; k < 23; ++k) inputs.push_back({"id" + std::to_string(100 + k), "", false, {}, {}});
  std::multiset<std::string> covered;
  for (int i = 1; i <= 4; ++i) {
    const auto shard = parse_shard(std::to_string(i) + "/4");
    ASSERT_TRUE(shard);
    for (const auto& input : select_shard(inputs, *shard)) covered.insert(input.id);
  }
  EXPECT_EQ(covered.size(), 23u);
  EXPECT_EQ(std::set<std::string>(covered.begin(), covered.end()).size(), 23u);
  EXPECT_FALSE(parse_shard("0/4"));
  EXPECT_FALSE(parse_shard("5/4"));
  EXPECT_FALSE(parse_shard("2of4"));
}

// The stamp covers every option, not only the radius and the config: a change of mounting, clock,
// sound speed or station speed must redo the report.
TEST(Batch, StampChangesWithTheInputOrAnyOption) {
  const auto root = tree("stamp");
  const auto inputs = discover_inputs({root / "2026" / "dive_a"});
  ASSERT_EQ(inputs.size(), 1u);
  const auto out = root / "out";
  std::filesystem::create_directories(out);
  const pipeline::InspectionOptions base;
  const std::string stamp = inspection_stamp(inputs[0], base, "0.1.0");
  EXPECT_FALSE(up_to_date(out, stamp));
  ASSERT_TRUE(write_stamp(out, stamp));
  EXPECT_TRUE(up_to_date(out, stamp));
  EXPECT_TRUE(up_to_date(out, inspection_stamp(inputs[0], base, "0.1.0")));
  EXPECT_FALSE(up_to_date(out, inspection_stamp(inputs[0], base, "0.2.0")));
  std::vector<pipeline::InspectionOptions> changed(6, base);
  changed[0].radius_m = 0.3;
  changed[1].tracker.mounting.ping360.zero_clock_hour = 3.0;
  changed[2].timeline.speed_of_sound_m_s = 1480.0;
  changed[3].tracker.mounting.ping1d.x_m = 0.1;
  changed[4].station.speed_m_s = 0.3;
  changed[5].ranges.first_return.gate_m = 0.03;
  for (std::size_t k = 0; k < changed.size(); ++k)
    EXPECT_FALSE(up_to_date(out, inspection_stamp(inputs[0], changed[k], "0.1.0"))) << "option change " << k;
  std::ofstream(root / "2026" / "dive_a" / "sonar.bin", std::ios::app) << "more bytes";
  EXPECT_FALSE(up_to_date(out, inspection_stamp(inputs[0], base, "0.1.0")));
}

// The joined index reads back what write_index wrote, a reason with a line break and quotes included,
// and links each report from the joined folder.
TEST(Batch, MergedIndexesReadBackEveryEntryAndRelinkTheReports) {
  const auto root = std::filesystem::temp_directory_path() / "pipescan_batch_merge";
  std::filesystem::remove_all(root);
  std::filesystem::create_directories(root / "shard-1");
  std::filesystem::create_directories(root / "shard-2");
  ASSERT_TRUE(write_index(root / "shard-1", {{"a", "in/a", "ok", "", 12.5,
                                              "DFE severity 2 at 3.20 m, 12 o'clock", "a/report.pdf"}}));
  ASSERT_TRUE(write_index(root / "shard-2",
                          {{"b", "in/b", "failed", "line one\nline \"two\"", std::nullopt, "", ""}}));
  const auto n = merge_indexes(root / "joined" / ".." / "joined", {root / "shard-1", root / "shard-2"});
  ASSERT_TRUE(n) << io::to_string(n.error());
  EXPECT_EQ(*n, 2u);
  const auto entries = read_index(root / "joined");
  ASSERT_TRUE(entries);
  ASSERT_EQ(entries->size(), 2u);
  EXPECT_EQ((*entries)[0].report, "../shard-1/a/report.pdf");
  EXPECT_EQ((*entries)[0].worst_defect, "DFE severity 2 at 3.20 m, 12 o'clock");
  EXPECT_EQ((*entries)[0].length_m, 12.5);
  EXPECT_EQ((*entries)[1].reason, "line one line \"two\"");
  EXPECT_FALSE((*entries)[1].length_m);
  std::filesystem::remove_all(root);
}

TEST(Batch, IndexListsEveryInspectionAndLinksItsReport) {
  const auto out = std::filesystem::temp_directory_path() / "pipescan_batch_index";
  std::filesystem::create_directories(out);
  ASSERT_TRUE(
      write_index(out, {{"a", "in/a", "ok", "", 12.5, "DFBI severity 3 at 4.2 m", "a/report.pdf"},
                        {"b", "in/b", "failed", "no Ping360 log, in the folder", std::nullopt, "", ""}}));
  std::ifstream csv(out / "index.csv");
  std::string header, a, b;
  std::getline(csv, header);
  std::getline(csv, a);
  std::getline(csv, b);
  EXPECT_EQ(header, "id,input,status,reason,length_m,worst_defect,report");
  EXPECT_EQ(a, "a,in/a,ok,,12.5,DFBI severity 3 at 4.2 m,a/report.pdf");
  EXPECT_EQ(b, "b,in/b,failed,\"no Ping360 log, in the folder\",,,");
  std::ifstream page(out / "index.html");
  std::stringstream html;
  html << page.rdbuf();
  EXPECT_NE(html.str().find("<a href=\"a/report.pdf\">"), std::string::npos);
  EXPECT_NE(html.str().find("class=\"failed\""), std::string::npos);
}

}  // namespace
}  // namespace pipescan::reports
