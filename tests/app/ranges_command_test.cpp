// `pipescan ranges`, run as a process on a bundled simulated log: the CSV header and one row per
// Ping360 profile, a corrupted profile (number_of_samples disagreeing with its data) and an all-zero
// one as bad_profile rows with empty ranges, --method paper equal to RangeExtractor's published
// pipeline ping for ping, --csv - to stdout, and usage errors.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "pipescan_process.h"
#include <vector>

#include "pipescan/core/sonar/range_extractor.h"
#include "pipescan/io/ping_protocol/ping360_units.h"
#include "pipescan/io/pingviewer/log_reader.h"

namespace {

using pipescan::test::Process;
using pipescan::test::quote;

namespace fs = std::filesystem;
const fs::path kCase = fs::path(PIPESCAN_SOURCE_DIR) / "datasets" / "sim" / "straight_clean";



fs::path temp(const std::string& name) {
  return fs::temp_directory_path() / ("pipescan_ranges_test_" + std::to_string(::getpid()) + "_" + name);
}

Process run(const std::string& args) { return pipescan::test::run_pipescan(args); }

using Row = std::vector<std::string>;

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (char c : line) {
    if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      cells.push_back(cell);
      cell.clear();
    } else {
      cell.push_back(c);
    }
  }
  cells.push_back(cell);
  return cells;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<Row> rows;
  std::string at(std::size_t row, const std::string& column) const {
    for (std::size_t i = 0; i < header.size(); ++i) {
      if (header[i] == column) return rows.at(row).at(i);
    }
    ADD_FAILURE() << "no column " << column;
    return {};
  }
};

Csv parse(const std::string& text) {
  Csv csv;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    if (csv.header.empty()) {
      csv.header = split(line);
    } else {
      csv.rows.push_back(split(line));
    }
  }
  return csv;
}

Csv read_csv(const fs::path& path) {
  std::ifstream in(path);
  return parse(std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()));
}

std::string bytes_of(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// File offsets of the device_data (2300) frames of a log: 'B' 'R', length, id 0x08fc.
std::vector<std::size_t> device_data_frames(const std::string& bytes) {
  std::vector<std::size_t> at;
  for (std::size_t i = 0; i + 10 < bytes.size(); ++i) {
    if (bytes[i] == 'B' && bytes[i + 1] == 'R' && static_cast<unsigned char>(bytes[i + 4]) == 0xfc &&
        static_cast<unsigned char>(bytes[i + 5]) == 0x08) {
      at.push_back(i);
    }
  }
  return at;
}

void fix_checksum(std::string& bytes, std::size_t frame) {
  const std::size_t length = static_cast<unsigned char>(bytes[frame + 2]) |
                             (static_cast<std::size_t>(static_cast<unsigned char>(bytes[frame + 3])) << 8);
  unsigned sum = 0;
  for (std::size_t i = frame; i < frame + 8 + length; ++i) sum += static_cast<unsigned char>(bytes[i]);
  bytes[frame + 8 + length] = static_cast<char>(sum & 0xff);
  bytes[frame + 9 + length] = static_cast<char>((sum >> 8) & 0xff);
}

TEST(RangesCommand, OneRowPerPingWithTheDocumentedColumns) {
  const fs::path out = temp("all.csv");
  const Process r = run("ranges " + quote((kCase / "ping360.bin").string()) + " --csv " + quote(out.string()));
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv csv = read_csv(out);
  for (const char* column : {"ping_index", "time_s", "angle_grad", "range_raw_m", "range_m", "confidence",
                             "detector", "status"}) {
    EXPECT_NE(std::find(csv.header.begin(), csv.header.end(), column), csv.header.end()) << column;
  }
  ASSERT_EQ(csv.rows.size(), 451u);  // truth_pings.csv: 451 pings
  std::size_t ok = 0;
  for (std::size_t i = 0; i < csv.rows.size(); ++i) {
    EXPECT_EQ(csv.at(i, "ping_index"), std::to_string(i));
    EXPECT_EQ(csv.at(i, "detector"), "first_return");
    const std::string status = csv.at(i, "status");
    if (status == "ok") {
      ++ok;
      EXPECT_FALSE(csv.at(i, "range_raw_m").empty());
      EXPECT_EQ(csv.at(i, "range_m"), csv.at(i, "range_raw_m"));  // the default runs no filter
    } else {
      EXPECT_EQ(status, "no_return");
      EXPECT_TRUE(csv.at(i, "range_raw_m").empty());
      EXPECT_TRUE(csv.at(i, "range_m").empty());
    }
  }
  EXPECT_GE(ok, 440u);
  fs::remove(out);
}

TEST(RangesCommand, CorruptedAndAllZeroProfilesAreBadProfileRowsWithEmptyRanges) {
  std::string bytes = bytes_of(kCase / "ping360.bin");
  const auto frames = device_data_frames(bytes);
  ASSERT_EQ(frames.size(), 451u);
  // Ping 3: number_of_samples (payload offset 10) says 600, the data still holds 666.
  bytes[frames[3] + 8 + 10] = static_cast<char>(600 & 0xff);
  bytes[frames[3] + 8 + 11] = static_cast<char>(600 >> 8);
  fix_checksum(bytes, frames[3]);
  // Ping 5: every sample zero (payload offset 14 on).
  for (std::size_t i = 0; i < 666; ++i) bytes[frames[5] + 8 + 14 + i] = 0;
  fix_checksum(bytes, frames[5]);
  // Ping 8: a checksum failure, reported on stderr with its offset; the frame is lost.
  bytes[frames[8] + 8 + 100] ^= 0x55;
  const fs::path log = temp("damaged.bin");
  std::ofstream(log, std::ios::binary) << bytes;

  const Process r = run("ranges " + quote(log.string()) + " --csv -");
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv csv = parse(r.out);
  ASSERT_EQ(csv.rows.size(), 450u);  // 451 frames, one lost to its checksum
  EXPECT_EQ(csv.at(3, "status"), "bad_profile: number_of_samples = 600 but data_length = 666");
  EXPECT_EQ(csv.at(3, "ping_index"), "");  // not a usable profile: labels do not count it
  EXPECT_EQ(csv.at(3, "range_raw_m"), "");
  EXPECT_EQ(csv.at(3, "range_m"), "");
  EXPECT_EQ(csv.at(5, "status"), "bad_profile: all samples zero");
  EXPECT_EQ(csv.at(5, "ping_index"), "4");
  EXPECT_EQ(csv.at(5, "range_raw_m"), "");
  EXPECT_EQ(csv.at(6, "ping_index"), "5");
  EXPECT_NE(r.err.find("checksum"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(" @ "), std::string::npos) << "no offset: " << r.err;
  fs::remove(log);
}

TEST(RangesCommand, MethodPaperIsThePublishedPipelineExactly) {
  const fs::path log = kCase / "ping360.bin";
  const Process r = run("ranges " + quote(log.string()) + " --method paper --csv -");
  ASSERT_EQ(r.status, 0) << r.err;
  const Csv csv = parse(r.out);

  auto reader = pipescan::io::pingviewer::LogReader::open(log);
  ASSERT_TRUE(reader);
  pipescan::core::RangeExtractor extractor(pipescan::core::published_pipeline_options());
  auto fixed = [](const std::optional<double>& v) {
    if (!v) return std::string();
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6f", *v);
    return std::string(buffer);
  };
  std::size_t i = 0, with_range = 0;
  while (auto item = (*reader)->next()) {
    ASSERT_TRUE(*item);
    const auto* m = std::get_if<pipescan::io::ping::Ping360DeviceData>(&(*item)->message);
    if (!m) continue;
    const auto e = extractor.process(pipescan::io::ping::to_sonar_profile(*m, (*item)->t_s));
    ASSERT_LT(i, csv.rows.size());
    EXPECT_EQ(csv.at(i, "detector"), "paper");
    EXPECT_EQ(csv.at(i, "mapping"), "published");
    EXPECT_EQ(csv.at(i, "range_raw_m"), fixed(e.detection.range_m)) << "ping " << i;
    EXPECT_EQ(csv.at(i, "range_m"), fixed(e.filtered_range_m)) << "ping " << i;
    with_range += e.detection.ok();
    ++i;
  }
  EXPECT_EQ(i, csv.rows.size());
  EXPECT_GT(with_range, 200u);
}

TEST(RangesCommand, UnknownMethodIsAUsageError) {
  const Process r = run("ranges " + quote((kCase / "ping360.bin").string()) + " --method neural --csv -");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("neural"), std::string::npos) << r.err;
}

TEST(RangesCommand, ConfigSelectsTheDetectorAndReportsBadKeys) {
  const fs::path config = temp("config.toml");
  std::ofstream(config) << "[ranges]\ndetector = \"strongest\"\n[ranges.first_return]\ngated_treshold = 1\n";
  const Process bad = run("ranges " + quote((kCase / "ping360.bin").string()) + " --config " +
                          quote(config.string()) + " --csv -");
  EXPECT_EQ(bad.status, 2);  // a config error is a usage error
  EXPECT_NE(bad.err.find("ranges.first_return.gated_treshold: unknown key"), std::string::npos) << bad.err;
  std::ofstream(config) << "[ranges]\ndetector = \"strongest\"\n";
  const Process good = run("ranges " + quote((kCase / "ping360.bin").string()) + " --config " +
                           quote(config.string()) + " --csv -");
  ASSERT_EQ(good.status, 0) << good.err;
  EXPECT_EQ(parse(good.out).at(0, "detector"), "strongest");
  fs::remove(config);
}

}  // namespace
