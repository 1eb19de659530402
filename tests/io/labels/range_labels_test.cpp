#include "pipescan/io/labels/range_labels.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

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

}  // namespace
}  // namespace pipescan::io
