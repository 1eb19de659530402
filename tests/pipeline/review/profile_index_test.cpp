// The viewer's on-demand profiles: every indexed profile, decoded from its record alone, equals the
// one a front-to-back read gives (simulated and real public logs, frames spanning records); the
// cache stays bounded; a damaged log indexes what is intact and names the damage's offset.
#include "pipescan/pipeline/review/profile_index.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "pipescan/io/pingviewer/log_reader.h"

namespace pipescan::pipeline {
namespace {

const std::filesystem::path kSim = std::filesystem::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim";
const std::filesystem::path kPublic = std::filesystem::path(PIPESCAN_SHARED_DIR) / "datasets" / "public";

struct Sequential {
  std::vector<std::vector<std::uint8_t>> samples;
  std::vector<double> t_s;
  std::vector<int> angle;
};

Sequential read_all(const std::filesystem::path& log) {
  Sequential s;
  auto reader = io::pingviewer::LogReader::open(log);
  EXPECT_TRUE(reader) << log;
  if (!reader) return s;
  while (auto item = (*reader)->next()) {
    if (!*item) continue;
    const auto ping = io::ping::ping360_ping((*item)->message, (*item)->t_s);
    if (!ping) continue;
    s.samples.emplace_back(ping->profile.intensity.begin(), ping->profile.intensity.end());
    s.t_s.push_back((*item)->t_s);
    s.angle.push_back(ping->angle_grad);
  }
  return s;
}

ProfileIndex index_of(const std::filesystem::path& log, std::vector<io::IoError>* problems = nullptr) {
  auto indexer = ProfileIndexer::open(log);
  EXPECT_TRUE(indexer) << log;
  ProfileIndex index;
  while (indexer && !indexer->done()) index.append(indexer->next_chunk(97, problems));
  return index;
}

std::filesystem::path scratch(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

std::string bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

void expect_decodes_like_a_read(const std::filesystem::path& log) {
  const Sequential all = read_all(log);
  const ProfileIndex index = index_of(log);
  ASSERT_EQ(index.size(), all.samples.size()) << log;
  ASSERT_GT(index.size(), 0U);
  ProfileSource source(log, 1500.0, 64);
  for (std::size_t i = 0; i < index.size(); i += 1 + index.size() / 300) {
    const auto p = source.read(i, index.entries()[i]);
    ASSERT_TRUE(p) << log << " ping " << i << ": " << io::to_string(p.error());
    EXPECT_EQ((*p)->samples, all.samples[i]) << log << " ping " << i;
    EXPECT_EQ((*p)->view().t_s, all.t_s[i]);
    EXPECT_EQ((*p)->angle_grad, all.angle[i]);
  }
  EXPECT_LE(source.cached(), 64U);
}

TEST(ProfileIndex, SimulatedLogDecodesEveryProfileFromItsRecord) {
  expect_decodes_like_a_read(kSim / "dent_and_constriction" / "ping360.bin");
}

TEST(ProfileIndex, RealLogsDecodeLikeAFrontToBackRead) {
  ASSERT_TRUE(std::filesystem::is_directory(kPublic)) << "missing " << kPublic;
  std::size_t logs = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(kPublic)) {
    if (e.path().extension() != ".bin" || read_all(e.path()).samples.empty()) continue;
    expect_decodes_like_a_read(e.path());
    ++logs;
  }
  EXPECT_GE(logs, 5U);
}

TEST(ProfileIndex, TimesAndTurnsAreFound) {
  const ProfileIndex index = index_of(kSim / "straight_clean" / "ping360.bin");
  ASSERT_GT(index.size(), 400U);
  const auto& e = index.entries();
  EXPECT_EQ(index.at_time(e[200].t_s), 200U);
  EXPECT_EQ(index.at_time(-1.0), 0U);
  EXPECT_EQ(index.at_time(1e9), index.size() - 1);
  const std::size_t first = index.turn_start(300);
  double travel = 0;
  for (std::size_t i = first; i < 300; ++i) {
    double d = std::abs(e[i + 1].angle_grad - e[i].angle_grad);
    travel += std::min(d, 400.0 - d);
  }
  EXPECT_LT(travel, 400.0);
  EXPECT_GT(travel, 350.0);  // most of a turn
  EXPECT_EQ(index.turn_end(first), 300U);
}

TEST(ProfileIndex, DamagedLogIndexesWhatIsIntactAndNamesTheOffset) {
  const auto dir = scratch("profile_index_damaged");
  const auto log = dir / "damaged.bin";
  std::string bytes = bytes_of(kSim / "straight_clean" / "ping360.bin");
  const std::size_t cut = bytes.size() / 2;
  for (std::size_t i = cut; i < cut + 700; ++i) bytes[i] = static_cast<char>(0xA5);
  std::ofstream(log, std::ios::binary) << bytes;
  std::vector<io::IoError> problems;
  const ProfileIndex index = index_of(log, &problems);
  const std::size_t intact = read_all(kSim / "straight_clean" / "ping360.bin").samples.size();
  EXPECT_GT(index.size(), intact * 9 / 10);
  EXPECT_LT(index.size(), intact);
  ASSERT_FALSE(problems.empty());
  EXPECT_GE(problems.front().offset, cut - 2000);
  EXPECT_LE(problems.front().offset, cut + 2000);
  ProfileSource source(log, 1500.0);
  for (std::size_t i = 0; i < index.size(); i += 50) EXPECT_TRUE(source.read(i, index.entries()[i])) << i;
}

}  // namespace
}  // namespace pipescan::pipeline
