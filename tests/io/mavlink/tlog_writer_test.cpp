// The .tlog writer and record format: big-endian timestamps, frames verbatim, failures reported.
#include "pipescan/io/mavlink/tlog_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "test_vectors.h"

namespace pipescan::io::mavlink {
namespace {

using testing::hex;

TEST(TlogRecord, TimestampIsBigEndianMicrosecondsThenTheFrame) {
  std::vector<std::uint8_t> out;
  const auto frame = testing::section_1_9_vectors()[0].bytes;
  append_tlog_record(out, 0x0102030405060708ULL, frame);
  ASSERT_EQ(out.size(), 8 + frame.size());
  EXPECT_EQ(std::vector<std::uint8_t>(out.begin(), out.begin() + 8), hex("01 02 03 04 05 06 07 08"));
  EXPECT_EQ(read_tlog_timestamp(out.data()), 0x0102030405060708ULL);
  EXPECT_TRUE(std::equal(frame.begin(), frame.end(), out.begin() + 8));
  EXPECT_THROW(append_tlog_record(out, 0, hex("00 01")), std::invalid_argument);
}

TEST(TlogRecord, SecondsConvertToRoundedMicroseconds) {
  EXPECT_EQ(tlog_timestamp_us(1.5), 1'500'000U);
  EXPECT_EQ(tlog_timestamp_us(1700000000.25), 1'700'000'000'250'000U);
  EXPECT_EQ(tlog_timestamp_us(0.0000006), 1U);
  EXPECT_THROW(tlog_timestamp_us(-1.0), std::invalid_argument);
}

TEST(TlogWriter, WritesRecordsVerbatim) {
  const auto dir = std::filesystem::temp_directory_path() / "pipescan_tlog_writer_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / "out.tlog";
  const auto vectors = testing::section_1_9_vectors();
  std::vector<std::uint8_t> expected;
  {
    auto writer = TlogWriter::create(path);
    ASSERT_TRUE(writer);
    ASSERT_TRUE(writer->write_frame(10, vectors[1].bytes));
    ASSERT_TRUE(writer->write(20, vectors[8].message, vectors[8].header));
    ASSERT_TRUE(writer->close());
    ASSERT_TRUE(writer->close());  // closing twice is harmless
    append_tlog_record(expected, 10, vectors[1].bytes);
    append_tlog_record(expected, 20, vectors[8].bytes);
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> got((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(got, expected);
  std::filesystem::remove_all(dir);
}

TEST(TlogWriter, UncreatableFileIsAnError) {
  const auto w = TlogWriter::create("/nonexistent/dir/x.tlog");
  ASSERT_FALSE(w);
  EXPECT_EQ(to_string(w.error()),
            "/nonexistent/dir/x.tlog: output: cannot create: No such file or directory");
}

}  // namespace
}  // namespace pipescan::io::mavlink
