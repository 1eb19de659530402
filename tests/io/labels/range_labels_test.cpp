#include "pipescan/io/labels/range_labels.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <utility>

namespace pipescan::io {
namespace {

std::filesystem::path temp_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

TEST(RangeLabels, WriteThenReadKeepsEveryField) {
  std::vector<RangeLabel> labels = {{"dive, 3.bin", 0, 0.125, 199.0, 0.2311, "alice"},
                                    {"dive, 3.bin", 1, 0.2, 200.0, std::nullopt, "bob \"b\""}};
  const auto path = std::filesystem::temp_directory_path() / "labels_roundtrip.csv";
  ASSERT_TRUE(write_range_labels(path, labels));
  auto back = read_range_labels(path);
  ASSERT_TRUE(back) << to_string(back.error());
  ASSERT_EQ(back->size(), 2u);
  EXPECT_EQ((*back)[0].log, "dive, 3.bin");
  EXPECT_EQ((*back)[0].ping_index, 0u);
  EXPECT_DOUBLE_EQ((*back)[0].time_s, 0.125);
  EXPECT_DOUBLE_EQ((*back)[0].angle_grad, 199.0);
  ASSERT_TRUE((*back)[0].range_m);
  EXPECT_DOUBLE_EQ(*(*back)[0].range_m, 0.2311);
  EXPECT_FALSE((*back)[1].range_m.has_value());
  EXPECT_EQ((*back)[1].labeler, "bob \"b\"");
}

TEST(RangeLabels, ColumnsInAnyOrderAndCommentsAreAccepted) {
  const auto path = temp_file("labels_order.csv",
                              "# made by hand\nlabeler,range_m,angle_grad,time_s,ping_index,log,extra\n"
                              "carol,0.5,10,1.5,7,a.bin,x\n");
  auto labels = read_range_labels(path);
  ASSERT_TRUE(labels) << to_string(labels.error());
  ASSERT_EQ(labels->size(), 1u);
  EXPECT_EQ((*labels)[0].ping_index, 7u);
  EXPECT_EQ((*labels)[0].labeler, "carol");
  EXPECT_DOUBLE_EQ(*(*labels)[0].range_m, 0.5);
}

TEST(RangeLabels, ErrorsNameTheLineAndColumn) {
  auto missing =
      read_range_labels(temp_file("labels_missing.csv", "log,ping_index,time_s,angle_grad,labeler\n"));
  ASSERT_FALSE(missing);
  EXPECT_NE(missing.error().field.find("range_m"), std::string::npos);

  auto bad = read_range_labels(temp_file("labels_bad.csv",
                                         "log,ping_index,time_s,angle_grad,range_m,labeler\na,0,0,0,0.2,x\n"
                                         "a,1,0.1,1,-3,x\n"));
  ASSERT_FALSE(bad);
  EXPECT_EQ(bad.error().line, 3u);  // a line, not a byte offset
  EXPECT_NE(to_string(bad.error()).find("labels_bad.csv:3: labels: range_m"), std::string::npos)
      << to_string(bad.error());
  EXPECT_NE(bad.error().field.find("range_m"), std::string::npos);

  EXPECT_FALSE(read_range_labels(std::filesystem::temp_directory_path() / "no_such_labels.csv"));
}

// A label is a measurement people score against: no infinite range, no NaN time or angle, and a
// CRLF file (a spreadsheet's) reads the same as an LF one.
TEST(RangeLabels, NonFiniteValuesAreErrorsAndCrlfIsAccepted) {
  const std::string head = "log,ping_index,time_s,angle_grad,range_m,labeler\n";
  for (const auto& [row, field] :
       {std::pair{"a,0,0.1,10,inf,x", "range_m"}, std::pair{"a,0,nan,10,0.2,x", "time_s"},
        std::pair{"a,0,0.1,nan,0.2,x", "angle_grad"}, std::pair{"a,0,-1,10,0.2,x", "time_s"},
        std::pair{"a,0,0.1,10,1e999,x", "range_m"}}) {
    auto labels = read_range_labels(temp_file("labels_nonfinite.csv", head + row + "\n"));
    ASSERT_FALSE(labels) << row;
    EXPECT_EQ(labels.error().line, 2u) << row;
    EXPECT_NE(labels.error().field.find(field), std::string::npos)
        << row << ": " << to_string(labels.error());
  }
  auto crlf = read_range_labels(temp_file(
      "labels_crlf.csv", "log,ping_index,time_s,angle_grad,range_m,labeler\r\na,3,0.5,7,0.25,x\r\n"));
  ASSERT_TRUE(crlf) << to_string(crlf.error());
  ASSERT_EQ(crlf->size(), 1u);
  EXPECT_EQ((*crlf)[0].labeler, "x");
  EXPECT_DOUBLE_EQ(*(*crlf)[0].range_m, 0.25);
}

}  // namespace
}  // namespace pipescan::io
